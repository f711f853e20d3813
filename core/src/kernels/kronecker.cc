#include "kernels/kronecker.h"

#include <algorithm>
#include <memory>

#include "fuzzy_system_state.h"

namespace nf::internal {

std::shared_ptr<const KroneckerModel> BuildKroneckerModel(const std::vector<Partition>& inputs,
                                                          const FuzzySystemState& state) {
  const int m = static_cast<int>(inputs.size());
  if (m == 3 && inputs[2].size() <= kLanes) {
    auto km = std::make_unique<KroneckerModel>();
    const int r = state.strides[0], n_b = inputs[1].size(), n_c = inputs[2].size();
    km->n_a = inputs[0].size();
    km->n_b = n_b;
    km->n_c = n_c;
    km->r = r;
    km->width = static_cast<int>(std::bit_ceil(static_cast<unsigned>(n_c)));
    km->group = kLanes / km->width;
    km->blocks = (n_b + km->group - 1) / km->group;
    km->registers = km->n_a <= kMaxKroneckerRows && n_b <= 2 * kLanes;
    for (int j = 0; j < km->blocks && km->registers; ++j) {
      for (int t = 0; t < kLanes; ++t) {
        const int b = j * km->group + t / km->width;
        km->b_set[j][t] = b < n_b ? b : 0;
        if (b < n_b && t % km->width < n_c) km->rule_lanes[j] |= static_cast<std::uint8_t>(1u << t);
      }
    }
    for (int t = 0; t < kLanes; ++t) {
      km->c_set[t] = t % km->width;
      if (t % km->width < n_c) km->c_lanes |= static_cast<std::uint8_t>(1u << t);
    }
    for (int j = 0; j < 3; ++j) {
      km->offset[j] = state.set_offsets[j];
      km->lo[j] = inputs[j].lo;
      km->hi[j] = inputs[j].hi;
    }
    for (int c = 0; c < 4 && km->registers && state.all_gaussian; ++c) {
      const int j = c == 0 ? 0 : (c < 3 ? 1 : 2);
      const int first = c == 2 ? kLanes : 0;  // b's second block: its sets 8-15
      for (int t = 0; t < kLanes; ++t) {
        const int i = first + t;
        const bool set = i < inputs[j].size();
        const int o = state.set_offsets[j] + i;
        km->membership[c * kLanes + t] = set ? state.gaussian_center[o] : 0.0;
        km->membership[(4 + c) * kLanes + t] = set ? state.gaussian_inv_width2[o] : 0.0;
        km->membership[(8 + c) * kLanes + t] = set ? state.gaussian_log2_height[o] : kMinExponent2;
      }
    }
#if defined(__AVX512F__)
    if (km->registers && state.all_gaussian)
      km->evaluate = DispatchShape<EvaluateKernelPointer>(km->group, km->blocks);
#endif
    return km;
  }
  return nullptr;
}

void CopyRows(const KroneckerModel& km, const double* from, double* to, bool to_padded) {
#if defined(__AVX512F__)
  const __mmask8 lanes = static_cast<__mmask8>((1u << km.n_c) - 1);
#endif
  for (int a = 0; a < km.n_a; ++a) {
    for (int b = 0; b < km.n_b; ++b) {
      const std::ptrdiff_t model = static_cast<std::ptrdiff_t>(a) * km.r + b * km.n_c;
      const std::ptrdiff_t padded =
          (static_cast<std::ptrdiff_t>(a) * km.blocks + b / km.group) * kLanes + (b % km.group) * km.width;
      const std::ptrdiff_t source = to_padded ? model : padded, target = to_padded ? padded : model;
#if defined(__AVX512F__)
      _mm512_mask_storeu_pd(to + target, lanes, _mm512_maskz_loadu_pd(lanes, from + source));
#else
      std::copy_n(from + source, km.n_c, to + target);
#endif
    }
  }
}

}  // namespace nf::internal
