// `rct reproduce`: the paper's Tables 1–3, tuned, beside the paper's values, with its claims.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/commands.hpp"
#include "cli/plots.hpp"
#include "cli/progress_line.hpp"
#include "rct/experiment/reproduce.hpp"

namespace rct::cli {

namespace {
struct ReproduceCommand {
  std::string experiment = "experiments/paper.toml";
  std::string out = "results";
  int jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> sets;
  bool quiet = false, dry_run = false;
  PlotOptions plots{"reproduce_figures.py"};
};

void reproduce(const ReproduceCommand& o) {
  if (o.jobs < 1) throw std::invalid_argument("--jobs must be at least 1");
  std::vector<Assignment> overrides;
  for (const std::string& s : o.sets) overrides.push_back(parse_set_option(s));
  const ExperimentPlan plan = load_plan(o.experiment, overrides);
  if (o.dry_run) {  // everything is read and validated by now; nothing runs, nothing is written
    int tuned = 0, with_paper = 0;
    for (const TableConfig& c : plan.configs) {
      tuned += c.tuned;
      with_paper += c.paper.has_value();
    }
    std::cout << o.experiment << ": " << plan.configs.size() << " configurations (" << tuned
              << " with the learning gain tuned, " << with_paper
              << " with paper values), claim seeds " << plan.claim_seeds << ", paper eta scale "
              << plan.paper_eta_scale << "\n";
    return;
  }
  o.plots.check();  // found out before the runs, not after them
  const auto start = std::chrono::steady_clock::now();
  ProgressLine line;
  const auto outcomes = run_plan(plan, o.jobs, [&o, &line](const Progress& p) {
    if (o.quiet) return;
    const double left_s = p.done ? p.elapsed_s / p.done * (p.total - p.done) : 0.0;
    line.show(progress_text("reproduce: %d/%d configurations, %ld evaluations, %.1f s elapsed, "
                            "%.0f s left",
                            p.done, p.total, p.evaluations, p.elapsed_s, left_s),
              p.elapsed_s, p.done == p.total);
  });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_reproduction(o.out, plan, outcomes, wall);
  std::cout << "wrote " << o.out
            << "/: table<N>.csv, cycles.csv, tables.md, run.json, timeseries/, and beside paper "
               "values paper_eta.csv and claims.md ("
            << plan.configs.size() << " configurations, " << wall << " s)\n";
  o.plots.draw(o.out);
}
}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto o = std::make_shared<ReproduceCommand>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce",
      "Run every configuration of the paper's Tables 1-3 (eta tuned where the experiment file says "
      "so, and again at the paper's eta) and write the tables beside the paper's, and the claims");
  cmd->add_option("--experiment", o->experiment, "experiment file")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "configurations run in parallel (default: all cores)");
  cmd->add_option("--set", o->sets, "override a parameter of every configuration: key=value");
  cmd->add_flag("--quiet", o->quiet, "no progress line");
  cmd->add_flag("--dry-run", o->dry_run,
                "read and check the experiment file, print what it would run, and stop");
  o->plots.add_to(cmd);
  cmd->callback([o] { reproduce(*o); });
}

}  // namespace rct::cli
