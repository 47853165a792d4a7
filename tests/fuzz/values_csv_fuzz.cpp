// Values files: the paper's table values (experiments/paper_tables.csv) and a calibration's
// targets, which share the layout. Accepted measures are finite and positive (a calibration takes
// their logs), eta and alpha finite and not negative.
#include <cmath>
#include <map>
#include <optional>

#include "fuzz_input.hpp"
#include "rct/paper/paper_values.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("fuzz-values.csv", fuzz::text_of(data, size));
  std::map<std::string, PaperValues> values;
  if (!fuzz::accepted([&] { values = read_paper_values(file); })) return 0;
  for (const auto& [key, v] : values) {
    for (const double x : {v.ep, v.ev, v.ec})
      if (!std::isfinite(x) || !(x > 0))
        fuzz::finding(key + ": a measure accepted as " + std::to_string(x));
    for (const std::optional<double>& x : {v.eta, v.alpha})
      if (x && (!std::isfinite(*x) || *x < 0))
        fuzz::finding(key + ": eta or alpha accepted as " + std::to_string(*x));
  }
  return 0;
}
