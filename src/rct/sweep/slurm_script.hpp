// Slurm job scripts for a sweep: a job array with one task per shard, and a merge job that
// depends on it. The scheduler does the distribution; rct only runs its shard.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rct {

struct SlurmOptions {
  std::string rct;                ///< absolute path of the rct executable
  std::string sweep_file;         ///< absolute
  std::string out_dir;            ///< absolute; scripts go to OUT/slurm/
  std::vector<std::string> sets;  ///< --set key=value, passed on to every task
  bool quick = false;             ///< --quick, passed on
  int shards = 1;
  int jobs_per_task = 1;   ///< --jobs of each task, and its --cpus-per-task
  std::string partition;   ///< empty: the cluster's default
  std::string time_limit;  ///< empty: the partition's default
};

/// (file name, content) of sweep.sbatch, merge.sbatch and submit.sh.
std::vector<std::pair<std::string, std::string>> slurm_scripts(const SlurmOptions& o);

/// Single-quotes a word for sh.
std::string shell_quote(const std::string& s);

}  // namespace rct
