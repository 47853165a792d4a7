// The files of a sweep directory: a manifest of the sweep's run ids, one CSV per shard that
// grows by whole rows, and the merge of the shards into one tidy CSV.
//
//   DIR/manifest.txt          the sweep file, its hash, every run id
//   DIR/shard-K-of-N.csv      one row per finished run of shard K (any order)
//   DIR/traces/<id>.csv       the eta search of a tuned run
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rct/io/line_log.hpp"
#include "rct/sim/closed_loop.hpp"
#include "rct/sweep/sweep_plan.hpp"

namespace rct {

/// Header of shard and merged CSVs: id, gain_tuned, tune_evaluations, then the measures and every
/// parameter (as metrics.csv, without the wall time, so that reruns give identical bytes).
std::string sweep_csv_header();

/// One row (with its newline).
std::string sweep_csv_row(const SweepRun& run, const RunConfig& ran, const RunResult& r,
                          int tune_evaluations);

std::filesystem::path shard_path(const std::filesystem::path& dir, int k, int n);

/// Writes DIR/manifest.txt (atomically) for the plan.
void write_manifest(const std::filesystem::path& dir, const SweepPlan& plan);

struct Manifest {
  std::string source, hash;
  std::vector<std::string> ids;
};
/// Throws std::runtime_error when DIR has no readable manifest.
Manifest read_manifest(const std::filesystem::path& dir);

/// Refuses to resume into DIR when its manifest is another sweep's: one with runs this plan does
/// not hold (a plan that extends or reorders it resumes; its finished runs are reused). Throws
/// std::runtime_error naming the file and what to do; nothing when DIR has no manifest.
void check_resumable(const std::filesystem::path& dir, const SweepPlan& plan);

/// Complete rows of every shard file in DIR, by id (a torn last line is ignored). Throws when
/// two files hold different rows for one id.
std::map<std::string, std::string> read_shard_rows(const std::filesystem::path& dir);

/// Appends whole rows to one shard file (a LineLog). Opening it upgrades an older version's shard
/// in place, repairs a torn last line left by a killed process and writes the header to a new
/// file; each append is one write(2) of a complete line.
class ShardWriter {
 public:
  explicit ShardWriter(const std::filesystem::path& path);
  ~ShardWriter();
  ShardWriter(const ShardWriter&) = delete;
  ShardWriter& operator=(const ShardWriter&) = delete;
  void append(const std::string& row);  ///< thread-safe

 private:
  std::unique_ptr<LineLog> log_;
};

struct MergeResult {
  std::string csv;                   ///< header + rows sorted by id
  std::vector<std::string> missing;  ///< ids of the manifest without a row
};

/// Merges DIR's shards. Throws std::runtime_error naming the file when a shard holds rows of
/// another sweep (ids the manifest does not list).
MergeResult merge_shards(const std::filesystem::path& dir);

}  // namespace rct
