#include "fuzz_input.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "rct/config/parameters.hpp"

namespace rct::fuzz {

namespace {

std::filesystem::path make_workspace() {
  std::string pattern = (std::filesystem::temp_directory_path() / "rct-fuzz-XXXXXX").string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) {
    std::perror("mkdtemp");
    std::abort();
  }
  const std::filesystem::path dir(buf.data());
  for (const auto& e : std::filesystem::directory_iterator(RCT_FUZZ_EXPERIMENTS_DIR))
    if (e.is_regular_file()) std::filesystem::copy_file(e.path(), dir / e.path().filename());
  return dir;
}

}  // namespace

const std::filesystem::path& workspace() {
  static const std::filesystem::path dir = make_workspace();
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    });
    return true;
  }();
  (void)cleanup;
  return dir;
}

std::filesystem::path write_input(const std::string& name, const std::string& text) {
  const std::filesystem::path p = workspace() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p;
}

void expect_clear_message(const std::exception& e) {
  const std::string m = e.what();
  if (m.empty()) finding("a refusal without a message");
  if (m.find('\n') != std::string::npos) finding("a refusal of more than one line: " + m);
}

void expect_parameters_round_trip(const RunConfig& cfg) {
  RunConfig copy;
  std::string key;
  try {
    // A named gain set gives K_P and K_D (writing them too would make the set "custom"); a custom
    // set is K_P and K_D.
    const bool named_gains = get_parameter(cfg, "gains.set") != "custom";
    for (const ParameterSpec& p : parameter_specs()) {
      key = p.key;
      if (named_gains ? key == "gains.kp" || key == "gains.kd" : key == "gains.set") continue;
      set_parameter(copy, key, get_parameter(cfg, key));
    }
    key.clear();
    validate(copy);
  } catch (const std::exception& e) {
    finding("an accepted configuration does not read back (" + key + "): " + e.what());
  }
  for (const ParameterSpec& p : parameter_specs())
    if (get_parameter(copy, p.key) != get_parameter(cfg, p.key))
      finding(p.key + " reads back as " + get_parameter(copy, p.key) + ", not " +
              get_parameter(cfg, p.key));
}

void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace rct::fuzz
