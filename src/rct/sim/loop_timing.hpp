// How long a run of the loop lasts, what it measures, and when it counts as diverged.
#pragma once

namespace rct {

/// How long a run lasts, what it measures and when it has diverged.
struct LoopTiming {
  double sample_time_s = 1e-3;
  long samples_per_cycle = 1;
  int cycles = 1;
  int measure_cycle = 1;  ///< the measures are taken over samples ((c-1)N, cN]
  /// At the end of every cycle but the last the arm is put back at the start state and the
  /// velocity estimate starts afresh (RunConfig::reset_each_cycle).
  bool reset_each_cycle = false;
  double max_error_rad = 3.0;  ///< diverged when any |q_d - q| exceeds this
  double max_speed_rad_s = 50.0;
};

}  // namespace rct
