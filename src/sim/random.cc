#include "sim/random.h"

#include <cmath>

#include "base/check.h"

namespace adit::sim {

std::uint64_t Rng::Next() {
  state_ += 0x9E3779B97F4A7C15ULL;                       // step 1
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;           // step 2
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;           // step 3
  return z ^ (z >> 31);                                  // step 4
}

double Rng::Uniform01() {
  return static_cast<double>(Next() >> 11) * 0x1.0p-53;
}

double Rng::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

std::uint64_t Rng::UniformIndex(std::uint64_t n) {
  ADIT_CHECK(n > 0);
  // Reject the top partial block of 2^64 so every residue is equally likely.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  for (;;) {
    const std::uint64_t x = Next();
    if (x < limit) return x % n;
  }
}

double Rng::Gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia polar: a point uniform in the unit disc gives two independent normals.
  // The loop accepts with probability pi/4, so it ends after ~1.27 tries on average.
  for (;;) {
    const double u = 2.0 * Uniform01() - 1.0;
    const double v = 2.0 * Uniform01() - 1.0;
    const double s = u * u + v * v;
    if (s >= 1.0 || s == 0.0) continue;
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
}

double Rng::Gaussian(double mean, double sigma) { return mean + sigma * Gaussian(); }

bool Rng::Bernoulli(double p) { return Uniform01() < p; }

Rng Rng::Split() {
  // A fresh seed drawn from this stream, mixed once more so child and parent diverge.
  return Rng(Next() ^ 0xD1B54A32D192ED03ULL);
}

}  // namespace adit::sim
