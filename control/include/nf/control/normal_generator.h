// A fast seeded source of standard normal numbers for the sensor noise: the ziggurat method of
// G. Marsaglia and W. W. Tsang, "The ziggurat method for generating random variables", Journal of
// Statistical Software 5(8), 2000 (128 layers, r = 3.442619855899, V = 9.91256303526217e-3), driven by
// the xoshiro256++ generator of D. Blackman and S. Vigna, "Scrambled linear pseudorandom number
// generators", ACM TOMS 47(4), 2021 (state seeded with SplitMix64, as its authors recommend).
//
// Why not std::normal_distribution: libstdc++ uses the polar method (a log and a sqrt per pair, plus
// rejections); the ziggurat needs one 64-bit draw, a table lookup and a multiply in most draws (the
// rest: the wedge test with one exp, or the tail beyond r with two logs). The sequence is exact (no approximation
// of the density) and the same on every platform and standard library for a given seed, unlike
// std::normal_distribution, whose algorithm the standard leaves open.
//
// Tested in tests/control/normal_generator_test.cc: moments, tail fractions, a Kolmogorov-Smirnov test
// against the normal CDF, determinism per seed.
#ifndef NF_CONTROL_NORMAL_GENERATOR_H_
#define NF_CONTROL_NORMAL_GENERATOR_H_

#include <array>
#include <cstdint>

namespace nf {

class NormalGenerator {
 public:
  explicit NormalGenerator(std::uint64_t seed = 0) : tables_(&Tables()) { Seed(seed); }
  // Restarts the sequence of `seed` (the state after construction with it).
  void Seed(std::uint64_t seed);

  // A standard normal sample (mean 0, standard deviation 1).
  double operator()() {
    for (;;) {
      const std::uint64_t u = NextBits();
      const unsigned layer = static_cast<unsigned>(u & (kLayers - 1));
      const bool negative = (u & kLayers) != 0;
      const double x = Uniform53(u) * tables_->x[layer];
      // Fast path: inside the rectangle that lies wholly under the density.
      if (x < tables_->x[layer + 1]) return negative ? -x : x;
      const double s = Slow(layer, x);
      if (s >= 0.0) return negative ? -s : s;
    }
  }

  // Sets the raw xoshiro256++ state (not all zero), to check the generator against its reference code.
  void SetStateForTesting(const std::array<std::uint64_t, 4>& state) { s_ = state; }

  // The next 64 random bits of xoshiro256++.
  std::uint64_t NextBits() {
    const std::uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

 private:
  static constexpr unsigned kLayers = 128;
  struct ZigguratTables {
    // x[0] = V / f(r) (the base layer's virtual width), x[1] = r, ..., x[128] = 0 (layer i spans
    // [0, x[i]] and lies wholly under the density f(x) = exp(-x^2/2) up to x[i+1]); fx[i] = f(x[i]).
    std::array<double, kLayers + 1> x, fx;
  };
  static const ZigguratTables& Tables();
  static std::uint64_t Rotl(std::uint64_t v, int k) { return (v << k) | (v >> (64 - k)); }
  // Uniform in [0, 1) from the top 53 bits (the low 8 bits choose the layer and the sign).
  static double Uniform53(std::uint64_t u) { return static_cast<double>(u >> 11) * 0x1.0p-53; }
  // The rare cases: the tail beyond r (layer 0) or the wedge test. Returns the accepted |sample|, or
  // -1 to draw again.
  double Slow(unsigned layer, double x);

  const ZigguratTables* tables_;  // shared by all generators, built once
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace nf

#endif  // NF_CONTROL_NORMAL_GENERATOR_H_
