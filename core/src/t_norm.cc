#include "nf/core/t_norm.h"

namespace nf {

const char* TNormToString(TNorm t_norm) {
  switch (t_norm) {
    case TNorm::kProduct: return "product";
    case TNorm::kMinimum: return "minimum";
    case TNorm::kBoundedDifference: return "bounded_difference";
  }
  return "unknown";
}

bool StringToTNorm(std::string_view name, TNorm* t_norm) {
  if (name == "product") {
    *t_norm = TNorm::kProduct;
  } else if (name == "minimum") {
    *t_norm = TNorm::kMinimum;
  } else if (name == "bounded_difference") {
    *t_norm = TNorm::kBoundedDifference;
  } else {
    return false;
  }
  return true;
}

}  // namespace nf
