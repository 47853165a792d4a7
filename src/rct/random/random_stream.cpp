#include "rct/random/random_stream.hpp"

#include <cmath>

namespace rct {

double RandomStream::canonical() {
  // The word rounded to double, over 2^64: exact but for the rounding of the word, which can
  // reach 2^64 itself; the largest double below 1 stands for it, as generate_canonical does.
  const double u = double(raw()) * 0x1.0p-64;
  return u >= 1.0 ? std::nextafter(1.0, 0.0) : u;
}

double RandomStream::normal() {
  if (has_saved_) {
    has_saved_ = false;
    return saved_;
  }
  double x, y, r2;
  do {
    x = 2.0 * canonical() - 1.0;
    y = 2.0 * canonical() - 1.0;
    r2 = x * x + y * y;
  } while (r2 > 1.0 || r2 == 0.0);
  const double mult = std::sqrt(-2.0 * std::log(r2) / r2);
  saved_ = x * mult;
  has_saved_ = true;
  return y * mult;
}

}  // namespace rct
