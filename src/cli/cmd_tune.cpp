// `rct tune`: tune one configuration's learning gain (eta, or the scheme's own) with NLopt.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "rct/config/assembly.hpp"
#include "rct/experiment/run_output.hpp"
#include "rct/experiment/tuner_settings.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"

namespace rct::cli {

namespace {
struct TuneCommand {
  RunOptions run;
  TunerParams tuner;
  std::optional<double> lo, hi;
  std::string trace, out_dir;
};

void tune(const TuneCommand& o) {
  const RunConfig cfg = resolve_config(o.run);
  const std::optional<LearningGain> gain = tuned_gain(cfg);
  if (!gain)
    throw std::invalid_argument("--scheme " + cfg.scheme +
                                " has no learning gain: nothing to tune");
  // --lo/--hi bound whichever gain the scheme tunes; unset, the scheme's own interval.
  TunerParams tuner = o.tuner;
  Log10Interval in = search_interval(tuner, *gain);
  if (o.lo) in.lo = *o.lo;
  if (o.hi) in.hi = *o.hi;
  if (gain->key == "learning.eta")
    tuner.log10_lo = in.lo, tuner.log10_hi = in.hi;
  else
    tuner.bounds[gain->key] = {in.lo, in.hi};
  validate(tuner);
  const TuneResult t = tune_config(cfg, tuner);
  if (!o.trace.empty()) write_file_atomically(o.trace, trace_csv(t));
  if (!t.found) {
    std::cout << "no " << gain->key << " in [1e" << in.lo << ", 1e" << in.hi
              << "] gave a run that did not diverge (" << t.evaluations << " evaluations)\n";
    return;
  }
  RunConfig best = cfg;
  set_gain(best, *gain, t.best.value);
  const RunResult r = run_closed_loop(best);
  std::cout << "best " << gain->key << "=" << format_double(t.best.value) << " "
            << o.tuner.objective << "=" << t.best.objective << " evaluations=" << t.evaluations
            << " edge=" << (std::isfinite(t.edge_value) ? format_double(t.edge_value) : "none")
            << (t.on_bound ? " (on a bound of the search)" : "")
            << (tuner.guarded() ? " rejected=" + std::to_string(t.rejected) : "") << "\n"
            << summary_line(best, r) << "\n";
  if (!o.out_dir.empty())
    write_file_atomically(std::filesystem::path(o.out_dir) / "metrics.csv", metrics_csv(best, r));
}
}  // namespace

void add_tune_command(CLI::App& app) {
  auto o = std::make_shared<TuneCommand>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Tune the learning gain of one configuration: eta for the network schemes, the scheme's "
      "own gain for the others (`rct list`); in log10 (--scale linear: on the gain), a global "
      "pass, then a local polish "
      "(default DIRECT-L then BOBYQA)");
  add_run_options(cmd, o->run);
  cmd->add_option("--lo", o->lo, "lower bound of log10(gain) (default: the scheme's own; eta: -6)");
  cmd->add_option("--hi", o->hi, "upper bound of log10(gain) (default: the scheme's own; eta: -1)");
  // Every [tuner] setting but the interval (--lo, --hi) as an option: --global-evals for
  // global_evals, its text read as a file's value is (tuner_settings.hpp).
  for (const TunerSetting& s : tuner_settings()) {
    if (s.role == TunerSetting::Role::kInterval) continue;
    std::string flag = "--" + s.row.key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    const std::string key = s.row.key;
    cmd->add_option_function<std::string>(
           flag,
           [o, key, flag](const std::string& text) {
             try {
               set_tuner_setting(o->tuner, key, text);
             } catch (const std::invalid_argument& e) {
               throw CLI::ValidationError(flag, e.what());
             }
           },
           s.row.description)
        ->type_name(s.kind == TunerSetting::Kind::kCount    ? "INT"
                    : s.kind == TunerSetting::Kind::kNumber ? "FLOAT"
                                                            : "TEXT")
        ->default_str(s.row.get(TunerParams{}));
  }
  cmd->add_option("--trace", o->trace, "write every evaluation to FILE (CSV)");
  cmd->add_option("--out", o->out_dir, "write DIR/metrics.csv for the best value");
  cmd->callback([o] { tune(*o); });
}

}  // namespace rct::cli
