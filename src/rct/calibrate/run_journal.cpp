#include "rct/calibrate/run_journal.hpp"

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "rct/experiment/run_id.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/params/parameter_text.hpp"

namespace rct {

namespace {

std::string journal_header(const std::string& build) {
  return "rct-calibration-journal 1 " + build +
         "\nid,Ep,Ev,Ec,diverged,diverged_fraction,simulations\n";
}

// A number as format_double wrote it (nan and inf included), the whole cell.
bool read_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// A count as std::to_string wrote it: a whole number >= 0 (a double out of long's range once
// reached a conversion here: found by fuzzing).
bool read_count(const std::string& s, long& v) {
  try {
    v = parse_whole_number(s);
  } catch (const std::invalid_argument&) {
    return false;
  }
  return v >= 0;
}

// The log, or the reason it cannot be this build's journal.
LineLog open_log(const std::filesystem::path& path, const std::string& build) {
  try {
    return LineLog(path, journal_header(build));
  } catch (const ForeignLogFile&) {
    std::string first;
    if (const auto t = read_text_file(path)) first = t->substr(0, t->find('\n'));
    throw std::runtime_error(path.string() + ": the runs of another build of rct (" + first +
                             "), which may compute them differently; delete it to rerun them");
  }
}

}  // namespace

std::filesystem::path journal_path(const std::filesystem::path& out) {
  return out / ".runs-journal.csv";
}

RunJournal::RunJournal(const std::filesystem::path& path, const std::string& build)
    : path_(path), log_(open_log(path, build)) {
  long line = 2;  // the header's two lines
  for (const std::vector<std::string>& c : parse_csv(log_.kept(), path.string())) {
    ++line;
    JournalEntry e;
    long simulations = -1;
    const bool ok = c.size() == 7 && is_run_id(c[0]) && read_number(c[1], e.ep) &&
                    read_number(c[2], e.ev) && read_number(c[3], e.ec) &&
                    (c[4] == "true" || c[4] == "false") && read_number(c[5], e.diverged_fraction) &&
                    read_count(c[6], simulations);
    if (!ok)
      throw std::runtime_error(path.string() + ":" + std::to_string(line) +
                               ": not a line as rct writes them (garbled?); delete that line to "
                               "rerun its run");
    e.diverged = c[4] == "true";
    e.simulations = simulations;
    runs_[c[0]] = e;
  }
}

std::optional<JournalEntry> RunJournal::find(const std::string& id) const {
  const std::lock_guard lock(mutex_);
  const auto it = runs_.find(id);
  if (it == runs_.end()) return std::nullopt;
  return it->second;
}

void RunJournal::record(const std::string& id, const JournalEntry& e) {
  log_.append(id + "," + format_double(e.ep) + "," + format_double(e.ev) + "," +
              format_double(e.ec) + "," + (e.diverged ? "true" : "false") + "," +
              format_double(e.diverged_fraction) + "," + std::to_string(e.simulations) + "\n");
  const std::lock_guard lock(mutex_);
  runs_[id] = e;
}

std::size_t RunJournal::size() const {
  const std::lock_guard lock(mutex_);
  return runs_.size();
}

}  // namespace rct
