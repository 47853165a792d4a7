// The project's one source of random draws: uniform and normal numbers from the raw output of
// std::mt19937_64, by algorithms written here, so that a seed gives the same bits with any
// standard library (the engine's output is fixed by the C++ standard; its distributions are not).
#pragma once

#include <cstdint>
#include <random>

namespace rct {

/// A seeded stream of draws. Each kind of draw consumes the engine's raw 64-bit words as stated
/// below; a stream is meant for one consumer (a network's initial weights, a sensor's noise).
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  /// The engine's next raw word.
  std::uint64_t raw() { return engine_(); }

  /// Uniform on [0, 1) with 53 random bits: (word >> 11) 2^-53, one word.
  double uniform() { return double(raw() >> 11) * 0x1.0p-53; }

  /// Uniform on [-scale, scale): scale (2 uniform() - 1), one word.
  double symmetric(double scale) { return scale * (2.0 * uniform() - 1.0); }

  /// Standard normal by Marsaglia's polar method: u = word 2^-64 (1 - 2^-53 where that rounds to
  /// 1), x = 2u - 1 and y likewise from the next word, rejected unless 0 < r2 = x^2 + y^2 <= 1;
  /// returns y sqrt(-2 ln r2 / r2) and keeps x sqrt(-2 ln r2 / r2) for the next call. This is
  /// libstdc++'s std::normal_distribution<double> on mt19937_64 step for step, so runs made with
  /// it before keep their bits; with another standard library they now agree too. The bits rely
  /// on the C library's log (sqrt is exact under IEEE 754).
  double normal();

 private:
  double canonical();
  std::mt19937_64 engine_;
  double saved_ = 0.0;
  bool has_saved_ = false;
};

}  // namespace rct
