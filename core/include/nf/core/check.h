// Two tiers of checks, as in Drake:
//  - NF_DEMAND(condition): an internal invariant (a bug in nfdrive if it fails). Prints file, line and
//    the condition, then aborts. Never used for user input.
//  - NF_THROW_UNLESS(condition, message): user input that is wrong. Throws nf::InputError carrying a
//    message that names the file, the line or key, the value and what was expected.
// Messages start with "Class::Method(): " where a class is involved.
#ifndef NF_CORE_CHECK_H_
#define NF_CORE_CHECK_H_

#include <sstream>
#include <stdexcept>
#include <string>

namespace nf {

// Bad user input: a file, a config, a command-line value. The CLI prints what() and exits non-zero.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace internal {
[[noreturn]] void DemandFailed(const char* condition, const char* file, int line, const std::string& extra);
}  // namespace internal

}  // namespace nf

#define NF_DEMAND(condition)                                                   \
  do {                                                                         \
    if (!(condition)) ::nf::internal::DemandFailed(#condition, __FILE__, __LINE__, ""); \
  } while (false)

#define NF_DEMAND_MSG(condition, stream_expr)                                  \
  do {                                                                         \
    if (!(condition)) {                                                        \
      std::ostringstream nf_demand_os_;                                        \
      nf_demand_os_ << stream_expr;                                            \
      ::nf::internal::DemandFailed(#condition, __FILE__, __LINE__, nf_demand_os_.str()); \
    }                                                                          \
  } while (false)

// NF_THROW_UNLESS(x > 0, "Partition::Uniform(): n = " << n << ", expected >= 1")
#define NF_THROW_UNLESS(condition, stream_expr)                                \
  do {                                                                         \
    if (!(condition)) {                                                        \
      std::ostringstream nf_throw_os_;                                         \
      nf_throw_os_ << stream_expr;                                             \
      throw ::nf::InputError(nf_throw_os_.str());                              \
    }                                                                          \
  } while (false)

#endif  // NF_CORE_CHECK_H_
