// A task's reference at the controller's samples, computed once per (path, arm, T) and read by
// every run of that configuration: the reference of a fixed path at a fixed T is the same in every
// run, and its inverse kinematics was a twentieth of a default sample and a fifth of a fixed-step
// one.
#pragma once

#include <memory>
#include <vector>

#include "rct/task/path_task.hpp"

namespace rct {

/// The reference at t_k = k T for k = 0..last, each exactly what task.joint(k T, task.cartesian(k
/// T)) returns (the same expression, so a run reads the same bits it would compute).
class SampledReference {
 public:
  SampledReference(const PathTask& task, double sample_time_s, long last_sample);

  /// Samples 0..size()-1 are held.
  long size() const { return long(joint_.size()); }
  const JointReference& joint(long k) const { return joint_[std::size_t(k)]; }
  /// The end point's desired position at sample k.
  const Vec3& x(long k) const { return x_[std::size_t(k)]; }

 private:
  std::vector<JointReference> joint_;
  std::vector<Vec3> x_;
};

/// The table of task's reference at sample time T up to last_sample, shared read-only between
/// runs and threads: a process-wide memo keyed by the path's parameters, the task arm's kinematics
/// (DH parameters and end point) and T, holding the few most recent tables. A run longer than the
/// memo's table gets a longer one (and replaces it; the shorter stays whole for the runs holding
/// it). A table is built under the memo's lock: other threads wait for it (about 4 ms for an 8-s
/// run). Returns null for a run of more than max_samples samples, which then computes its
/// reference sample by sample: the memo holds up to 8 tables, 8 x 96 MiB at the limit.
inline constexpr long kMaxSharedSamples = 1L << 20;  ///< 96 MiB at 96 bytes; 17 min at T = 1 ms
std::shared_ptr<const SampledReference> shared_reference(const PathTask& task, double sample_time_s,
                                                         long last_sample,
                                                         long max_samples = kMaxSharedSamples);

}  // namespace rct
