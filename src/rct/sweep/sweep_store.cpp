#include "rct/sweep/sweep_store.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "rct/config/parameters.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/line_log.hpp"

namespace rct {

namespace {

// Version 2: run ids v2 (config/run_identity.hpp). A version-1 directory's ids cannot be matched.
const char* kManifestMagic = "rct-sweep-manifest 2";
const char* kManifestV1 = "rct-sweep-manifest 1";

const std::vector<std::size_t>& kept_columns() {  // metrics columns without wall_s
  static const std::vector<std::size_t> keep = [] {
    std::vector<std::size_t> k;
    const std::vector<std::string> c = metrics_columns();
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c[i] != "wall_s") k.push_back(i);
    return k;
  }();
  return keep;
}

std::string read_whole(const std::filesystem::path& p) {
  auto text = read_text_file(p);
  if (!text) throw std::runtime_error("cannot read " + p.string());
  return std::move(*text);
}

// "shard-K-of-N.csv" with K, N digits.
bool is_shard_name(const std::string& n) {
  const std::string head = "shard-", mid = "-of-", tail = ".csv";
  if (n.size() <= head.size() + mid.size() + tail.size() || n.rfind(head, 0) != 0 ||
      n.compare(n.size() - tail.size(), tail.size(), tail) != 0)
    return false;
  const std::string core = n.substr(head.size(), n.size() - head.size() - tail.size());
  const auto m = core.find(mid);
  if (m == std::string::npos || m == 0 || m + mid.size() >= core.size()) return false;
  const auto digits = [](const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  return digits(core.substr(0, m)) && digits(core.substr(m + mid.size()));
}

std::vector<std::filesystem::path> shard_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_shard_name(e.path().filename().string()))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::string sweep_csv_header() {
  std::string h = "id,gain_tuned,tune_evaluations";
  const std::vector<std::string> c = metrics_columns();
  for (std::size_t i : kept_columns()) h += "," + c[i];
  return h + "\n";
}

std::string sweep_csv_row(const SweepRun& run, const RunConfig& ran, const RunResult& r,
                          int tune_evaluations) {
  const std::vector<std::string> v = metrics_values(ran, r);
  std::string row =
      run.id + "," + (run.tuned ? "true" : "false") + "," + std::to_string(tune_evaluations);
  for (std::size_t i : kept_columns()) row += "," + v[i];
  return row + "\n";
}

std::filesystem::path shard_path(const std::filesystem::path& dir, int k, int n) {
  return dir / ("shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".csv");
}

void write_manifest(const std::filesystem::path& dir, const SweepPlan& plan) {
  std::string s = std::string(kManifestMagic) + "\nsource " + plan.source + "\nhash " + plan.hash +
                  "\nruns " + std::to_string(plan.runs.size()) + "\n";
  for (const SweepRun& r : plan.runs) s += "id " + r.id + "\n";
  write_file_atomically(dir / "manifest.txt", s);
}

Manifest read_manifest(const std::filesystem::path& dir) {
  const std::filesystem::path p = dir / "manifest.txt";
  std::ifstream in(p);
  if (!in)
    throw std::runtime_error(p.string() +
                             ": no sweep manifest (is this an `rct sweep` directory?)");
  std::string line;
  if (std::getline(in, line) && line == kManifestV1)
    throw std::runtime_error(p.string() +
                             ": written by an rct before run ids v2, whose ids this version does "
                             "not match; sweep into a new directory");
  if (!in || line != kManifestMagic)
    throw std::runtime_error(p.string() + ": not an rct sweep manifest");
  Manifest m;
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    const std::string key = line.substr(0, sp),
                      value = sp == std::string::npos ? "" : line.substr(sp + 1);
    if (key == "source")
      m.source = value;
    else if (key == "hash")
      m.hash = value;
    else if (key == "id")
      m.ids.push_back(value);
  }
  return m;
}

void check_resumable(const std::filesystem::path& dir, const SweepPlan& plan) {
  if (!std::filesystem::exists(dir / "manifest.txt")) return;
  const Manifest m = read_manifest(dir);
  if (m.hash == plan.hash) return;
  std::set<std::string> ids;
  for (const SweepRun& r : plan.runs) ids.insert(r.id);
  long foreign = 0;
  for (const std::string& id : m.ids) foreign += !ids.count(id);
  if (foreign > 0)
    throw std::runtime_error((dir / "manifest.txt").string() + ": the manifest of another sweep (" +
                             (m.source.empty() ? "unnamed" : m.source) + ", " +
                             std::to_string(foreign) + " of its " + std::to_string(m.ids.size()) +
                             " runs are not in " + plan.source +
                             "); sweep into a new directory, or remove this one to start over");
}

namespace {

struct ShardRow {
  std::string id, line;  ///< line with its newline
};

// A shard written before parameter keys were added, or before a column was renamed: the same
// columns but for some parameter keys, which ran at their defaults (so their run ids are those of
// this version), and older spellings (current_column_name). Its complete rows in this version's
// columns, those keys at their defaults; nullopt when it is not such a file.
std::optional<std::string> upgraded_shard(const std::string& text, const std::string& origin) {
  const std::size_t eol = text.find('\n');
  if (eol == std::string::npos) return std::nullopt;
  const std::vector<std::vector<std::string>> head = parse_csv(text.substr(0, eol + 1), origin);
  if (head.size() != 1) return std::nullopt;
  const std::vector<std::string>& old = head[0];
  std::vector<std::string> now = {"id", "gain_tuned", "tune_evaluations"};
  const std::vector<std::string> c = metrics_columns();
  for (std::size_t i : kept_columns()) now.push_back(c[i]);
  std::map<std::string, std::size_t> where;
  for (std::size_t i = 0; i < old.size(); ++i) where[current_column_name(old[i])] = i;
  const RunConfig defaults;
  std::vector<std::string> fill(now.size());
  for (std::size_t i = 0; i < now.size(); ++i) {
    if (where.count(now[i])) continue;
    try {
      fill[i] = csv_cell(get_parameter(defaults, now[i]));  // only a parameter may be missing
    } catch (const ConfigError&) {
      return std::nullopt;
    }
  }
  if (where.size() != old.size()) return std::nullopt;
  for (const std::string& o : old)
    if (std::find(now.begin(), now.end(), current_column_name(o)) == now.end()) return std::nullopt;
  const std::size_t last = text.rfind('\n');
  std::string out = sweep_csv_header();
  for (const std::vector<std::string>& row : parse_csv(text.substr(eol + 1, last - eol), origin)) {
    if (row.size() != old.size()) return std::nullopt;
    std::string line;
    for (std::size_t i = 0; i < now.size(); ++i) {
      const auto it = where.find(now[i]);
      line += (i ? "," : "") + (it == where.end() ? fill[i] : csv_cell(row[it->second]));
    }
    out += line + "\n";
  }
  return out;
}

// One CSV row of exactly `columns` cells.
bool one_row_of(const std::string& line, std::size_t columns) {
  try {
    const std::vector<std::vector<std::string>> r = parse_csv(line, "row");
    return r.size() == 1 && r[0].size() == columns;
  } catch (const std::runtime_error&) {
    return false;
  }
}

// The complete rows of one shard file (a torn last line, or a torn header, is not a row).
std::vector<ShardRow> complete_rows(const std::filesystem::path& file) {
  const std::string header = sweep_csv_header();
  std::string text = read_whole(file);
  if (text.compare(0, header.size(), header) != 0)
    if (std::optional<std::string> up = upgraded_shard(text, file.string())) text = std::move(*up);
  if (text.compare(0, header.size(), header) != 0) {
    if (text.size() < header.size() && header.compare(0, text.size(), text) == 0) return {};
    throw std::runtime_error(
        file.string() + ": its header is not this version's (written by another rct?); merge " +
        "it with the rct that wrote it, or sweep into a new directory");
  }
  // Every complete line must be a row as rct writes it: a run id and one cell per column. A
  // garbled one (a disk error, an edit) is named rather than merged or taken for another sweep's.
  const std::size_t columns = std::size_t(std::count(header.begin(), header.end(), ',')) + 1;
  std::vector<ShardRow> rows;
  long line_number = 1;
  for (std::size_t pos = header.size(), end; (end = text.find('\n', pos)) != std::string::npos;
       pos = end + 1) {
    ++line_number;
    std::string line = text.substr(pos, end + 1 - pos);
    std::string id = line.substr(0, line.find(','));
    if (!is_run_id(id) || !one_row_of(line, columns))
      throw std::runtime_error(file.string() + ":" + std::to_string(line_number) +
                               ": not a row as rct writes them (garbled?); delete that line and "
                               "rerun to redo its run");
    rows.push_back({std::move(id), std::move(line)});
  }
  return rows;
}

// Adds one file's rows by id; the same id must have the same row wherever it stands.
void add_rows(std::map<std::string, std::string>& rows, std::map<std::string, std::string>& from,
              const std::filesystem::path& file, const std::vector<ShardRow>& add) {
  for (const ShardRow& r : add) {
    if (const auto it = rows.find(r.id); it != rows.end() && it->second != r.line)
      throw std::runtime_error(file.string() + ": run " + r.id + " differs from its row in " +
                               from[r.id]);
    rows[r.id] = r.line;
    from[r.id] = file.filename().string();
  }
}

}  // namespace

std::map<std::string, std::string> read_shard_rows(const std::filesystem::path& dir) {
  std::map<std::string, std::string> rows, from;
  for (const auto& file : shard_files(dir)) add_rows(rows, from, file, complete_rows(file));
  return rows;
}

namespace {

// The shard in this version's columns before rows are added (an older shard upgraded in place),
// so that the log's header check sees this version's header.
const std::filesystem::path& upgraded_in_place(const std::filesystem::path& path) {
  const std::string header = sweep_csv_header();
  if (!std::filesystem::exists(path)) return path;
  const std::string text = read_whole(path);
  if (!text.empty() && text.compare(0, header.size(), header) != 0)
    if (std::optional<std::string> up = upgraded_shard(text, path.string()))
      write_file_atomically(path, *up);
  return path;
}

std::unique_ptr<LineLog> open_shard(const std::filesystem::path& path) {
  try {
    return std::make_unique<LineLog>(upgraded_in_place(path), sweep_csv_header());
  } catch (const ForeignLogFile&) {
    throw std::runtime_error(path.string() +
                             ": its header is not this version's (written by another rct?); merge "
                             "it with the rct that wrote it, or sweep into a new directory");
  }
}

}  // namespace

ShardWriter::ShardWriter(const std::filesystem::path& path) : log_(open_shard(path)) {}

ShardWriter::~ShardWriter() = default;

void ShardWriter::append(const std::string& row) { log_->append(row); }

MergeResult merge_shards(const std::filesystem::path& dir) {
  const Manifest m = read_manifest(dir);
  const std::set<std::string> ids(m.ids.begin(), m.ids.end());
  std::map<std::string, std::string> rows, from;
  for (const auto& file : shard_files(dir)) {
    const std::vector<ShardRow> add = complete_rows(file);
    // Foreign rows are named by file, so that the offending shard can be found.
    long foreign = 0;
    std::string example;
    for (const ShardRow& r : add)
      if (!ids.count(r.id) && foreign++ == 0) example = r.id;
    if (foreign > 0)
      throw std::runtime_error(file.string() + ": " + std::to_string(foreign) +
                               " rows of another sweep (e.g. run " + example + "), not of sweep " +
                               m.hash + " (" + m.source + ")");
    add_rows(rows, from, file, add);
  }
  MergeResult r;
  r.csv = sweep_csv_header();
  for (const std::string& id : m.ids) {
    const auto it = rows.find(id);
    if (it == rows.end()) {
      r.missing.push_back(id);
    } else {
      r.csv += it->second;
    }
  }
  return r;
}

}  // namespace rct
