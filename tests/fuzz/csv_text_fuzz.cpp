// The CSV reader every results reader uses, and the study report over it (rct report): parsing
// what csv_cell wrote gives back the same cells.
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/report/study_report.hpp"

using namespace rct;

namespace {

std::string written(const std::vector<std::vector<std::string>>& rows) {
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + csv_cell(row[i]);
    out += "\n";
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  std::vector<std::vector<std::string>> rows;
  if (fuzz::accepted([&] { rows = parse_csv(text, "fuzz.csv"); })) {
    std::vector<std::vector<std::string>> again;
    try {
      again = parse_csv(written(rows), "fuzz-written.csv");
    } catch (const std::exception& e) {
      fuzz::finding(std::string("written cells do not parse: ") + e.what());
    }
    if (again != rows) fuzz::finding("written cells parse to other cells");
  }
  fuzz::accepted([&] {
    const StudyData d = study_from_csv("fuzz", text, "fuzz.csv");
    const StudySummary s = summarise(d);
    (void)summary_csv(s);
    (void)report_markdown({s}, {{}});  // no figures: one empty list for the one study
  });
  return 0;
}
