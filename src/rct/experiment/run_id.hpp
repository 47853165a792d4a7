// The id of a run: a hash of what makes it that run (config/run_identity.hpp) and, when its gain
// is tuned, of the tuner. Sweeps name their rows by it; a calibration's journal its runs.
#pragma once

#include <cstdint>
#include <string>

#include "rct/config/run_config.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

/// 64-bit FNV-1a.
std::uint64_t fnv1a64(const std::string& text);

/// 16 lowercase hex digits.
std::string hex16(std::uint64_t h);

/// The run's id (16 hex digits). Keys that cannot change the run are left out: the network and
/// learning keys of a scheme without network, the perturbation seed without perturbation. (The
/// run itself still carries the values given; its row shows them.)
std::string run_id(const RunConfig& cfg, bool tuned, const TunerParams& tuner);

/// Whether `s` has the form of a run id (16 lowercase hex digits).
bool is_run_id(const std::string& s);

}  // namespace rct
