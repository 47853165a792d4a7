// `rct tune`: tune eta for one configuration with NLopt.
#include <iostream>

#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"

namespace rct::cli {

namespace {
struct TuneCommand {
  RunOptions run;
  TunerParams tuner;
  std::string trace, out_dir;
};

void tune(const TuneCommand& o) {
  const RunConfig cfg = resolve_config(o.run);
  validate(o.tuner);
  if (!scheme_has_network(cfg.scheme))
    throw std::invalid_argument("--scheme " + cfg.scheme + " has no network: nothing to tune");
  const TuneResult t = tune_config(cfg, o.tuner);
  if (!o.trace.empty()) write_file_atomically(o.trace, trace_csv(t));
  if (!t.found) {
    std::cout << "no eta in [1e" << o.tuner.log10_lo << ", 1e" << o.tuner.log10_hi
              << "] gave a run that did not diverge (" << t.evaluations << " evaluations)\n";
    return;
  }
  RunConfig best = cfg;
  best.eta = t.best.eta;
  const RunResult r = run_closed_loop(best);
  std::cout << "best eta=" << format_double(t.best.eta) << " " << o.tuner.objective << "="
            << t.best.objective << " evaluations=" << t.evaluations << "\n"
            << summary_line(best, r) << "\n";
  if (!o.out_dir.empty())
    write_file_atomically(std::filesystem::path(o.out_dir) / "metrics.csv", metrics_csv(best, r));
}
}  // namespace

void add_tune_command(CLI::App& app) {
  auto o = std::make_shared<TuneCommand>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Tune the learning rate eta of one configuration (log10 eta: a global pass, then a local "
      "polish; default DIRECT-L then BOBYQA)");
  add_run_options(cmd, o->run);
  cmd->add_option("--lo", o->tuner.log10_lo, "lower bound of log10(eta)")->capture_default_str();
  cmd->add_option("--hi", o->tuner.log10_hi, "upper bound of log10(eta)")->capture_default_str();
  cmd->add_option("--global-evals", o->tuner.global_evals, "evaluations of the global pass")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--local-evals", o->tuner.local_evals, "evaluations of the local polish")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--global-algorithm", o->tuner.global_algorithm,
                  "NLopt global algorithm (GN_*, derivative-free)")
      ->capture_default_str();
  cmd->add_option("--local-algorithm", o->tuner.local_algorithm,
                  "NLopt local algorithm (LN_*, derivative-free)")
      ->capture_default_str();
  cmd->add_option("--objective", o->tuner.objective, "measure minimised")
      ->check(CLI::IsMember({"Ep", "Ev", "Ec"}))
      ->capture_default_str();
  cmd->add_option("--trace", o->trace, "write every evaluation to FILE (CSV)");
  cmd->add_option("--out", o->out_dir, "write DIR/metrics.csv for the best eta");
  cmd->callback([o] { tune(*o); });
}

}  // namespace rct::cli
