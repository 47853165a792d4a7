// The first three links of the PUMA 560 and their drives.
#pragma once

#include <stdexcept>
#include <string>

#include "rct/robot/any_chain.hpp"
#include "rct/robot/serial_chain.hpp"

namespace rct {

using Chain3 = SerialChain<kJoints>;

/// Links 1–3 of the PUMA 560 in standard DH with their inertial parameters, motor inertia, gear
/// ratios and friction, from Corke's Robotics Toolbox `mdl_puma560` (P. Corke, "A Robotics Toolbox
/// for MATLAB", IEEE Robotics & Automation Magazine 3(1), 1996; inertial data from B. Armstrong,
/// O. Khatib, J. Burdick, "The explicit dynamic model and inertial parameters of the PUMA 560
/// arm", ICRA 1986, and P. Corke, B. Armstrong-Hélouvry, "A search for consensus among model
/// parameters reported for the PUMA 560 robot", ICRA 1994).
///
/// The end point is the wrist centre: d4 = 0.4318 m along z3 (the origin of frames 4–6, which is
/// independent of the wrist joints), so the three-link task is defined without the wrist.
/// Gravity is 9.81 m/s^2 along -z0.
Chain3 puma560();

/// Which of the four analytic inverse-kinematics solutions of the arm is meant.
///  - shoulder: `right` reaches forward (the wrist lies on the +x1 side of joint 2, X >= 0 in the
///    arm plane), `left` reaches over backwards (X < 0).
///  - elbow: `up` puts the elbow above the shoulder–wrist line, `down` below it.
struct IkBranch {
  enum class Shoulder { kRight, kLeft } shoulder = Shoulder::kRight;
  enum class Elbow { kUp, kDown } elbow = Elbow::kUp;
};

/// Parses "right"/"left" and "up"/"down"; throws std::invalid_argument naming the bad word.
IkBranch::Shoulder parse_shoulder(const std::string& s);
IkBranch::Elbow parse_elbow(const std::string& s);
const char* to_string(IkBranch::Shoulder s);
const char* to_string(IkBranch::Elbow e);

/// Thrown when a Cartesian target has no inverse-kinematics solution.
struct UnreachableTarget : std::domain_error {
  using std::domain_error::domain_error;
};

/// Why puma_inverse_kinematics does not apply to `chain` (its twists, offsets or end point), or ""
/// when it does.
std::string puma_geometry_mismatch(const Chain3& chain);
/// The same for a chain of any count (one of other than three joints is not of the geometry).
std::string puma_geometry_mismatch(const AnyChain& chain);

/// Analytic inverse kinematics of the wrist centre of a PUMA-like arm (alpha = +pi/2, 0, -pi/2;
/// a1 = d1 = d2 = 0, joint offsets zero). Throws UnreachableTarget for points out of reach and
/// std::invalid_argument for a chain of another geometry. Angles are wrapped into (-pi, pi], or,
/// when `near` is given, into (near - pi, near + pi] joint by joint, which keeps a path that
/// passes through +-pi (the PUMA's elbow sits near q3 = pi) continuous.
JointVec puma_inverse_kinematics(const Chain3& chain, const Vec3& p, IkBranch branch,
                                 const JointVec* near = nullptr);

}  // namespace rct
