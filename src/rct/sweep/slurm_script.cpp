#include "rct/sweep/slurm_script.hpp"

#include <stdexcept>

namespace rct {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

namespace {

// One word Slurm reads from an #SBATCH line: no whitespace (it would end the value there).
void check_word(const std::string& option, const std::string& value) {
  if (value.find_first_of(" \t\r\n") != std::string::npos)
    throw std::invalid_argument(option + " '" + value + "': no spaces or line breaks");
}

// Refuses options Slurm would misread, naming the option.
void check_options(const SlurmOptions& o) {
  if (o.shards < 1) throw std::invalid_argument("--shards must be at least 1");
  if (o.jobs_per_task < 1) throw std::invalid_argument("--jobs must be at least 1");
  if (o.array_parallelism < 0)
    throw std::invalid_argument("--array-parallelism must be at least 1 (0: no limit)");
  if (o.signal_before_s < 0) throw std::invalid_argument("--signal-before must be >= 0 seconds");
  check_word("--partition", o.partition);
  check_word("--time", o.time_limit);
  check_word("--account", o.account);
  check_word("--qos", o.qos);
  check_word("--mem", o.mem);
  if (!o.mem.empty()) {
    const std::size_t digits = o.mem.find_first_not_of("0123456789");
    if (digits == 0 || (digits != std::string::npos &&
                        (digits + 1 != o.mem.size() ||
                         std::string("KMGT").find(o.mem[digits]) == std::string::npos)))
      throw std::invalid_argument("--mem '" + o.mem +
                                  "': expected a whole number with an optional K, M, G or T");
  }
  for (const std::string& line : o.sbatch_lines)
    if (line.empty() || line[0] != '-' || line.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("--sbatch '" + line +
                                  "': expected one sbatch option on one line, e.g. --exclusive");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> slurm_scripts(const SlurmOptions& o) {
  check_options(o);
  const std::string logs = o.out_dir + "/slurm";
  std::string common;
  if (!o.partition.empty()) common += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) common += "#SBATCH --time=" + o.time_limit + "\n";
  if (!o.account.empty()) common += "#SBATCH --account=" + o.account + "\n";
  if (!o.qos.empty()) common += "#SBATCH --qos=" + o.qos + "\n";
  if (!o.mem.empty()) common += "#SBATCH --mem=" + o.mem + "\n";
  for (const std::string& line : o.sbatch_lines) common += "#SBATCH " + line + "\n";
  // The batch shell execs rct, so B: (the batch step) reaches rct's SIGTERM handler.
  const std::string signal =
      o.signal_before_s > 0 ? "#SBATCH --signal=B:TERM@" + std::to_string(o.signal_before_s) + "\n"
                            : std::string();
  std::string sets;
  for (const std::string& s : o.sets) sets += " --set " + shell_quote(s);
  if (o.quick) sets += " --quick";

  const std::string array =
      "#!/bin/sh\n"
      "# One array task per shard: task K of N runs `rct sweep --shard K/N`.\n"
      "#SBATCH --job-name=rct-sweep\n"
      "#SBATCH --array=1-" +
      std::to_string(o.shards) +
      (o.array_parallelism > 0 ? "%" + std::to_string(o.array_parallelism) : std::string()) +
      "\n"
      "#SBATCH --cpus-per-task=" +
      std::to_string(o.jobs_per_task) +
      "\n"
      "#SBATCH --output=" +
      logs + "/shard-%a.log\n" + common + signal +
      "set -eu\n"
      "exec " +
      shell_quote(o.rct) + " sweep " + shell_quote(o.sweep_file) + " --out " +
      shell_quote(o.out_dir) + sets + " --jobs " + std::to_string(o.jobs_per_task) +
      " --quiet --shard \"${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}\"\n";
  const std::string merge =
      "#!/bin/sh\n"
      "# Runs after every array task succeeded (see submit.sh).\n"
      "#SBATCH --job-name=rct-merge\n"
      "#SBATCH --output=" +
      logs + "/merge.log\n" + common +
      "set -eu\n"
      "exec " +
      shell_quote(o.rct) + " merge " + shell_quote(o.out_dir) + " -o " +
      shell_quote(o.out_dir + "/merged.csv") + "\n";
  const std::string submit =
      "#!/bin/sh\n"
      "# Submits the shard array and the merge job that waits for it.\n"
      "set -eu\n"
      "here=$(cd \"$(dirname \"$0\")\" && pwd)\n"
      "array=$(sbatch --parsable \"$here/sweep.sbatch\")\n"
      "array=${array%%;*}\n"
      "merge=$(sbatch --parsable --dependency=afterok:\"$array\" \"$here/merge.sbatch\")\n"
      "merge=${merge%%;*}\n"
      "echo \"submitted array job $array (" +
      std::to_string(o.shards) + " shards) and merge job $merge; result: " + o.out_dir +
      "/merged.csv\"\n";
  return {{"sweep.sbatch", array}, {"merge.sbatch", merge}, {"submit.sh", submit}};
}

}  // namespace rct
