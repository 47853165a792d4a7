// No compensation: the plain computed-torque controller on the nominal model.
#include "rct/schemes/scheme.hpp"

namespace rct {
namespace {
struct Uncompensated : Scheme {};
}  // namespace
RCT_REGISTER_SCHEME(Uncompensated, "uncompensated",
                    "computed torque on the nominal model, no network");
}  // namespace rct
