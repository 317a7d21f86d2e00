// The simulator's own pseudo-random generator and draws. All randomness of adit lives in
// sim/ and comes from one Rng passed by reference, seeded by the scenario.
//
// Why our own: std::uniform_real_distribution, std::normal_distribution and friends are
// implementation-defined -- libstdc++ and libc++ give different sequences for the same
// engine -- so a simulated mission would not replay across compilers (docs/simulator.md).
//
// Generator: SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number
// generators", OOPSLA 2014; the constants of Vigna's public-domain splitmix64.c):
//   1. state += 0x9E3779B97F4A7C15
//   2. z = state; z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9
//   3. z = (z ^ (z >> 27)) * 0x94D049BB133111EB
//   4. return z ^ (z >> 31)
// It passes BigCrush, has period 2^64 and a 64-bit state that is trivial to seed and copy.
#pragma once

#include <cstdint>

namespace adit::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  // Steps 1-4 above.
  std::uint64_t Next();

  // Uniform on [0, 1): the top 53 bits scaled by 2^-53, so every double is exact.
  double Uniform01();
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi);
  // Uniform integer on [0, n) without modulo bias (rejection); n > 0.
  std::uint64_t UniformIndex(std::uint64_t n);
  // Standard normal by the Marsaglia polar method; the second value of each pair is kept
  // for the next call, so the sequence depends only on the seed and the call order.
  double Gaussian();
  // Normal with mean and standard deviation sigma >= 0.
  double Gaussian(double mean, double sigma);
  // True with probability p.
  bool Bernoulli(double p);

  // An independent generator for a sub-stream (one per sensor), so adding draws to one
  // sensor does not shift the noise of another.
  Rng Split();

  std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace adit::sim
