#include "nf/core/check.h"

#include <cstdio>
#include <cstdlib>

namespace nf::internal {

void DemandFailed(const char* condition, const char* file, int line, const std::string& extra) {
  std::fprintf(stderr, "nfdrive: internal error: %s:%d: NF_DEMAND(%s) failed%s%s\n", file, line, condition,
               extra.empty() ? "" : ": ", extra.c_str());
  std::abort();
}

}  // namespace nf::internal
