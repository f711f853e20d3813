// RuleBaseModel's derived data: its sets in one flat list (input by input) with what evaluation needs
// of each, and each rule's sets as indices into that list.
#ifndef NF_CORE_SRC_RULE_BASE_MODEL_STATE_H_
#define NF_CORE_SRC_RULE_BASE_MODEL_STATE_H_

#include <vector>

#include "nf/core/membership_function.h"
#include "nf/core/rule_base_model.h"

namespace nf {

// Output's vector kernel for a model: eq. (5) at the point x (num_inputs values, not yet clamped) from
// the padded consequents into *y; false where it does not apply to the point (then Output takes its
// general path).
using OutputKernel = bool (*)(const RuleBaseModel::Derived& d, const double* padded_theta, const double* x,
                              double* y);

struct RuleBaseModel::Derived {
  int num_inputs = 0;
  int num_rules = 0;
  int num_sets = 0;
  int consequents_per_rule = 1;
  bool product = true;
  // Every set Gaussian and the product t-norm: the firing strengths are computed in the log domain as
  // exp(sum_j log mu_j - max), one exp per rule.
  bool gaussian_product = false;
  std::vector<int> set_offset;  // input j's sets are flat indices [set_offset[j], set_offset[j + 1])
  std::vector<int> set_input;   // the input of flat set k
  // Rule l's set of input j: flat index rule_flat[l * m + j]; num_sets (the unit set, membership 1, log
  // membership 0, no parameters) where the rule does not care about input j (RuleBaseModel::kDontCare).
  // Per-set scratch arrays hold num_sets + 1 entries, the last the unit set's.
  std::vector<int> rule_flat;
  bool has_dont_care = false;
  std::vector<MembershipFunction> sets;
  // Gaussian sets: 1 / width and log(height) (eq. 1 in the log domain).
  std::vector<double> inv_width, log_height;
  // Bells whose slope is an integer 1 .. 8: that integer (|z|^(2 s) by multiplication); 0 otherwise.
  std::vector<int> bell_integer_slope;
  // First value of flat set k in the kShapes block, and the block's size.
  std::vector<int> shape_offset;
  int num_shape_parameters = 0;
  std::vector<double> lo, hi;  // per input
  // Rules padded to whole vector lanes (internal::Padded(num_rules)).
  int padded_rules = 0;
  // gaussian_product: the centre, base-2 scale and log2 height (eq. 1 in base 2,
  // kernels/gaussian_membership.h) of the set of input j in rule l at j * padded_rules + l (padding:
  // centre 0, scale 0, log2 height 0, but kMinExponent2 for input 0 so that the padding rules'
  // strengths are 0).
  std::vector<double> rule_center, rule_scale2, rule_log2_height;
  // gaussian_product: per padded rule, sum_j log2 of its sets' heights (kMinExponent2 in the padding),
  // the offset of Output's one-pass exponent t_l = offset_l - sum_j (s (x_j - b))^2.
  std::vector<double> rule_log2_offset;
  // Every set a bell with an integer slope (bell_integer_slope > 0) and the product t-norm: Output
  // computes the memberships of 8 sets per vector operation from these, per flat set padded to whole
  // lanes (padding: centre 0, 1 / width 0, height 0, slope 1, input 0, so membership 0).
  bool bell_product = false;
  int max_bell_slope = 0;
  bool uniform_bell_slope = false;  // every bell's slope is max_bell_slope
  int bell_lanes = 0;               // the lanes below: the sets and the unit set, padded
  std::vector<double> lane_center, lane_inv_width, lane_height, lane_slope;
  std::vector<int> lane_input;
  // bell_product with at most 16 sets: the flat set of input j in rule l at j * padded_rules + l (0 in
  // the padding), the lane index of the rule's membership among the (at most) two membership vectors.
  std::vector<long long> rule_lane;
  // Per input, padded to 8 lanes (lo 0, hi 0 beyond the last input): the universes for a vector clamp.
  double lo_lanes[8] = {}, hi_lanes[8] = {};
  // Output's kernel for this model (SelectOutputKernel), or null.
  OutputKernel output_kernel = nullptr;
};

// The vector kernel of Output for the model d describes (every field above but output_kernel set), or
// null where none applies: at most 8 inputs, product t-norm, and every set Gaussian or every set a bell
// with an integer slope 1 .. 8.
OutputKernel SelectOutputKernel(const RuleBaseModel::Derived& d);

}  // namespace nf

#endif  // NF_CORE_SRC_RULE_BASE_MODEL_STATE_H_
