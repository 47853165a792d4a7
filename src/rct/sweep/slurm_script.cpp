#include "rct/sweep/slurm_script.hpp"

#include <stdexcept>

namespace rct {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::pair<std::string, std::string>> slurm_scripts(const SlurmOptions& o) {
  if (o.shards < 1) throw std::invalid_argument("--shards must be at least 1");
  if (o.jobs_per_task < 1) throw std::invalid_argument("--jobs must be at least 1");
  const std::string logs = o.out_dir + "/slurm";
  std::string common;
  if (!o.partition.empty()) common += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time_limit.empty()) common += "#SBATCH --time=" + o.time_limit + "\n";
  std::string sets;
  for (const std::string& s : o.sets) sets += " --set " + shell_quote(s);
  if (o.quick) sets += " --quick";

  const std::string array =
      "#!/bin/sh\n"
      "# One array task per shard: task K of N runs `rct sweep --shard K/N`.\n"
      "#SBATCH --job-name=rct-sweep\n"
      "#SBATCH --array=1-" +
      std::to_string(o.shards) +
      "\n"
      "#SBATCH --cpus-per-task=" +
      std::to_string(o.jobs_per_task) +
      "\n"
      "#SBATCH --output=" +
      logs + "/shard-%a.log\n" + common +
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
