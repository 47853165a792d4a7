// No compensation: the plain computed-torque controller on the nominal model.
#include "rct/schemes/scheme.hpp"

namespace rct {
namespace {
struct Uncompensated : Scheme {
  int output_count() const override { return 0; }
  void apply(const Eigen::VectorXd&, Compensation&) const override {}
  void output_error(const JointVec&, const Gains&, OutputError, Eigen::VectorXd&) const override {}
};
}  // namespace
RCT_REGISTER_SCHEME(Uncompensated, "uncompensated",
                    "computed torque on the nominal model, no network");
}  // namespace rct
