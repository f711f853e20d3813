#include "nf/control/open_loop_controller.h"

#include <algorithm>
#include <utility>

#include "nf/core/check.h"

namespace nf {

OpenLoopController::OpenLoopController(Reference profile, double saturation_rpm)
    : profile_(std::move(profile)), saturation_rpm_(saturation_rpm) {
  NF_THROW_UNLESS(saturation_rpm_ > 0.0, "OpenLoopController: saturation_rpm = " << saturation_rpm_ << ", expected > 0");
}

ControllerOutput OpenLoopController::Step(const ControllerInput& input) {
  ControllerOutput out;
  out.omega_ref = std::clamp(profile_.Value(input.t), -saturation_rpm_, saturation_rpm_);
  out.omega_p = 0.0;
  out.omega_comp = out.omega_ref;
  return out;
}

}  // namespace nf
