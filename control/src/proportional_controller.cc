#include "nf/control/proportional_controller.h"

#include "nf/core/check.h"
#include "nf/core/options.h"

namespace nf {

bool ProportionalControllerConfig::IsValid(std::string* error) const {
  NF_OPTION_GT(gain, 0.0);
  NF_OPTION_GT(saturation_rpm, 0.0);
  return true;
}

ProportionalController::ProportionalController(const ProportionalControllerConfig& config) : config_(config) {
  std::string error;
  NF_THROW_UNLESS(config_.IsValid(&error), "ProportionalController: invalid config: " << error);
}

}  // namespace nf
