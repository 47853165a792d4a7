#include "rct/robot_file/urdf_file.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>

namespace rct {

namespace {

// urdfdom says why it refuses a file through console_bridge, not through its return value: the
// first error it logs while one parse runs is kept for the refusal (and nothing reaches stderr).
class ErrorCapture final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_.empty()) first_ = text;
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string& why) {
  static std::mutex mutex;  // console_bridge's handler is global
  const std::lock_guard lock(mutex);
  ErrorCapture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    why = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (why.empty()) why = capture.first();
  // One line: urdfdom's words may span several.
  std::string line;
  for (const char c : why)
    if (!std::isspace(static_cast<unsigned char>(c)))
      line += c;
    else if (!line.empty() && line.back() != ' ')
      line += ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  why = line;
  return model;
}

// A rigid transform: x_outer = r x_inner + p.
struct Pose {
  Mat3 r = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Pose operator*(const Pose& o) const { return {r * o.r, r * o.p + p}; }
};

Pose pose_of(const urdf::Pose& u) {
  const urdf::Rotation& q = u.rotation;
  Pose out;
  if (!(q.x == 0.0 && q.y == 0.0 && q.z == 0.0))  // keep the identity exact
    out.r = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  out.p = {u.position.x, u.position.y, u.position.z};
  return out;
}

// Mass, centre of mass and inertia about it, in one frame.
struct Body {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

Body combined(const std::vector<Body>& parts) {
  Body b;
  for (const Body& p : parts) b.mass += p.mass;
  if (b.mass > 0.0)
    for (const Body& p : parts) b.com += (p.mass / b.mass) * p.com;
  for (const Body& p : parts) b.inertia += p.inertia + point_mass_inertia(p.mass, p.com - b.com);
  return b;
}

class UrdfReader {
 public:
  UrdfReader(const std::string& origin, const UrdfOptions& options)
      : origin_(origin), options_(options) {}

  ArmDescription read(const std::string& xml) {
    std::string why;
    const urdf::ModelInterfaceSharedPtr model = parse_with_urdfdom(xml, why);
    // urdfdom returns a model even where it logged an error (a <mass> it could not read is then
    // zero): either is a refusal.
    if (!model || !model->getRoot() || !why.empty())
      throw ConfigError(origin_ + ": not a URDF urdfdom reads" + (why.empty() ? "" : ": " + why));
    // A cycle in the file is a cycle of shared pointers in urdfdom's tree (each link holds its
    // children): unlinked when the reading ends, refused or not, so that nothing leaks.
    struct Unlink {
      urdf::ModelInterface& m;
      ~Unlink() {
        for (auto& [name, link] : m.links_) {
          link->child_links.clear();
          link->child_joints.clear();
          link->parent_joint.reset();
        }
      }
    } unlink{*model};
    model_ = model.get();
    refuse_loops(*model);
    walk(*model->getRoot());
    return finish();
  }

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& name,
                         const std::string& why) const {
    throw ConfigError(origin_ + ": " + element + " '" + name + "': " + why);
  }

  // urdfdom keeps the last of a link's parent joints: two are a closed loop, which no serial chain
  // (nor URDF's tree) describes; so is a cycle apart from the root's tree, where every link has
  // one parent but none reaches the root. The walks below recurse once per link: a robot has tens.
  void refuse_loops(const urdf::ModelInterface& model) const {
    if (model.links_.size() > kMaxLinks)
      throw ConfigError(origin_ + ": " + std::to_string(model.links_.size()) +
                        " links; rct reads URDFs of up to " + std::to_string(kMaxLinks));
    std::map<std::string, std::string> parent_of;
    for (const auto& [name, joint] : model.joints_) {
      const auto [at, fresh] = parent_of.emplace(joint->child_link_name, name);
      if (!fresh)
        fail("link", joint->child_link_name,
             "is the child of two joints (" + at->second + ", " + name +
                 "): a closed loop; rct reads serial chains");
    }
    const urdf::LinkConstSharedPtr root = model.getRoot();
    for (const auto& [name, link] : model.links_) {
      urdf::LinkConstSharedPtr at = link;
      for (std::size_t steps = 0; at && at != root && at->parent_joint; ++steps) {
        if (steps > model.links_.size()) break;
        at = model.getLink(at->parent_joint->parent_link_name);
      }
      if (at != root)
        fail("link", name,
             "is not reached from the root link '" + root->name +
                 "' (a closed loop): rct reads serial chains");
    }
  }
  static constexpr std::size_t kMaxLinks = 1000;

  const urdf::Link& child_of(const urdf::Joint& j) const {
    const urdf::LinkConstSharedPtr l = model_->getLink(j.child_link_name);
    if (!l) fail("joint", j.name, "its child link '" + j.child_link_name + "' is not found");
    return *l;
  }

  // Whether a joint below `link` moves.
  bool subtree_moves(const urdf::Link& link) const {
    for (const auto& j : link.child_joints)
      if (j->type != urdf::Joint::FIXED || subtree_moves(child_of(*j))) return true;
    return false;
  }

  // The joints from the root to the end link: end_link's ancestors or, without one, down the one
  // branch that moves, then down fixed joints while they do not branch.
  std::vector<const urdf::Joint*> path_to_end(const urdf::Link& root) const {
    std::vector<const urdf::Joint*> path;
    if (!options_.end_link.empty()) {
      urdf::LinkConstSharedPtr at = model_->getLink(options_.end_link);
      if (!at) fail("link", options_.end_link, "is not a link of the URDF");
      while (at->parent_joint) {
        // A cycle apart from the root's tree (each link of it a child once) never ends.
        if (path.size() > model_->links_.size())
          fail("link", options_.end_link,
               "is not reached from the root link '" + root.name + "' (a closed loop)");
        path.push_back(at->parent_joint.get());
        at = model_->getLink(at->parent_joint->parent_link_name);
      }
      std::reverse(path.begin(), path.end());
      return path;
    }
    for (const urdf::Link* link = &root;;) {
      std::vector<const urdf::Joint*> moving;
      std::string names;
      for (const auto& j : link->child_joints)
        if (j->type != urdf::Joint::FIXED || subtree_moves(child_of(*j))) {
          moving.push_back(j.get());
          names += (names.empty() ? "" : ", ") + j->name;
        }
      if (moving.size() > 1)
        fail("link", link->name,
             "branches into " + std::to_string(moving.size()) + " moving branches (" + names +
                 "): rct reads serial chains; name the link to end at (end_link): the joints "
                 "beyond it are held at zero");
      const urdf::Joint* next = !moving.empty()                  ? moving.front()
                                : link->child_joints.size() == 1 ? link->child_joints.front().get()
                                                                 : nullptr;
      if (!next) return path;
      path.push_back(next);
      link = &child_of(*next);
    }
  }

  // From the root link along the path; `at` is the pose of the current URDF link in the current
  // moving frame (the world before the first joint, else joint i's aligned frame turned by q_i).
  // What branches off the path is merged into the link it hangs from, its joints held at zero,
  // where it does not move; beyond the end link everything is, joints held at zero.
  void walk(const urdf::Link& root) {
    const std::vector<const urdf::Joint*> path = path_to_end(root);
    const std::string end = path.empty() ? root.name : path.back()->child_link_name;
    const urdf::Link* link = &root;
    Pose at;
    for (std::size_t k = 0;; ++k) {
      add_inertial(*link, at);
      const urdf::Joint* next = k < path.size() ? path[k] : nullptr;
      for (const auto& j : link->child_joints) {
        if (j.get() == next) continue;
        if (next && (j->type != urdf::Joint::FIXED || subtree_moves(child_of(*j))))
          fail("joint", j->name,
               "moves a branch off the chain from the root to link '" + end +
                   "': rct reads serial chains, not trees");
        merge(child_of(*j), at * pose_of(j->parent_to_joint_origin_transform));
      }
      if (!next) break;
      const Pose placed = at * pose_of(next->parent_to_joint_origin_transform);
      at = next->type == urdf::Joint::FIXED ? placed  // merged into the link before it
                                            : turn(*next, placed);
      link = &child_of(*next);
    }
    end_pose_ = at;
  }

  // A link fixed to the current one, and everything below it with its joints held at zero.
  void merge(const urdf::Link& link, const Pose& at) {
    add_inertial(link, at);
    for (const auto& j : link.child_joints)
      merge(child_of(*j), at * pose_of(j->parent_to_joint_origin_transform));
  }

  // A revolute joint: the aligned frame (its z along the axis) closes the previous link's
  // placement (or is the base); returns the child link's pose in the turned aligned frame.
  Pose turn(const urdf::Joint& joint, const Pose& placed) {
    using J = urdf::Joint;
    if (joint.type == J::PRISMATIC || joint.type == J::FLOATING || joint.type == J::PLANAR ||
        joint.type == J::UNKNOWN) {
      const char* kind = joint.type == J::PRISMATIC  ? "prismatic"
                         : joint.type == J::FLOATING ? "floating"
                         : joint.type == J::PLANAR   ? "planar"
                                                     : "of unknown type";
      fail("joint", joint.name, std::string("is ") + kind + ": rct reads revolute joints");
    }
    if (joint.mimic)
      fail("joint", joint.name,
           "mimics joint '" + joint.mimic->joint_name + "': rct reads independent joints");
    LinkParams l;
    if (joint.type == J::REVOLUTE) {
      if (!joint.limits) fail("joint", joint.name, "a revolute joint needs <limit lower upper>");
      if (!(joint.limits->lower < joint.limits->upper))
        fail("joint", joint.name, "its <limit> lower must be below upper");
      l.q_min_rad = joint.limits->lower;
      l.q_max_rad = joint.limits->upper;
    } else if (joint.limits && (joint.limits->lower != 0.0 || joint.limits->upper != 0.0)) {
      fail("joint", joint.name,
           "is continuous but its <limit> gives lower and upper: make it revolute, or drop them");
    }
    const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!(axis.norm() > 0.0)) fail("joint", joint.name, "its <axis> is zero");
    Mat3 align = Mat3::Identity();  // z onto the axis; exact for an axis along z
    if (axis.normalized() != Vec3::UnitZ())
      align =
          Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
    const Pose aligned = placed * Pose{align, Vec3::Zero()};
    if (joints_.empty())
      base_ = aligned;
    else
      joints_.back().placement = aligned;
    if (joint.dynamics) {
      if (!(joint.dynamics->damping >= 0.0) || !(joint.dynamics->friction >= 0.0))
        fail("joint", joint.name, "its <dynamics> damping and friction must be >= 0");
      l.viscous_motor = joint.dynamics->damping;  // joint side until the drive's gear is known
      l.coulomb_pos_motor = joint.dynamics->friction;
      l.coulomb_neg_motor = -joint.dynamics->friction;
    }
    l.placed = true;
    joints_.push_back({joint.name, joint.child_link_name, l, {}, Pose{}});
    return Pose{align.transpose(), Vec3::Zero()};
  }

  void add_inertial(const urdf::Link& link, const Pose& at) {
    if (!link.inertial) return;  // a massless frame; a moving body needs one (finish)
    const urdf::Inertial& in = *link.inertial;
    if (!(in.mass >= 0.0)) fail("link", link.name, "its <inertial> mass must be >= 0");
    Mat3 i;
    i << in.ixx, in.ixy, in.ixz,  //
        in.ixy, in.iyy, in.iyz,   //
        in.ixz, in.iyz, in.izz;
    if (!i.allFinite()) fail("link", link.name, "its <inertia> is not finite");
    if (const std::string why = semi_definite_mismatch(i); !why.empty())
      fail("link", link.name, "its <inertia> " + why);
    if (joints_.empty()) return;  // before the first joint: the base, which does not move
    const Pose frame = at * pose_of(in.origin);
    joints_.back().parts.push_back({in.mass, frame.p, frame.r * i * frame.r.transpose()});
  }

  ArmDescription finish() {
    if (!joints_.empty()) joints_.back().placement = end_pose_;
    apply_drives();
    ArmDescription arm;
    arm.base_rotation = base_.r;
    arm.base_m = base_.p;
    arm.gravity_mps2 = options_.gravity_mps2;
    arm.end_point_m = options_.end_point_m;
    for (ChainJoint& j : joints_) {
      if (j.parts.empty())  // the body a joint moves: its link and the links fixed to it
        fail("link", j.child,
             "has no <inertial>, nor does any link fixed to it: the body joint '" + j.name +
                 "' moves needs one");
      // The parts were gathered in the turned aligned frame; frame i is that frame moved by P_i.
      const Body b = combined(j.parts);
      j.link.placement_rotation = j.placement.r;
      j.link.placement_m = j.placement.p;
      j.link.mass_kg = b.mass;
      j.link.com_m = j.placement.r.transpose() * (b.com - j.placement.p);
      j.link.inertia_kgm2 = j.placement.r.transpose() * b.inertia * j.placement.r;
      arm.links.push_back(j.link);
    }
    return arm;
  }

  void apply_drives() {
    for (const RobotDrive& d : options_.drives) {
      const auto it = std::find_if(joints_.begin(), joints_.end(),
                                   [&](const ChainJoint& j) { return j.name == d.joint; });
      if (it == joints_.end()) {
        std::string names;
        for (const ChainJoint& j : joints_) names += (names.empty() ? "" : ", ") + j.name;
        d.site.fail("joint '" + d.joint + "' is not a joint of the URDF's chain (" + names + ")");
      }
      if (it->driven) d.site.fail("joint '" + d.joint + "' has a [[drive]] already");
      it->driven = true;
      const std::vector<std::string>& given = d.drive.given;
      const auto gives = [&](const char* k) {
        return std::find(given.begin(), given.end(), k) != given.end();
      };
      LinkParams& l = it->link;
      if (l.viscous_motor != 0.0 && gives("viscous_motor"))
        d.site.fail("joint '" + d.joint +
                    "' has damping in the URDF's <dynamics>; give viscous friction in one place");
      if (l.coulomb_pos_motor != 0.0 && gives("coulomb_motor"))
        d.site.fail("joint '" + d.joint +
                    "' has friction in the URDF's <dynamics>; give Coulomb friction in one place");
      const LinkParams& g = d.drive.link;
      l.motor_inertia_kgm2 = g.motor_inertia_kgm2;
      l.gear_ratio = g.gear_ratio;
      // The URDF's joint-side friction, motor side through the gears.
      const double r = std::abs(l.gear_ratio);
      l.viscous_motor = gives("viscous_motor") ? g.viscous_motor : l.viscous_motor / (r * r);
      if (gives("coulomb_motor")) {
        l.coulomb_pos_motor = g.coulomb_pos_motor;
        l.coulomb_neg_motor = g.coulomb_neg_motor;
      } else {
        l.coulomb_pos_motor /= r;
        l.coulomb_neg_motor /= r;
      }
    }
  }

  struct ChainJoint {
    std::string name, child;  // the joint's and its child link's
    LinkParams link;
    std::vector<Body> parts;  // in the turned aligned frame
    Pose placement;           // P_i: frame i in the turned aligned frame
    bool driven = false;
  };

  const std::string& origin_;
  const UrdfOptions& options_;
  std::vector<ChainJoint> joints_;
  Pose base_;
  const urdf::ModelInterface* model_ = nullptr;
  Pose end_pose_;  // the end link's, in the last turned frame
};

}  // namespace

ArmDescription parse_urdf(const std::string& xml, const std::string& origin,
                          const UrdfOptions& options) {
  return UrdfReader(origin, options).read(xml);
}

}  // namespace rct
