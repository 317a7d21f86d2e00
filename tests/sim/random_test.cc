// Tests sim/random.h: the SplitMix64 sequence against published reference values, seeding
// and splitting laws, and the moments of the uniform and Gaussian draws.
#include "sim/random.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

namespace adit::sim {
namespace {

TEST_CASE("SplitMix64 matches the reference sequence", "[random]") {
  // Seed 0: the first outputs of Vigna's splitmix64.c; seed 1234567: the values quoted for
  // Java's SplittableRandom. Recomputed independently with Python big integers.
  Rng zero(0);
  CHECK(zero.Next() == 0xE220A8397B1DCDAFULL);
  CHECK(zero.Next() == 0x6E789E6AA1B965F4ULL);
  CHECK(zero.Next() == 0x06C45D188009454FULL);
  Rng other(1234567);
  CHECK(other.Next() == 0x599ED017FB08FC85ULL);
  CHECK(other.Next() == 0x2C73F08458540FA5ULL);
  CHECK(other.Next() == 0x883EBCE5A3F27C77ULL);
}

TEST_CASE("Same seed gives the same draws and another seed other draws", "[random]") {
  Rng a(42), b(42), c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double ga = a.Gaussian();
    REQUIRE(ga == b.Gaussian());
    if (ga != c.Gaussian()) ++differ;
  }
  CHECK(differ == 1000);
}

TEST_CASE("Uniform01 lies in 0..1 with mean 1/2 and variance 1/12", "[random]") {
  Rng rng(7);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform01();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  // Standard error of the mean is sqrt(1/12/n) = 6.5e-4; allow 5 of them.
  CHECK(std::abs(mean - 0.5) < 3.3e-3);
  CHECK(std::abs(var - 1.0 / 12.0) < 2e-3);
}

TEST_CASE("Gaussian has mean 0 and variance 1 and the normal tail mass", "[random]") {
  Rng rng(11);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  int beyond_2sigma = 0;
  for (int i = 0; i < n; ++i) {
    const double g = rng.Gaussian();
    sum += g;
    sum_sq += g * g;
    if (std::abs(g) > 2.0) ++beyond_2sigma;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  CHECK(std::abs(mean) < 0.012);       // 5 standard errors of 1/sqrt(n)
  CHECK(std::abs(var - 1.0) < 0.016);  // 5 standard errors of sqrt(2/n)
  // P(|g| > 2) = 0.0455; its standard error over n draws is 4.7e-4.
  CHECK(std::abs(beyond_2sigma / double(n) - 0.0455) < 2.5e-3);
  Rng scaled(11);
  CHECK(scaled.Gaussian(3.0, 2.0) == Approx(3.0 + 2.0 * Rng(11).Gaussian()));
}

TEST_CASE("UniformIndex covers every value evenly", "[random]") {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[rng.UniformIndex(7)];
  for (int c : counts) CHECK(std::abs(c - 10000) < 500);
}

TEST_CASE("Split streams are independent of later parent draws", "[random]") {
  Rng parent(5);
  Rng child = parent.Split();
  Rng parent_again(5);
  Rng child_again = parent_again.Split();
  parent.Next();  // draws on the parent do not change the child
  for (int i = 0; i < 10; ++i) REQUIRE(child.Next() == child_again.Next());
  CHECK(Rng(5).Split().Next() != Rng(5).Next());
}

}  // namespace
}  // namespace adit::sim
