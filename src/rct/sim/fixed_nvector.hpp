// The plant's state as an N_Vector of 2 n doubles held inline, for an arm of n = 2 to 7 joints:
// SUNDIALS lets a program supply its own vector, and the serial one spends most of a default
// sample's solver time in generic loops over six numbers (a weighted norm cost 157 instructions).
// Each length is its own instance, so that every loop knows its length at compile time. Internal
// to src/rct/sim.
//
// Every operation does the serial N_Vector's arithmetic (SUNDIALS 6.4, with its fused operations
// enabled) element by element in the same order, special cases included (a linear sum with a == b
// is a (x + y), not a x + b y), so a solver sees the same bits: tests/sim/fixed_nvector_test.cpp
// compares every operation with the serial vector's at every length, and ClosedLoop.TheFixedSize-
// VectorGivesTheSerialVectorsBits whole runs. The vector-array operations that neither CVODE nor
// ERKStep nor the fixed-point solver calls are left to SUNDIALS' generic fallbacks, which round as
// the serial ones do.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

namespace rct {

/// A new vector of `length` doubles (uninitialised), length = 2 n for n = 2 to 7 joints; N_VClone
/// and N_VDestroy work on it as on any N_Vector. Returns null for another length or when out of
/// memory.
N_Vector new_fixed_vector(SUNContext ctx, int length);

}  // namespace rct
