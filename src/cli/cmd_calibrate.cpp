// `rct calibrate`: fit the paper's open choices to its tables (or to synthetic targets).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/plots.hpp"
#include "cli/progress_line.hpp"
#include "rct/build_info.hpp"
#include "rct/calibrate/calibration_output.hpp"
#include "rct/experiment/run_id.hpp"
#include "rct/io/atomic_file.hpp"

namespace rct::cli {

namespace {
struct CalibrateCommand {
  std::string file;
  std::string out;
  std::string experiment_out;
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  bool quick = false;
  bool quiet = false;
  PlotOptions plots{"calibration_figures.py"};
};

// This executable: its version line and a hash of its bytes, so that a journal is reused only by
// the same build (a rebuild of changed code, or other libraries, has other bytes).
std::string build_identity() {
  const auto bytes = read_text_file("/proc/self/exe");
  if (!bytes) throw std::runtime_error("cannot read this executable (/proc/self/exe)");
  return version_line() + " build " + hex16(fnv1a64(*bytes));
}

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

void calibrate_command(const CalibrateCommand& o) {
  if (o.jobs < 1) throw std::invalid_argument("--jobs must be at least 1");
  const CalibrationSpec spec = load_calibration(o.file, o.quick);
  o.plots.check();  // found out before the runs, not after them
  // Every finished run is kept in the output directory: a rerun after SIGINT, SIGTERM (a
  // cluster's preemption) or SIGKILL finds them and resumes where this one stopped.
  RunJournal journal(journal_path(o.out), build_identity());
  if (journal.size() > 0 && !o.quiet)
    std::cerr << "calibrate: resuming with " << journal.size() << " runs kept in "
              << journal.path().string() << "\n";
  g_stop = false;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto start = std::chrono::steady_clock::now();
  double last_shown = -1.0;
  ProgressLine line;
  const auto show = [&](const CalibrationProgress& p) {
    if (o.quiet || p.elapsed_s - last_shown < 0.5) return;  // a few lines a second at most
    last_shown = p.elapsed_s;
    const double left = p.evaluations ? p.elapsed_s / double(p.evaluations) *
                                            double(std::max(0L, p.budget - p.evaluations))
                                      : 0.0;
    line.show(progress_text("calibrate: %ld/%ld evaluations (at most), best objective %.4g, %.1f s "
                            "elapsed, %.0f s left",
                            p.evaluations, p.budget, p.best_objective, p.elapsed_s, left),
              p.elapsed_s);
  };
  CalibrationResult result;
  try {
    result = calibrate(spec, o.jobs, show, {&journal, &g_stop});
  } catch (const RunCancelled&) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    line.finish();
    throw ExitStatus(130, "interrupted: " + std::to_string(journal.size()) + " runs kept in " +
                              journal.path().string() + "; run the same command to resume");
  }
  // The search is done: a signal now stops the process as it would any other.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  line.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::optional<std::filesystem::path> experiment_out;
  if (!o.experiment_out.empty()) experiment_out = o.experiment_out;
  write_calibration(o.out, spec, result, wall, experiment_out);
  std::cout << "objective " << result.before.objective << " before, " << result.best.objective
            << " after (" << result.evaluations.size() + 1 << " points, " << result.simulations
            << " simulations, " << wall << " s)\n";
  for (std::size_t i = 0; i < spec.free.size(); ++i)
    std::cout << "  " << spec.free[i].key << " = " << result.best.values[i] << "\n";
  std::cout << "wrote " << o.out
            << "/: fit.csv, combinations.csv, profile.csv, identifiability.csv, cells.csv, "
               "residuals.md, best.toml"
            << (experiment_out ? ", and " + o.experiment_out : "") << "\n";
  o.plots.draw(o.out);
}
}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto o = std::make_shared<CalibrateCommand>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit free parameters of an experiment (bounds, scales and choices in a calibration file) to "
      "target cells (the paper's values or synthetic ones): RMS of log10(ours / target)");
  cmd->add_option("file", o->file, "calibration file (TOML; see experiments/calibrate-*.toml)")
      ->required();
  cmd->add_option("--out", o->out, "output directory")->required();
  cmd->add_option("--jobs", o->jobs, "parallel simulations (default: all cores)");
  cmd->add_flag("--quick", o->quick, "the file's [quick] variant: smaller budget, fewer choices");
  cmd->add_option("--experiment-out", o->experiment_out,
                  "also write the calibrated experiment (best.toml) to this file");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  o->plots.add_to(cmd);
  cmd->callback([o] { calibrate_command(*o); });
}

}  // namespace rct::cli
