// Run configuration files (rct run --config FILE): flattened, applied and validated as the CLI
// does; an accepted configuration reads back through its parameters' text.
#include "fuzz_input.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/config_file.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("fuzz-config.toml", fuzz::text_of(data, size));
  RunConfig cfg;
  if (!fuzz::accepted([&] {
        apply_assignments(cfg, read_toml_assignments(file));
        validate(cfg);
      }))
    return 0;
  fuzz::expect_parameters_round_trip(cfg);
  return 0;
}
