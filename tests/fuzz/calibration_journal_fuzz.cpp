// A calibration's journal (DIR/.runs-journal.csv, read when rct calibrate resumes), for a build
// named "fuzz". An accepted journal is reread to the same runs after a run is recorded in it.
#include <optional>
#include <string>

#include "fuzz_input.hpp"
#include "rct/calibrate/run_journal.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::write_input("fuzz-journal.csv", fuzz::text_of(data, size));
  std::optional<RunJournal> journal;
  if (!fuzz::accepted([&] { journal.emplace(file, "fuzz"); })) return 0;
  const std::size_t kept = journal->size();
  const std::string id = "00000000000000ff";
  const bool had = journal->find(id).has_value();
  journal->record(id, {1.5e-3, 0.25, 4e-4, false, 1.0, 27});
  journal.reset();
  try {
    const RunJournal again(file, "fuzz");
    if (again.size() != kept + (had ? 0 : 1)) fuzz::finding("a recorded run was lost or doubled");
    const std::optional<JournalEntry> e = again.find(id);
    if (!e || e->ep != 1.5e-3 || e->ev != 0.25 || e->ec != 4e-4 || e->diverged ||
        e->diverged_fraction != 1.0 || e->simulations != 27)
      fuzz::finding("a recorded run reads back otherwise");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a journal that read is refused after a record: ") + e.what());
  }
  return 0;
}
