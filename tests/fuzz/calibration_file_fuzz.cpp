// Calibration files (rct calibrate, experiments/calibrate-*.toml), with and without --quick; the
// experiment and targets they name resolve among the shipped files.
#include "fuzz_input.hpp"
#include "rct/calibrate/calibration_file.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("fuzz-calibration.toml", fuzz::text_of(data, size));
  for (const bool quick : {false, true}) {
    CalibrationSpec spec;
    if (!fuzz::accepted([&] { spec = load_calibration(file, quick); })) continue;
    if (spec.targets.empty()) fuzz::finding("a calibration accepted without targets");
    if (spec.free.empty()) fuzz::finding("a calibration accepted with nothing free");
  }
  return 0;
}
