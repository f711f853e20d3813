#include "nf/control/proportional_controller.h"

#include "nf/core/check.h"

namespace nf {

ProportionalController::ProportionalController(const ProportionalControllerConfig& config) : config_(config) {
  std::string error;
  NF_THROW_UNLESS(config_.IsValid(&error), "ProportionalController: invalid config: " << error);
}

}  // namespace nf
