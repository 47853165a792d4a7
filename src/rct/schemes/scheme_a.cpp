// Scheme A: compensate acceleration, velocity and position references (3n outputs).
#include "rct/schemes/reference_compensation.hpp"

namespace rct {
namespace {
struct SchemeA : ReferenceCompensation {
  SchemeA() : ReferenceCompensation({true, true, true}) {}
};
}  // namespace
RCT_REGISTER_SCHEME(SchemeA, "A",
                    "RCT: network adds phi_a, phi_d, phi_q to the reference (3n outputs)");
}  // namespace rct
