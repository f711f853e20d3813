#include "nf/control/normal_generator.h"

#include <cmath>

#include "config_util.h"

namespace nf {

void NormalGenerator::Seed(std::uint64_t seed) {
  control_internal::SplitMix64 mix(seed);
  for (auto& word : s_) word = mix.Next();  // never all zero: SplitMix64 is a bijection of distinct states
}

const NormalGenerator::ZigguratTables& NormalGenerator::Tables() {
  static const ZigguratTables tables = [] {
    // Marsaglia & Tsang (2000), 128 layers of equal area V: r is the start of the tail.
    constexpr double r = 3.442619855899;
    constexpr double v = 9.91256303526217e-3;
    auto f = [](double x) { return std::exp(-0.5 * x * x); };
    ZigguratTables t{};
    t.x[0] = v / f(r);
    t.x[1] = r;
    for (unsigned i = 1; i < kLayers - 1; ++i)
      t.x[i + 1] = std::sqrt(-2.0 * std::log(v / t.x[i] + f(t.x[i])));
    t.x[kLayers] = 0.0;
    for (unsigned i = 0; i <= kLayers; ++i) t.fx[i] = f(t.x[i]);
    return t;
  }();
  return tables;
}

double NormalGenerator::Slow(unsigned layer, double x) {
  const ZigguratTables& t = *tables_;
  if (layer == 0) {
    // Tail beyond r (Marsaglia 1964): x = r - ln(U1)/r, accepted when -2 ln(U2) > (ln(U1)/r)^2.
    const double r = t.x[1];
    for (;;) {
      const double e = -std::log(1.0 - Uniform53(NextBits())) / r;
      const double w = -std::log(1.0 - Uniform53(NextBits()));
      if (w + w > e * e) return r + e;
    }
  }
  // Wedge between f(x[layer]) and f(x[layer + 1]): accept if a uniform height falls under the density.
  const double height = t.fx[layer] + Uniform53(NextBits()) * (t.fx[layer + 1] - t.fx[layer]);
  return height < std::exp(-0.5 * x * x) ? x : -1.0;
}

}  // namespace nf
