// Scheme B: compensate velocity and position references (2n outputs).
#include "rct/schemes/reference_compensation.hpp"

namespace rct {
namespace {
struct SchemeB : ReferenceCompensation {
  SchemeB() : ReferenceCompensation({false, true, true}) {}
};
}  // namespace
RCT_REGISTER_SCHEME(SchemeB, "B", "RCT: network adds phi_d, phi_q to the reference (2n outputs)");
}  // namespace rct
