#include "rct/task/sampled_reference.hpp"

#include <algorithm>
#include <cstring>
#include <mutex>

namespace rct {

SampledReference::SampledReference(const PathTask& task, double T, long last_sample) {
  joint_.reserve(std::size_t(last_sample + 1));
  x_.reserve(std::size_t(last_sample + 1));
  for (long k = 0; k <= last_sample; ++k) {
    const CartesianReference cart = task.cartesian(double(k) * T);  // as the loop computes t
    joint_.push_back(task.joint(double(k) * T, cart));
    x_.push_back(cart.x);
  }
}

namespace {

// Exactly the same number, to the bit (so +0 and -0, which the inverse kinematics' atan2 tells
// apart, are two keys).
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Vec3& a, const Vec3& b) {
  return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z());
}

bool same(const JointVec& a, const JointVec& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

bool same(const Mat3& a, const Mat3& b) {
  for (int i = 0; i < 9; ++i)
    if (!same(a.data()[i], b.data()[i])) return false;
  return true;
}

// What the reference depends on: the path, the arm's kinematics and joint ranges (not its masses
// or friction, so runs that calibrate those share one table) and T. A field added to the link or
// the chain (their sizes move) must be sorted into one or the other here.
static_assert(sizeof(LinkParams) == 296, "LinkParams changed: compare a kinematic field here");
static_assert(sizeof(Chain3) == 1048, "SerialChain changed: compare a kinematic field here");
template <int N>
bool same_kinematics(const SerialChain<N>& a, const SerialChain<N>& b) {
  for (int i = 0; i < N; ++i) {
    const LinkParams &x = a.links[std::size_t(i)], &y = b.links[std::size_t(i)];
    if (!same(x.a_m, y.a_m) || !same(x.alpha_rad, y.alpha_rad) || !same(x.d_m, y.d_m) ||
        !same(x.theta_offset_rad, y.theta_offset_rad) || !same(x.q_min_rad, y.q_min_rad) ||
        !same(x.q_max_rad, y.q_max_rad) ||  // the limits choose the turn the path starts on
        x.placed != y.placed || !same(x.placement_rotation, y.placement_rotation) ||
        !same(x.placement_m, y.placement_m))
      return false;
  }
  return same(a.end_point_m, b.end_point_m) && same(a.base_rotation, b.base_rotation) &&
         same(a.base_m, b.base_m);
}
bool same_kinematics(const AnyChain& a, const AnyChain& b) {
  return a.index() == b.index() && std::visit(
                                       [&b](const auto& x) {
                                         using Chain = std::decay_t<decltype(x)>;
                                         return same_kinematics(x, std::get<Chain>(b));
                                       },
                                       a);
}

// Every field of PathParams is compared: one added to it (the size moves) must be added here.
static_assert(sizeof(PathParams) == 184, "PathParams changed: compare its new field in same_path");
bool same_path(const PathParams& a, const PathParams& b) {
  return a.shape == b.shape && same(a.centre_m, b.centre_m) && same(a.diameter_m, b.diameter_m) &&
         same(a.tilt_axis, b.tilt_axis) && same(a.tilt_deg, b.tilt_deg) &&
         same(a.period_s, b.period_s) && same(a.start_phase_deg, b.start_phase_deg) &&
         a.branch.shoulder == b.branch.shoulder && a.branch.elbow == b.branch.elbow &&
         a.ik == b.ik && same(a.ik_start_rad, b.ik_start_rad) &&
         (a.file == b.file || (a.file && b.file && same_path_file(*a.file, *b.file)));
}

struct Entry {
  PathParams path;
  AnyChain arm;
  double T;
  std::shared_ptr<const SampledReference> table;
};

// A handful covers a sweep's configurations on every thread (each uses one path and T at a time);
// the oldest goes first.
constexpr std::size_t kMemoEntries = 8;

}  // namespace

std::shared_ptr<const SampledReference> shared_reference(const PathTask& task, double T,
                                                         long last_sample, long max_samples) {
  if (last_sample + 1 > max_samples) return nullptr;
  static std::mutex m;
  static std::vector<Entry> memo;  // most recent last
  const std::lock_guard lock(m);   // a table is built once, while the others wait for it
  const auto hit = std::find_if(memo.begin(), memo.end(), [&](const Entry& e) {
    return same(e.T, T) && same_path(e.path, task.params()) && same_kinematics(e.arm, task.chain());
  });
  Entry entry = hit == memo.end() ? Entry{task.params(), task.chain(), T, nullptr} : *hit;
  if (hit != memo.end()) memo.erase(hit);
  if (!entry.table || entry.table->size() <= last_sample)
    entry.table = std::make_shared<const SampledReference>(task, T, last_sample);
  if (memo.size() == kMemoEntries) memo.erase(memo.begin());
  memo.push_back(entry);
  return entry.table;
}

}  // namespace rct
