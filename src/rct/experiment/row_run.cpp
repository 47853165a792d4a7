#include "rct/experiment/row_run.hpp"

namespace rct {

RunConfig at_paper_gain(RunConfig cfg, const PaperGain& g) {
  cfg.eta = g.eta;
  if (g.alpha) cfg.alpha = *g.alpha;
  return cfg;
}

RowRun run_row(const RowJob& job, const TunerParams& tuner, SampleObserver* observer) {
  RowRun out;
  out.config = job.config;
  if (job.tuned) {
    out.tune = tune_config(out.config, tuner);
    out.simulations += out.tune->evaluations + out.tune->guard_simulations;
    apply_tuned(out.config, *out.tune, tuner);
  }
  out.run = run_closed_loop(out.config, observer);
  ++out.simulations;
  if (job.paper) {
    out.paper_config = at_paper_gain(job.config, *job.paper);
    out.paper_run = run_closed_loop(*out.paper_config);
    ++out.simulations;
  }
  return out;
}

}  // namespace rct
