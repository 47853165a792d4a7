// Path files (paths/*.csv, `task.shape = "FILE"`): a file the parameter takes reads the same the
// second time, its spline is finite everywhere and repeats with the file's period, and on the
// PUMA a path from it is either followed with a finite reference or refused in one line.
#include <cmath>

#include "fuzz_input.hpp"
#include "rct/config/parameters.hpp"
#include "rct/task/path_task.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  const std::string path = fuzz::write_input("fuzz-path.csv", text).string();
  RunConfig cfg;
  if (!fuzz::accepted([&] { set_parameter(cfg, "task.shape", path); })) return 0;
  if (get_parameter(cfg, "task.shape") != path)
    fuzz::finding("task.shape does not read back as the file's path");
  const PathFile again = parse_path_file(text, path);
  if (!same_path_file(again, *cfg.task.file))
    fuzz::finding("the same path file read twice gave two paths");
  const PeriodicSpline& s = cfg.task.file->spline;
  Eigen::VectorXd y(s.channels()), yd(s.channels()), ydd(s.channels());
  Eigen::VectorXd y2(s.channels()), yd2(s.channels()), ydd2(s.channels());
  for (const double f : {0.0, 0.13, 0.5, 0.77, 0.999}) {
    const double t = f * s.period();
    s.evaluate(t, y, yd, ydd);
    if (!y.allFinite() || !yd.allFinite() || !ydd.allFinite())
      fuzz::finding("an accepted path file's spline is not finite");
    s.evaluate(t + s.period(), y2, yd2, ydd2);
    if ((y2 - y).cwiseAbs().maxCoeff() > 1e-6 * (1.0 + y.cwiseAbs().maxCoeff()))
      fuzz::finding("an accepted path file's spline does not repeat with its period");
  }
  cfg.task.period_s = s.period();
  try {
    const PathTask task(cfg.arm, cfg.task);
    const JointReference r = task.joint(0.37 * s.period());
    if (!r.q.allFinite() || !r.qd.allFinite() || !r.qdd.allFinite())
      fuzz::finding("a path the task accepted has a non-finite reference");
  } catch (const UnreachableTarget& e) {
    fuzz::expect_clear_message(e);
  } catch (const std::invalid_argument& e) {  // another joint count than the arm's
    fuzz::expect_clear_message(e);
  }
  return 0;
}
