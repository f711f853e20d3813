// Internal helpers of control (not installed): a small deterministic generator for seeds.
#ifndef NF_CONTROL_SRC_CONFIG_UTIL_H_
#define NF_CONTROL_SRC_CONFIG_UTIL_H_

#include <cstdint>

namespace nf::control_internal {

// SplitMix64: small, portable, deterministic (the same numbers on every platform and library).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

inline std::uint64_t Mix(std::uint64_t a, std::uint64_t b) {
  SplitMix64 g(a ^ (b * 0xD1B54A32D192ED03ULL));
  g.Next();
  return g.Next();
}

}  // namespace nf::control_internal

#endif  // NF_CONTROL_SRC_CONFIG_UTIL_H_
