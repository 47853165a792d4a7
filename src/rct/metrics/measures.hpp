// The paper's three measures of one run or one reported row, and reading one by its name.
#pragma once

#include <string>

namespace rct {

/// E_p, E_v, E_c (in a run's reading) and whether the run diverged.
struct Measures {
  double ep = 0, ev = 0, ec = 0;
  bool diverged = false;
};

/// The measure "Ep", "Ev" or "Ec" of anything that holds ep, ev and ec (Measures, the paper's
/// values, a calibration row's medians).
template <class M>
double measure_value(const M& m, const std::string& measure) {
  return measure == "Ep" ? m.ep : measure == "Ev" ? m.ev : m.ec;
}

}  // namespace rct
