// `rct sweep`: run (one shard of) a parameter sweep, resumably; or emit Slurm scripts for it.
#include <unistd.h>

#include <climits>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/progress_line.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/sweep/shard_estimate.hpp"
#include "rct/sweep/slurm_script.hpp"
#include "rct/sweep/sweep_runner.hpp"
#include "rct/sweep/sweep_store.hpp"

namespace rct::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_sigint(int) { g_stop = true; }

struct SweepCommand {
  std::string file, out, shard = "1/1", emit, partition, time_limit, account, qos, mem;
  std::vector<std::string> sbatch_lines;
  int array_parallelism = 0, signal_before_s = 120;
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  int shards = 0;
  std::vector<std::string> sets;
  bool quiet = false, dry_run = false, resume = true, quick = false;
};

ShardSpec parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      const int k = std::stoi(s.substr(0, slash), &a), n = std::stoi(s.substr(slash + 1), &b);
      if (a == slash && b == s.size() - slash - 1 && n >= 1 && k >= 1 && k <= n) return {k, n};
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("--shard '" + s + "': expected K/N with 1 <= K <= N, e.g. 2/8");
}

// "40 s", "2.5 min", "3.1 h": the estimate's precision, no more.
std::string duration_text(double s) {
  char buf[32];
  if (s < 90)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400)
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

std::string absolute(const std::string& p) {
  return std::filesystem::absolute(p).lexically_normal().string();
}

std::string self_path() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the rct executable (/proc/self/exe)");
  return std::string(buf, std::size_t(n));
}

void emit_slurm(const SweepCommand& o, const SweepPlan& plan) {
  SlurmOptions s;
  s.rct = self_path();
  s.sweep_file = absolute(o.file);
  s.out_dir = absolute(o.out);
  s.sets = o.sets;
  s.quick = o.quick;
  s.shards =
      o.shards > 0 ? o.shards : std::max<int>(1, int(std::min<std::size_t>(plan.runs.size(), 16)));
  s.jobs_per_task = o.jobs;
  s.partition = o.partition;
  s.time_limit = o.time_limit;
  s.account = o.account;
  s.qos = o.qos;
  s.mem = o.mem;
  s.array_parallelism = o.array_parallelism;
  s.signal_before_s = o.signal_before_s;
  s.sbatch_lines = o.sbatch_lines;
  const std::filesystem::path dir = std::filesystem::path(s.out_dir) / "slurm";
  for (const auto& [name, text] : slurm_scripts(s)) write_file_atomically(dir / name, text);
  std::cout << "wrote " << dir.string()
            << "/{sweep.sbatch,merge.sbatch,submit.sh}: " << plan.runs.size() << " runs in "
            << s.shards << " shards\nsubmit with: sh " << (dir / "submit.sh").string() << "\n";
}

void sweep(const SweepCommand& o) {
  if (o.jobs < 1) throw std::invalid_argument("--jobs must be at least 1");
  const ShardSpec shard = parse_shard(o.shard);
  std::vector<Assignment> overrides;
  for (const std::string& s : o.sets) overrides.push_back(parse_set_option(s));
  const SweepPlan plan =
      load_sweep(o.file, overrides, o.quick);  // validated before anything is written
  if (o.out.empty() && !o.dry_run) throw std::invalid_argument("--out DIR is required");
  if (!o.emit.empty()) {
    if (o.emit != "slurm")
      throw std::invalid_argument("--emit '" + o.emit + "': only slurm is supported");
    check_resumable(o.out, plan);  // the array's tasks would each refuse it on the cluster
    return emit_slurm(o, plan);
  }
  if (o.dry_run) {
    long tuned = 0;
    for (const SweepRun& r : plan.runs) tuned += r.tuned;
    std::cout << plan.runs.size() << " runs (" << tuned << " with eta tuned), sweep " << plan.hash
              << "\n";
    const SweepEstimate e = estimate_sweep(plan, shard.n, o.jobs, measured_seconds_per_sample);
    double lo = 1e300, hi = 0;
    for (const auto& [kind, s] : e.seconds_per_sample) lo = std::min(lo, s), hi = std::max(hi, s);
    std::printf(
        "cost per sample: %.1f to %.1f us, measured here on one cycle of each of %zu kinds of "
        "run (scheme, integrator, network size, T)\n",
        lo * 1e6, hi * 1e6, e.seconds_per_sample.size());
    for (const ShardEstimate& s : e.shards)
      std::cout << "shard " << s.k << "/" << shard.n << ": " << s.runs << " runs, about "
                << duration_text(s.wall_s) << " at --jobs " << o.jobs << " ("
                << duration_text(s.core_s) << " on one core)\n";
    return;
  }
  if (!o.resume && std::filesystem::exists(std::filesystem::path(o.out) / "manifest.txt"))
    throw std::invalid_argument("--no-resume: " + o.out +
                                " already holds a sweep; choose another --out");
  g_stop = false;
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  ProgressLine line;
  const SweepSummary s =
      run_sweep(plan, o.out, shard, o.jobs, &g_stop, [&o, &line](const SweepProgress& p) {
        if (o.quiet) return;
        const double rate = p.elapsed_s > 0 ? double(p.ran) / p.elapsed_s : 0.0;
        const double left_s = rate > 0 ? double(p.total - p.done) / rate : 0.0;
        line.show(progress_text("sweep: %ld/%ld runs, %ld diverged, %.1f runs/s, %.0f s left",
                                p.done, p.total, p.diverged, rate, left_s),
                  p.elapsed_s, p.done == p.total);
      });
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const std::string where = shard_path(o.out, shard.k, shard.n).string();
  if (s.interrupted) {
    line.finish();
    throw ExitStatus(130, "interrupted: " + std::to_string(s.skipped + s.ran) + " of " +
                              std::to_string(s.total) + " runs of shard " + o.shard + " are in " +
                              where + "; run the same command to resume");
  }
  std::cout << "shard " << o.shard << ": " << s.total << " runs (" << s.skipped << " already done, "
            << s.ran << " run now, " << s.diverged << " diverged) in " << where << "\n";
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCommand>();
  CLI::App* cmd =
      app.add_subcommand("sweep",
                         "Run a parameter sweep (experiments/sweep-*.toml), or one shard of it, "
                         "into DIR; finished runs "
                         "are kept, so rerunning resumes. `rct merge DIR` combines the shards");
  cmd->add_option("file", o->file, "sweep file")->required();
  cmd->add_option("--out", o->out, "sweep directory (not needed with --dry-run)");
  cmd->add_option("--jobs", o->jobs, "runs in parallel (default: all cores)");
  cmd->add_option("--shard", o->shard, "run shard K of N (runs assigned by id)")
      ->capture_default_str();
  cmd->add_option("--set", o->sets, "override a base parameter: key=value");
  cmd->add_flag(
      "--resume,!--no-resume", o->resume,
      "skip runs already in DIR (default); --no-resume refuses an existing sweep directory");
  cmd->add_flag("--quick", o->quick, "the file's [quick] variant (a short version of the study)");
  cmd->add_flag("--dry-run", o->dry_run,
                "print each shard's runs and expected time at --jobs (from one measured cycle of "
                "each kind of run) and stop");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_option("--emit", o->emit, "write job scripts instead of running: slurm");
  cmd->add_option("--shards", o->shards, "with --emit slurm: array tasks (default: min(runs, 16))");
  cmd->add_option("--partition", o->partition, "with --emit slurm: partition");
  cmd->add_option("--time", o->time_limit,
                  "with --emit slurm: time limit per task (e.g. 01:00:00)");
  cmd->add_option("--account", o->account, "with --emit slurm: account to charge");
  cmd->add_option("--qos", o->qos, "with --emit slurm: quality of service");
  cmd->add_option("--mem", o->mem, "with --emit slurm: memory per task (e.g. 2G)");
  cmd->add_option("--array-parallelism", o->array_parallelism,
                  "with --emit slurm: at most M tasks at once (--array=1-N%M; 0: no limit)");
  cmd->add_option("--signal-before", o->signal_before_s,
                  "with --emit slurm: seconds before the time limit at which Slurm sends "
                  "SIGTERM, so a task stops between runs, resumable (0: none)")
      ->capture_default_str();
  cmd->add_option("--sbatch", o->sbatch_lines,
                  "with --emit slurm: one more #SBATCH option, as written (repeatable), e.g. "
                  "--sbatch=--exclusive");
  cmd->callback([o] { sweep(*o); });
}

}  // namespace rct::cli
