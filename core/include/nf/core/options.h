// One-line validation rules for Options structs, as in Ceres' solver.cc.
//
//   bool MyLearner::Options::IsValid(std::string* error) const {
//     NF_OPTION_GT(learning_rate, 0.0);
//     NF_OPTION_GE(max_epochs, 1);
//     NF_OPTION_LE_OPTION(min_width, max_width);
//     NF_OPTION_CHECK(!name.empty(), "name must not be empty");
//     return true;
//   }
//
// On failure each rule writes "<field> = <value>, expected <op> <bound>" into *error and returns false.
// The macros must be used inside a member function of the Options struct returning bool and taking
// `std::string* error`.
#ifndef NF_CORE_OPTIONS_H_
#define NF_CORE_OPTIONS_H_

#include <sstream>
#include <string>

#define NF_OPTION_OP_(field, op, bound, bound_text)                            \
  do {                                                                         \
    if (!(field op bound)) {                                                   \
      std::ostringstream nf_opt_os_;                                           \
      nf_opt_os_.precision(17);                                                \
      nf_opt_os_ << #field << " = " << field << ", expected " #op " " << bound_text; \
      if (error != nullptr) *error = nf_opt_os_.str();                         \
      return false;                                                            \
    }                                                                          \
  } while (false)

#define NF_OPTION_GT(field, bound) NF_OPTION_OP_(field, >, bound, (bound))
#define NF_OPTION_GE(field, bound) NF_OPTION_OP_(field, >=, bound, (bound))
#define NF_OPTION_LT(field, bound) NF_OPTION_OP_(field, <, bound, (bound))
#define NF_OPTION_LE(field, bound) NF_OPTION_OP_(field, <=, bound, (bound))
#define NF_OPTION_LT_OPTION(field, other) NF_OPTION_OP_(field, <, other, #other " = " << (other))
#define NF_OPTION_LE_OPTION(field, other) NF_OPTION_OP_(field, <=, other, #other " = " << (other))
#define NF_OPTION_CHECK(condition, message)                                    \
  do {                                                                         \
    if (!(condition)) {                                                        \
      if (error != nullptr) *error = (message);                                \
      return false;                                                            \
    }                                                                          \
  } while (false)

#endif  // NF_CORE_OPTIONS_H_
