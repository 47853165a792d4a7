// `rct run`: one closed-loop run; prints the measures, writes metrics.csv (and timeseries.csv).
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "rct/config/assembly.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct::cli {

namespace {

struct RunCommand {
  RunOptions run;
  std::string out_dir;
  bool timeseries = false;
  bool check_steps = false;
};

void run(const RunCommand& o) {
  RunConfig cfg = resolve_config(o.run);
  if (o.check_steps) {
    if (integrator_method(cfg.integrator.method)->adaptive()) {
      std::string fixed;
      for (const auto* e : integrator_methods().entries())
        if (!e->make()->adaptive()) fixed += (fixed.empty() ? "" : ", ") + e->name;
      throw std::invalid_argument("--check-steps: integrator.method " + cfg.integrator.method +
                                  " controls its own error; the check is for the fixed-step "
                                  "methods: " +
                                  fixed);
    }
    cfg.integrator.error_estimate = true;
  }
  if (o.timeseries && o.out_dir.empty())
    throw std::invalid_argument("--timeseries needs --out DIR");
  // The time series goes to disk as the run goes (any length in bounded memory), into a
  // temporary that becomes timeseries.csv only once the run is over and all of it written.
  std::optional<AtomicFile> series_file;
  std::optional<TimeseriesCsv> series;
  if (o.timeseries) {
    series_file.emplace(std::filesystem::path(o.out_dir) / "timeseries.csv");
    series.emplace(cfg.joints(), timeseries_network_outputs(cfg), 1, &*series_file);
  }
  const RunResult r = run_closed_loop(cfg, series ? &*series : nullptr);
  std::cout << summary_line(cfg, r) << "\n";
  if (!r.warning.empty()) std::cerr << "rct run: warning: " << r.warning << "\n";
  if (!o.out_dir.empty()) {
    const std::filesystem::path dir(o.out_dir);
    // A diverged run's time series ends at the divergence (as rct reproduce writes it): the
    // samples that show how it came about.
    if (series) {
      series->finish();
      series_file->commit();
    }
    write_file_atomically(dir / "metrics.csv", metrics_csv(cfg, r));
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunCommand>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Simulate one configuration (2 cycles of the circle) and print E_p, E_v, E_c over the "
      "second cycle. A diverging run is a result: status=diverged, exit code 0.");
  add_run_options(cmd, o->run);
  cmd->add_option("--out", o->out_dir, "write DIR/metrics.csv (one row: measures + parameters)");
  cmd->add_flag("--timeseries", o->timeseries, "also write DIR/timeseries.csv (every sample)");
  cmd->add_flag("--check-steps", o->check_steps,
                "fixed-step methods: estimate every sample's error by step doubling and warn once "
                "if its RMS over the run exceeds 15x integrator.rtol/atol, the accuracy rule's "
                "bound (changes no result; rk4x2 takes 3 more right-hand sides a sample)");
  cmd->callback([o] { run(*o); });
}

}  // namespace rct::cli
