// One named parameter ("sim.sample_time_s", "pid.ki"): how it is read from and written to text,
// the values it accepts, and which schemes it matters to. The rows of a struct are declared
// beside the code that reads it (the run's in config/parameters.cpp, a scheme's in its own file),
// and config/parameters.hpp assembles them into the one table that experiment files, --set
// overrides, result columns and sweep axes all speak.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "rct/io/number_text.hpp"
#include "rct/io/one_line.hpp"
#include "rct/params/parameter_text.hpp"

namespace rct {

/// A bad key or value; what() names the key, on one line (one_line: a newline inside a quoted
/// value, or in a TOML parser's quote of the input, is written as an escape).
struct ConfigError : std::invalid_argument {
  explicit ConfigError(const std::string& what) : std::invalid_argument(one_line(what)) {}
};

/// The interval a number (or every component of a vector) must lie in, and the words that refuse
/// a value outside it ("must be positive").
struct Domain {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string rule;  ///< empty: every finite value

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// Why v is refused: "" when accepted; NaN and infinity are refused by every domain (a value
  /// set in code, not parsed, reaches only this check).
  std::string refuses(double v) const {
    if (!std::isfinite(v)) return rule.empty() ? "must be finite" : rule;
    return contains(v) ? "" : rule;
  }
  bool bounded() const { return !rule.empty(); }
};
inline Domain positive() { return {0.0, Domain{}.hi, true, false, "must be positive"}; }
inline Domain non_negative() { return {0.0, Domain{}.hi, false, false, "must be >= 0"}; }
inline Domain at_least(long n) {
  return {double(n), Domain{}.hi, false, false, "must be at least " + std::to_string(n)};
}
/// [lo, hi) or (lo, hi], with the rule spelled as the caller wants it shown.
inline Domain interval(double lo, bool lo_open, double hi, bool hi_open, std::string rule) {
  return {lo, hi, lo_open, hi_open, std::move(rule)};
}

/// Which runs a parameter changes: every run, the schemes with a network, or named schemes.
struct Scope {
  enum Kind { kEveryRun, kNetworkSchemes, kSchemes } kind = kEveryRun;
  std::vector<std::string> schemes;  ///< for kSchemes
};

/// Whether a seed's draw is the run's (moved by reruns at other seeds: a network's initial
/// weights, measurement noise) or the model's (a perturbed nominal model, fixed across reruns).
enum class SeedRole { kNone, kRun, kModel };

/// A parameter of struct T. set() throws std::invalid_argument saying why the text is not a value
/// (the caller adds the key). check() returns why the value set is refused ("" when accepted): its
/// domain's rule; rule() then checks it against other fields (a measured cycle no later than the
/// last cycle). Every row's check() runs before any row's rule(), so a bad value is named by its
/// own key, not by a rule that reads it.
template <class T>
struct ParameterRow {
  std::string key, description;
  std::function<void(T&, const std::string&)> set;
  std::function<std::string(const T&)> get;
  std::function<std::string(const T&)> check = [](const T&) { return std::string(); };
  std::function<std::string(const T&)> rule = [](const T&) { return std::string(); };
  /// Whether the value can change a run configured as the argument (beyond the scope: a seed
  /// that draws nothing, a tolerance the integrator does not use).
  std::function<bool(const T&)> matters = [](const T&) { return true; };
  Domain domain;  ///< the per-value interval check() applies (for docs and contract tests)
  std::vector<std::string> choices;  ///< a choice row's names (each parses and round-trips)
  int width = 1;  ///< numbers it holds: 3 for a triple ("a,b,c", one per axis or link 1-3)
  /// One number per joint of the run's arm (joint_row): how many, the robot decides.
  bool per_joint = false;
  /// A per-joint row's value refitted to an arm of n joints, when the robot changes: a value equal
  /// on every joint keeps its number on every joint of the new arm; other values stay as given,
  /// and check() refuses them unless they already have n entries.
  std::function<void(T&, int n)> fit;
  /// For a per-joint row of a block, which does not see the arm: why its value does not fit an arm
  /// of n joints ("" when it does); validate() asks it with the run's count.
  std::function<std::string(const T&, int n)> joint_check;
  Scope scope;
  SeedRole seed = SeedRole::kNone;

  /// A rule across fields ("" when satisfied).
  ParameterRow&& also(std::function<std::string(const T&)> r) && {
    rule = std::move(r);
    return std::move(*this);
  }
  ParameterRow&& matters_when(std::function<bool(const T&)> m) && {
    matters = std::move(m);
    return std::move(*this);
  }
  ParameterRow&& applies_to(Scope s) && {
    scope = std::move(s);
    return std::move(*this);
  }
  ParameterRow&& seeds(SeedRole r) && {
    seed = r;
    return std::move(*this);
  }
};

/// A row from its parts (an empty check accepts every value).
template <class T>
ParameterRow<T> make_row(std::string key, std::string description,
                         std::function<void(T&, const std::string&)> set,
                         std::function<std::string(const T&)> get,
                         std::function<std::string(const T&)> check = nullptr, Domain domain = {}) {
  ParameterRow<T> r;
  r.key = std::move(key);
  r.description = std::move(description);
  r.set = std::move(set);
  r.get = std::move(get);
  if (check) r.check = std::move(check);
  r.domain = std::move(domain);
  return r;
}

/// The rows of S seen through a member of T (a block's rows as rows of the whole configuration).
template <class T, class S, class Get>
ParameterRow<T> lift(const ParameterRow<S>& r, Get part) {
  ParameterRow<T> t = make_row<T>(
      r.key, r.description, [set = r.set, part](T& c, const std::string& v) { set(part(c), v); },
      [get = r.get, part](const T& c) { return get(part(c)); },
      [check = r.check, part](const T& c) { return check(part(c)); }, r.domain);
  t.rule = [rule = r.rule, part](const T& c) { return rule(part(c)); };
  t.matters = [matters = r.matters, part](const T& c) { return matters(part(c)); };
  t.choices = r.choices;
  t.width = r.width;
  t.per_joint = r.per_joint;
  if (r.fit) t.fit = [fit = r.fit, part](T& c, int n) { fit(part(c), n); };
  if (r.joint_check)
    t.joint_check = [check = r.joint_check, part](const T& c, int n) { return check(part(c), n); };
  t.scope = r.scope;
  t.seed = r.seed;
  return t;
}

// Row builders. `field` is a generic lambda returning a reference to the field (RCT_FIELD), so
// one accessor serves set (on T&) and get and check (on const T&).
#define RCT_FIELD(member) \
  [](auto& c) -> auto& { return c.member; }

namespace row_detail {
template <class V>
std::string check_all(const V& v, const Domain& d) {
  for (int i = 0; i < int(v.size()); ++i)
    if (std::string why = d.refuses(double(v[i])); !why.empty()) return why;
  return "";
}
}  // namespace row_detail

template <class T, class F>
ParameterRow<T> number_row(std::string key, std::string doc, F field, Domain d = {}) {
  return make_row<T>(
      std::move(key), std::move(doc),
      [field](T& c, const std::string& v) { field(c) = parse_finite(v); },
      [field](const T& c) { return format_double(field(c)); },
      [field, d](const T& c) { return d.refuses(field(c)); }, d);
}

/// A whole number, refused at set() when it does not fit the field's type (a negative seed in an
/// unsigned one).
template <class T, class F>
ParameterRow<T> integer_row(std::string key, std::string doc, F field, Domain d = {}) {
  using I = std::remove_reference_t<decltype(field(std::declval<T&>()))>;
  return make_row<T>(
      std::move(key), std::move(doc),
      [field](T& c, const std::string& v) { field(c) = whole_number_as<I>(v); },
      [field](const T& c) { return std::to_string(field(c)); },
      [field, d](const T& c) { return d.refuses(double(field(c))); }, d);
}

template <class T, class F>
ParameterRow<T> bool_row(std::string key, std::string doc, F field) {
  return make_row<T>(
      std::move(key), std::move(doc),
      [field](T& c, const std::string& v) { field(c) = parse_bool(v); },
      [field](const T& c) { return bool_text(field(c)); });
}

/// Three numbers ("a,b,c"; one number sets all three) in a Vec3, JointVec or std::array<double,3>.
/// `one_when_equal`: written as one number when all three are equal (the paper's gains).
template <class T, class F>
ParameterRow<T> triple_row(std::string key, std::string doc, F field, Domain d = {},
                           bool one_when_equal = false) {
  ParameterRow<T> r = make_row<T>(
      std::move(key), std::move(doc),
      [field](T& c, const std::string& v) { assign_triple(field(c), parse_triple(v)); },
      [field, one_when_equal](const T& c) { return triple_text(field(c), one_when_equal); },
      [field, d](const T& c) { return row_detail::check_all(field(c), d); }, d);
  r.width = 3;
  return r;
}

/// One number per joint ("a,b,..."; one number sets every joint) in a JointVec: `joints(c)` is the
/// count of the arm c simulates, whose joints a single number fills and whose count check()
/// requires (a value set before the robot is fitted to it: ParameterRow::fit).
/// `one_when_equal`: written as one number when all are equal (the paper's gains).
template <class T, class F, class J>
ParameterRow<T> joint_row(std::string key, std::string doc, F field, J joints, Domain d = {},
                          bool one_when_equal = false) {
  ParameterRow<T> r = make_row<T>(
      std::move(key), std::move(doc),
      [field, joints](T& c, const std::string& v) { field(c) = parse_joint_values(v, joints(c)); },
      [field, one_when_equal](const T& c) { return joint_text(field(c), one_when_equal); },
      [field, joints, d](const T& c) {
        const JointVec& v = field(c);
        if (v.size() != joints(c))
          return std::to_string(v.size()) + " numbers for an arm of " + std::to_string(joints(c)) +
                 " joints (one number sets every joint)";
        return row_detail::check_all(v, d);
      },
      d);
  r.width = 3;
  r.per_joint = true;
  r.fit = [field](T& c, int n) {
    JointVec& v = field(c);
    if (v.size() > 0 && v.size() != n && (v.array() == v[0]).all()) v = JointVec::Constant(n, v[0]);
  };
  return r;
}

/// A name parsed by `parse` and written by to_string (an enum), one of `choices` (each is checked
/// to parse and to read back as itself: std::logic_error otherwise).
template <class T, class F, class Parse>
ParameterRow<T> choice_row(std::string key, std::string doc, F field, Parse parse,
                           std::vector<std::string> choices) {
  for (const std::string& c : choices)
    if (std::string(to_string(parse(c))) != c)
      throw std::logic_error("parameter '" + key + "': choice '" + c + "' does not read back");
  ParameterRow<T> r = make_row<T>(
      std::move(key), std::move(doc),
      [field, parse](T& c, const std::string& v) { field(c) = parse(trim(v)); },
      [field](const T& c) { return std::string(to_string(field(c))); });
  r.choices = std::move(choices);
  return r;
}

/// A string naming a member of a registry, one of `choices` (its names): set() refuses any other
/// name with "<kind> 'x' is not one of: a, b, ...".
template <class T, class F>
ParameterRow<T> registered_row(std::string key, std::string doc, F field,
                               std::vector<std::string> choices, std::string kind) {
  ParameterRow<T> r = make_row<T>(
      std::move(key), std::move(doc),
      [field, choices, kind](T& c, const std::string& v) {
        const std::string name = trim(v);
        for (const std::string& n : choices)
          if (n == name) {
            field(c) = name;
            return;
          }
        std::string all;
        for (const std::string& n : choices) all += (all.empty() ? "" : ", ") + n;
        throw std::invalid_argument(kind + " '" + name + "' is not one of: " + all);
      },
      [field](const T& c) { return std::string(field(c)); });
  r.choices = std::move(choices);
  return r;
}

/// Free text (a registered name), checked by `check`.
template <class T, class F>
ParameterRow<T> name_row(std::string key, std::string doc, F field,
                         std::function<std::string(const T&)> check) {
  return make_row<T>(
      std::move(key), std::move(doc), [field](T& c, const std::string& v) { field(c) = trim(v); },
      [field](const T& c) { return std::string(field(c)); }, std::move(check));
}

}  // namespace rct
