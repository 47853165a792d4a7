// Values files: the paper's table values (experiments/paper_tables.csv) and a calibration's
// targets, which share the layout. Accepted values are finite and positive.
#include <cmath>
#include <map>

#include "fuzz_input.hpp"
#include "rct/paper/paper_values.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("fuzz-values.csv", fuzz::text_of(data, size));
  std::map<std::string, PaperValues> values;
  if (!fuzz::accepted([&] { values = read_paper_values(file); })) return 0;
  for (const auto& [key, v] : values)
    for (const double x : {v.ep, v.ev, v.ec})
      if (!std::isfinite(x) || x < 0)
        fuzz::finding(key + ": a measure accepted as " + std::to_string(x));
  return 0;
}
