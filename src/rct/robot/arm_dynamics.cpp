#include "rct/robot/arm_dynamics.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rct/robot/dynamics.hpp"

namespace rct {

namespace {

/// x = D^{-1} b for a symmetric positive definite 3 x 3 D, by Cholesky D = L L' written out: a
/// third of Eigen's general fixed-size LLT here. Non-finite when D is not positive definite.
Vec3 solve_spd3(const Mat3& d, const Vec3& b) {
  const double l00 = std::sqrt(d(0, 0)), i00 = 1.0 / l00;
  const double l10 = d(1, 0) * i00, l20 = d(2, 0) * i00;
  const double l11 = std::sqrt(d(1, 1) - l10 * l10), i11 = 1.0 / l11;
  const double l21 = (d(2, 1) - l20 * l10) * i11;
  const double l22 = std::sqrt(d(2, 2) - l20 * l20 - l21 * l21), i22 = 1.0 / l22;
  const double y0 = b[0] * i00, y1 = (b[1] - l10 * y0) * i11,
               y2 = (b[2] - l20 * y0 - l21 * y1) * i22;
  const double x2 = y2 * i22, x1 = (y1 - l21 * x2) * i11;
  return Vec3((y0 - l10 * x1 - l20 * x2) * i00, x1, x2);
}

}  // namespace

const char* to_string(DynamicsForm f) { return f == DynamicsForm::kRne ? "rne" : "closed_form"; }

DynamicsForm parse_dynamics_form(const std::string& s) {
  if (s == "closed_form") return DynamicsForm::kClosedForm;
  if (s == "rne") return DynamicsForm::kRne;
  throw std::invalid_argument("dynamics form '" + s + "' is not one of: closed_form, rne");
}

std::string closed_form_mismatch(const Chain3& chain) {
  constexpr double half_pi = std::numbers::pi / 2;
  const std::array<double, kJoints> twist{half_pi, 0.0, -half_pi};
  if (const std::string why = dh_geometry_mismatch(chain); !why.empty()) return why;
  for (int i = 0; i < kJoints; ++i)
    if (!(std::abs(chain.links[i].alpha_rad - twist[i]) <= 1e-12))
      return "link " + std::to_string(i + 1) + "'s twist is not the PUMA 560's";
  if (chain.gravity_mps2.x() != 0.0 || chain.gravity_mps2.y() != 0.0)
    return "gravity is not along the first joint's axis";
  return "";
}

Puma3Parameters closed_form_parameters(const Chain3& chain) {
  Puma3Parameters p;
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams& l = chain.links[i];
    const Vec3& c = l.com_m;
    const Mat3 j = l.inertia_kgm2 + point_mass_inertia(l.mass_kg, c);
    p.mass[i] = l.mass_kg;
    for (int k = 0; k < 3; ++k) p.first_moment[i][k] = l.mass_kg * c[k];
    p.inertia[i] = {j(0, 0), 0.5 * (j(0, 1) + j(1, 0)), 0.5 * (j(0, 2) + j(2, 0)),
                    j(1, 1), 0.5 * (j(1, 2) + j(2, 1)), j(2, 2)};
    p.a[i] = l.a_m;
    p.d[i] = l.d_m;
  }
  p.gravity = -chain.gravity_mps2.z();
  return p;
}

std::string closed_form_mismatch(const AnyChain& chain) {
  if (const auto* c = std::get_if<Chain3>(&chain)) return closed_form_mismatch(*c);
  return "it has " + std::to_string(joint_count(chain)) +
         " joints, and the closed form is the PUMA 560's first three";
}

ArmDynamics::ArmDynamics(const AnyChain& chain, DynamicsForm form)
    : ArmDynamics(std::visit([form](const auto& c) { return ArmDynamics(c, form); }, chain)) {}

AnyChain ArmDynamics::any_chain() const {
  return std::visit([](const auto& d) { return AnyChain(d.chain()); }, rne_);
}

const Chain3& ArmDynamics::chain() const {
  if (const auto* d = std::get_if<ChainDynamics<3>>(&rne_)) return d->chain();
  throw std::logic_error("ArmDynamics::chain(): the arm has " + std::to_string(joints()) +
                         " joints, not three");
}

ArmDescription ArmDynamics::description() const {
  return std::visit([](const auto& d) { return describe_arm(d.chain()); }, rne_);
}

void ArmDynamics::prepare_closed_form() {
  const Chain3& c = rne3().chain();
  rotor_ = rotor_inertia(c);
  for (int i = 0; i < 3; ++i) offset_[std::size_t(i)] = c.links[std::size_t(i)].theta_offset_rad;
  if (const std::string why = closed_form_mismatch(c); !why.empty())
    throw std::invalid_argument("the closed-form dynamics do not apply: " + why +
                                " (model.dynamics = \"rne\" handles any chain)");
  puma3_coefficients(closed_form_parameters(c), coefficients_);
}

JointVec ArmDynamics::friction(const JointVec& qd) const {
  return std::visit([&](const auto& d) -> JointVec { return d.friction(qd); }, rne_);
}

void ArmDynamics::mass_and_bias(const JointVec& q, const JointVec& qd, JointMat& d,
                                JointVec& h) const {
  if (form_ == DynamicsForm::kRne) {
    std::visit(
        [&](const auto& rne) {
          const auto s = rne.state(q);
          d = rne.mass_matrix(s);
          h = rne.bias(s, qd);
        },
        rne_);
    return;
  }
  Mat3 d3;
  Vec3 h3;
  closed_form(q, qd, d3, h3);
  d = d3;
  h = h3;
}

void ArmDynamics::closed_form(const JointVec& q, const JointVec& qd, Mat3& d, Vec3& h) const {
  const double th2 = q[1] + offset_[1], th3 = q[2] + offset_[2];
  const Puma3Trig t{std::sin(th2), std::cos(th2), std::sin(th3), std::cos(th3)};
  const Vec3 qd3 = qd;
  puma3_mass_and_bias(coefficients_, t, qd3.data(), d.data(), h.data());
  d.diagonal() += rotor_;
}

// The generic form is the chain's own (model.dynamics = "rne" reproduces earlier results bit for
// bit).
JointVec ArmDynamics::forward(const JointVec& q, const JointVec& qd, const JointVec& tau) const {
  if (form_ == DynamicsForm::kRne)
    return std::visit([&](const auto& d) -> JointVec { return d.forward(q, qd, tau); }, rne_);
  Mat3 d;
  Vec3 h;
  closed_form(q, qd, d, h);
  return solve_spd3(d, Vec3(tau) - h - rne3().friction(qd));
}

JointVec ArmDynamics::inverse(const JointVec& q, const JointVec& qd, const JointVec& u) const {
  if (form_ == DynamicsForm::kRne)
    return std::visit([&](const auto& d) -> JointVec { return d.inverse(q, qd, u); }, rne_);
  Mat3 d;
  Vec3 h;
  closed_form(q, qd, d, h);
  return d * Vec3(u) + h + rne3().friction(qd);
}

}  // namespace rct
