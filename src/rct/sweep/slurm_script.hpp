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
  int jobs_per_task = 1;      ///< --jobs of each task, and its --cpus-per-task
  std::string partition;      ///< empty: the cluster's default
  std::string time_limit;     ///< empty: the partition's default
  std::string account, qos;   ///< empty: the user's defaults
  std::string mem;            ///< memory per task (Slurm's syntax: 500M, 2G); empty: the default
  int array_parallelism = 0;  ///< at most this many tasks at once (--array=1-N%M); 0: no limit
  /// Seconds before the time limit at which Slurm sends SIGTERM to rct (--signal=B:TERM@S), so
  /// that a task stops between runs with its records whole; 0: not asked.
  int signal_before_s = 0;
  std::vector<std::string> sbatch_lines;  ///< more #SBATCH options, each as written ("--exclusive")
};

/// (file name, content) of sweep.sbatch, merge.sbatch and submit.sh. Throws std::invalid_argument
/// naming the option for a value Slurm would misread (a newline, a malformed --mem, ...).
std::vector<std::pair<std::string, std::string>> slurm_scripts(const SlurmOptions& o);

/// Single-quotes a word for sh.
std::string shell_quote(const std::string& s);

}  // namespace rct
