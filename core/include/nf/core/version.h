// Build identity, recorded in every run manifest.
#ifndef NF_CORE_VERSION_H_
#define NF_CORE_VERSION_H_

#include <string>

namespace nf {

std::string NfdriveVersion();    // e.g. "0.1.0"
std::string NfdriveGitCommit();  // short hash at configure time, or "unknown"
// Versions of Eigen, Ceres, NLopt, yaml-cpp, ... as "name version" pairs, for manifests.
std::string EigenVersion();

}  // namespace nf

#endif  // NF_CORE_VERSION_H_
