// --set key=value (one option per line of the input), applied and validated as rct run does; an
// accepted configuration reads back through its parameters' text.
#include <sstream>
#include <vector>

#include "fuzz_input.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/config_file.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream lines(fuzz::text_of(data, size));
  RunConfig cfg;
  if (!fuzz::accepted([&] {
        std::vector<Assignment> sets;
        for (std::string line; std::getline(lines, line);) sets.push_back(parse_set_option(line));
        apply_assignments(cfg, sets);
        validate(cfg);
      }))
    return 0;
  fuzz::expect_parameters_round_trip(cfg);
  return 0;
}
