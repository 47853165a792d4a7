// Scheme C: compensate the position reference only (n outputs).
#include "rct/schemes/reference_compensation.hpp"

namespace rct {
namespace {
struct SchemeC : ReferenceCompensation {
  SchemeC() : ReferenceCompensation({false, false, true}) {}
};
}  // namespace
RCT_REGISTER_SCHEME(SchemeC, "C", "RCT: network adds phi_q to the position reference (n outputs)");
}  // namespace rct
