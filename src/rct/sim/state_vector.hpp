// Which N_Vector a SUNDIALS plant keeps its state in. The fixed-size one (fixed_nvector.hpp) is
// the faster and gives the serial one's bits; the serial one stays selectable so that tests can
// compare the two on whole runs.
#pragma once

namespace rct {

enum class StateVector { kFixedSize, kSerial };

}  // namespace rct
