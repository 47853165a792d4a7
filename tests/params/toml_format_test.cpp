// A file format declared once (params/toml_format.hpp): a declaration reads, refuses and
// documents its keys; every refusal names file, line and the dotted key; nested tables keep the
// path; the docs render each declared key.
#include "rct/params/toml_format.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rct {
namespace {

struct Inner {
  int count = 0;
};

struct Outer {
  std::string name;
  double gain = 0;
  Inner inner;
  bool saw_inner = false;
};

const TomlFormat<Inner>& inner_format() {
  static const TomlFormat<Inner> f{"[inner]",
                                   {{"count", "a whole number in 1..9", "how many",
                                     [](Inner& i, const toml::node& n, const TomlSite& s) {
                                       i.count =
                                           int(whole_value(n, s, 1, 9, "a whole number in 1..9"));
                                     },
                                     true}}};
  return f;
}

const TomlFormat<Outer>& outer_format() {
  static const TomlFormat<Outer> f{
      "outer file",
      {{"name", "a string", "what it is called",
        [](Outer& o, const toml::node& n, const TomlSite& s) {
          o.name = string_value(n, s, "a string");
        },
        false, [](const Outer& o) { return "name = \"" + o.name + "\"\n"; }},
       {"gain", "a number", "how much | how fast",
        [](Outer& o, const toml::node& n, const TomlSite& s) {
          o.gain = number_value(n, s, "a number");
        },
        false, [](const Outer& o) { return "gain = " + std::to_string(int(o.gain)) + "\n"; }},
       {"inner", "a table", "nested", [](Outer& o, const toml::node& n, const TomlSite& s) {
          inner_format().read(table_value(n, s), o.inner, s);
          o.saw_inner = true;
        }}}};
  return f;
}

Outer read(const std::string& text) {
  Outer o;
  outer_format().read(toml::parse(text, std::string("f.toml")), o, document_site("f.toml"));
  return o;
}

std::string refusal(const std::string& text) {
  try {
    read(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TomlFormat, ReadsEveryDeclaredKeyIntoItsField) {
  const Outer o = read("name = \"arm\"\ngain = 2.5\n[inner]\ncount = 3\n");
  EXPECT_EQ(o.name, "arm");
  EXPECT_EQ(o.gain, 2.5);
  EXPECT_EQ(o.inner.count, 3);
  // A whole number may be written with a zero fraction; the table is optional.
  EXPECT_EQ(read("[inner]\ncount = 4.0\n").inner.count, 4);
  EXPECT_FALSE(read("gain = 1\n").saw_inner);
}

TEST(TomlFormat, RefusesWithFileLineAndDottedKey) {
  EXPECT_EQ(refusal("gain = 1\nspeed = 2\n"), "f.toml:2: unknown key 'speed' (name, gain, inner)");
  EXPECT_EQ(refusal("[inner]\ncount = 3\nlast = 1\n"),
            "f.toml:3: unknown key 'inner.last' (count)");
  EXPECT_EQ(refusal("\n\n[inner]\n"), "f.toml:3: inner: needs count");
  EXPECT_EQ(refusal("[inner]\ncount = 2.5\n"),
            "f.toml:2: inner.count: expected a whole number in 1..9");
  EXPECT_EQ(refusal("[inner]\ncount = 10\n"),
            "f.toml:2: inner.count: expected a whole number in 1..9");
  EXPECT_EQ(refusal("gain = \"fast\"\n"), "f.toml:1: gain: expected a number");
  EXPECT_EQ(refusal("gain = nan\n"), "f.toml:1: gain: expected a number");
  EXPECT_EQ(refusal("gain = true\n"), "f.toml:1: gain: expected a number");
  EXPECT_EQ(refusal("name = 3\n"), "f.toml:1: name: expected a string");
  EXPECT_EQ(refusal("inner = 3\n"), "f.toml:1: inner: expected a table");
}

TEST(TomlFormat, ValuesRefuseWhatTheyDoNotTake) {
  const toml::table t =
      toml::parse("b = 1\nc = \"z\"\nl = [\"Ep\", \"Eq\"]\ne = []\n", std::string("v.toml"));
  const TomlSite s = document_site("v.toml");
  EXPECT_THROW(bool_value(*t.get("b"), s.at(*t.get("b"), "b"), "true or false"), ConfigError);
  EXPECT_THROW(choice_value(*t.get("c"), s, {"x", "y"}, "x or y"), ConfigError);
  EXPECT_EQ(choice_value(*t.get("c"), s, {"x", "z"}, "x or z"), "z");
  EXPECT_THROW(strings_value(*t.get("l"), s, {"Ep", "Ev"}, false, "Ep or Ev"), ConfigError);
  EXPECT_EQ(strings_value(*t.get("l"), s, {}, false, "names").size(), 2u);
  EXPECT_THROW(strings_value(*t.get("e"), s, {}, true, "names"), ConfigError);
  EXPECT_TRUE(strings_value(*t.get("e"), s, {}, false, "names").empty());
}

// "name" is declared before "gain": the declared order, not the keys' sorted order (the order a
// parsed table iterates in); "inner", which does not write, is left out.
TEST(TomlFormat, WritesTheFieldsThatWriteInDeclaredOrder) {
  Outer o;
  o.name = "arm";
  o.gain = 3;
  EXPECT_EQ(outer_format().write(o), "name = \"arm\"\ngain = 3\n");
}

TEST(TomlFormat, DocsListEveryDeclaredKeyWithItsWords) {
  const std::string md =
      formats_markdown("Formats", {{"outer file", "About it.", outer_format().docs()},
                                   {"[inner]", "Nested.", inner_format().docs()}});
  EXPECT_NE(md.find("## outer file\n\nAbout it.\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `name` | a string | what it is called |\n| `gain` | a number | how much "
                    "\\| how fast |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `count` (required) | a whole number in 1..9 | how many |\n"),
            std::string::npos)
      << md;
}

}  // namespace
}  // namespace rct
