// LaneVector<T, kPartBytes>: 8 lanes of T as 8 * sizeof(T) / kPartBytes native vectors, with the
// operators of GCC/Clang vector extensions (lane by lane arithmetic, comparisons giving int64 masks,
// bit casts by explicit conversion). core's kernels are written for vectors of 8 doubles; where the
// target's vector registers are narrower (AVX2: 4 doubles, SSE2: 2), GCC 12 keeps a
// vector_size(64) variable in memory and moves its lanes through general registers. Split into
// native parts, every operation is one instruction per part, and the arithmetic of each lane is the
// same as with the native 8-lane type (same operations in the same order, multiply-adds contracted the
// same way).
#ifndef NF_CORE_LANE_VECTOR_H_
#define NF_CORE_LANE_VECTOR_H_

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

namespace nf::internal {

template <typename T, int kPartBytes>
struct LaneVector {
  typedef T Part __attribute__((vector_size(kPartBytes)));
  typedef std::int64_t Mask __attribute__((vector_size(kPartBytes)));
  static constexpr int kPartLanes = kPartBytes / static_cast<int>(sizeof(T));
  static constexpr int kParts = 8 / kPartLanes;
  static_assert(kParts * kPartLanes == 8, "8 lanes in whole parts");

  Part part[kParts];

  LaneVector() : part{} {}
  // Lanes a[0], ..., a[7].
  template <typename... A, std::enable_if_t<sizeof...(A) == 8, int> = 0>
  LaneVector(A... a) {  // NOLINT(google-explicit-constructor): VecD{...} as with vector types
    const T v[8] = {static_cast<T>(a)...};
    for (int k = 0; k < kParts; ++k)
      part[k] = FromArray(v + k * kPartLanes, std::make_index_sequence<kPartLanes>{});
  }
  // v in every lane (its bits: -0 stays -0).
  static LaneVector Splat(T v) {
    LaneVector r;
    for (int k = 0; k < kParts; ++k) r.part[k] = SplatPart(v, std::make_index_sequence<kPartLanes>{});
    return r;
  }
  static LaneVector Load(const T* p) {
    LaneVector r;
    for (int k = 0; k < kParts; ++k) std::memcpy(&r.part[k], p + k * kPartLanes, sizeof(Part));
    return r;
  }
  void Store(T* p) const {
    for (int k = 0; k < kParts; ++k) std::memcpy(p + k * kPartLanes, &part[k], sizeof(Part));
  }
  T operator[](int i) const {
    T out;
    std::memcpy(&out, reinterpret_cast<const char*>(part) + i * sizeof(T), sizeof(T));
    return out;
  }
  // Bit cast, lane by lane (as a C cast between vector types).
  template <typename U>
  explicit operator LaneVector<U, kPartBytes>() const {
    LaneVector<U, kPartBytes> r;
    for (int k = 0; k < kParts; ++k) r.part[k] = (typename LaneVector<U, kPartBytes>::Part)part[k];
    return r;
  }

 private:
  template <std::size_t... I>
  static Part SplatPart(T v, std::index_sequence<I...>) {
    return Part{((void)I, v)...};
  }
  template <std::size_t... I>
  static Part FromArray(const T* v, std::index_sequence<I...>) {
    return Part{v[I]...};
  }
};

#define NF_LANE_VECTOR_BINARY(op)                                                                           \
  template <typename T, int B>                                                                              \
  __attribute__((always_inline)) inline LaneVector<T, B> operator op(LaneVector<T, B> a,                    \
                                                                     const LaneVector<T, B>& b) {           \
    for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = a.part[k] op b.part[k];                  \
    return a;                                                                                               \
  }                                                                                                         \
  template <typename T, int B, typename S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>              \
  __attribute__((always_inline)) inline LaneVector<T, B> operator op(LaneVector<T, B> a, S s) {             \
    for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = a.part[k] op static_cast<T>(s);          \
    return a;                                                                                               \
  }                                                                                                         \
  template <typename T, int B, typename S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>              \
  __attribute__((always_inline)) inline LaneVector<T, B> operator op(S s, LaneVector<T, B> a) {             \
    for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = static_cast<T>(s) op a.part[k];          \
    return a;                                                                                               \
  }                                                                                                         \
  template <typename T, int B, typename R>                                                                  \
  __attribute__((always_inline)) inline LaneVector<T, B>& operator op##=(LaneVector<T, B>& a, const R& b) { \
    a = a op b;                                                                                             \
    return a;                                                                                               \
  }
NF_LANE_VECTOR_BINARY(+)
NF_LANE_VECTOR_BINARY(-)
NF_LANE_VECTOR_BINARY(*)
NF_LANE_VECTOR_BINARY(/)
NF_LANE_VECTOR_BINARY(&)
NF_LANE_VECTOR_BINARY(|)
NF_LANE_VECTOR_BINARY(^)
#undef NF_LANE_VECTOR_BINARY

template <typename T, int B>
__attribute__((always_inline)) inline LaneVector<T, B> operator<<(LaneVector<T, B> a, int n) {
  for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = a.part[k] << n;
  return a;
}
template <typename T, int B>
__attribute__((always_inline)) inline LaneVector<T, B> operator>>(LaneVector<T, B> a, int n) {
  for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = a.part[k] >> n;
  return a;
}
template <typename T, int B>
__attribute__((always_inline)) inline LaneVector<T, B> operator-(LaneVector<T, B> a) {
  for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = -a.part[k];
  return a;
}
template <typename T, int B>
__attribute__((always_inline)) inline LaneVector<T, B> operator~(LaneVector<T, B> a) {
  for (int k = 0; k < LaneVector<T, B>::kParts; ++k) a.part[k] = ~a.part[k];
  return a;
}

// Comparisons: -1 (all bits) where true, 0 where false, in int64 lanes.
#define NF_LANE_VECTOR_COMPARE(op)                                                                           \
  template <typename T, int B>                                                                               \
  __attribute__((always_inline)) inline LaneVector<std::int64_t, B> operator op(const LaneVector<T, B>& a,   \
                                                                                const LaneVector<T, B>& b) { \
    LaneVector<std::int64_t, B> r;                                                                           \
    for (int k = 0; k < LaneVector<T, B>::kParts; ++k)                                                       \
      r.part[k] = (typename LaneVector<std::int64_t, B>::Part)(a.part[k] op b.part[k]);                      \
    return r;                                                                                                \
  }                                                                                                          \
  template <typename T, int B, typename S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>               \
  __attribute__((always_inline)) inline LaneVector<std::int64_t, B> operator op(const LaneVector<T, B>& a,   \
                                                                                S s) {                       \
    return a op LaneVector<T, B>::Splat(static_cast<T>(s));                                                  \
  }
NF_LANE_VECTOR_COMPARE(<)
NF_LANE_VECTOR_COMPARE(>)
NF_LANE_VECTOR_COMPARE(<=)
NF_LANE_VECTOR_COMPARE(>=)
NF_LANE_VECTOR_COMPARE(==)
NF_LANE_VECTOR_COMPARE(!=)
#undef NF_LANE_VECTOR_COMPARE

template <typename T, int B>
__attribute__((always_inline)) inline LaneVector<std::int64_t, B> operator!(const LaneVector<T, B>& a) {
  return a == static_cast<T>(0);
}

}  // namespace nf::internal

#endif  // NF_CORE_LANE_VECTOR_H_
