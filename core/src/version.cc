#include "nf/core/version.h"

#include <Eigen/Core>

#include "nf_git_commit.h"  // generated at build time (cmake/GitCommit.cmake)

namespace nf {

std::string NfdriveVersion() { return NFDRIVE_VERSION; }
std::string NfdriveGitCommit() { return NFDRIVE_GIT_COMMIT; }
std::string EigenVersion() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
}

}  // namespace nf
