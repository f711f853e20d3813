// The t-norm that implements "and" in a rule's antecedent, eq. (3).
#ifndef NF_CORE_T_NORM_H_
#define NF_CORE_T_NORM_H_

#include <string_view>

namespace nf {

enum class TNorm {
  kProduct,            // u v (the chapter's choice)
  kMinimum,            // min(u, v)
  kBoundedDifference,  // max(0, u + v - 1) ("bounded sum" in section 2.2; Lukasiewicz t-norm)
};

// "product" / "minimum" / "bounded_difference".
const char* TNormToString(TNorm t_norm);
bool StringToTNorm(std::string_view name, TNorm* t_norm);

inline double ApplyTNorm(TNorm t_norm, double u, double v) {
  switch (t_norm) {
    case TNorm::kProduct: return u * v;
    case TNorm::kMinimum: return u < v ? u : v;
    case TNorm::kBoundedDifference: return u + v - 1.0 > 0.0 ? u + v - 1.0 : 0.0;
  }
  return 0.0;
}

}  // namespace nf

#endif  // NF_CORE_T_NORM_H_
