#include "nf/core/vector_exp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace nf::internal {
namespace {

typedef double VecD8 __attribute__((vector_size(8 * sizeof(double))));
typedef std::uint64_t VecU8 __attribute__((vector_size(8 * sizeof(double))));

// Exp2N8 of every value, 8 lanes x 3 vectors at a time (the interleaved form the callers use).
std::vector<double> Exp2All(const std::vector<double>& t) {
  std::vector<double> out(t.size());
  for (std::size_t base = 0; base < t.size(); base += 24) {
    VecD8 v[3];
    for (int k = 0; k < 24; ++k) v[k / 8][k % 8] = base + k < t.size() ? t[base + k] : 0.0;
    Exp2N8<VecD8, VecU8, 3>(v);
    for (int k = 0; k < 24 && base + k < t.size(); ++k) out[base + k] = v[k / 8][k % 8];
  }
  return out;
}

double UlpsApart(double a, double b) {
  return std::abs(a - b) / (std::nextafter(b, std::numeric_limits<double>::infinity()) - b);
}

TEST(VectorExpTest, Exp2IsWithinFourUlpsOfTheLibraryOverTheNormalRange) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> wide(-1021.0, 1023.0), near_zero(-2.0, 2.0);
  std::vector<double> t;
  for (int k = 0; k < 200000; ++k) t.push_back(k % 2 == 0 ? wide(rng) : near_zero(rng));
  // Exact multiples of 1/8 (table entries, f = 0) and the half-way points between them (|f| = 1/16).
  for (int k = -16; k <= 16; ++k) t.push_back(k / 16.0);
  const std::vector<double> y = Exp2All(t);
  double worst = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    ASSERT_TRUE(std::isfinite(y[k])) << "t = " << t[k];
    worst = std::max(worst, UlpsApart(y[k], std::exp2(t[k])));
  }
  EXPECT_LE(worst, 4.0);
  EXPECT_EQ(Exp2All({0.0})[0], 1.0);
  EXPECT_EQ(Exp2All({-3.0})[0], 0.125);
}

TEST(VectorExpTest, Exp2UnderflowsGraduallyToZeroAndNeverGivesNan) {
  const std::vector<double> t = {-1022.0, -1030.5, -1074.0, -1075.5, -1500.0, -2100.0};
  const std::vector<double> y = Exp2All(t);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_GE(y[k], 0.0) << "t = " << t[k];
    // Subnormal results: within one subnormal step (or two ulps, where larger) of the library's.
    const double tolerance = std::max(std::numeric_limits<double>::denorm_min(), 2.3e-16 * std::exp2(t[k]));
    EXPECT_NEAR(y[k], std::exp2(t[k]), tolerance) << "t = " << t[k];
  }
  EXPECT_EQ(y[4], 0.0);
  EXPECT_EQ(y[5], 0.0);
}

TEST(VectorExpTest, ExpIsWithinFourUlpsOfTheLibrary) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> range(-708.0, 708.0);
  double worst = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double x = range(rng);
    VecD8 v = {x, -x, x / 3, -x / 7, x / 100, -x / 1000, 0.5, -0.5};
    const VecD8 y = VectorExp<VecD8, VecU8>(v);
    for (int t = 0; t < 8; ++t) worst = std::max(worst, UlpsApart(y[t], std::exp(v[t])));
  }
  EXPECT_LE(worst, 4.0);
}

}  // namespace
}  // namespace nf::internal
