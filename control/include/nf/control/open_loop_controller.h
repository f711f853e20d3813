// Open loop (Fig. 9): the motor-speed reference follows a profile in rpm (any Reference), ignoring the
// sensors.
//
// @system
// name: OpenLoopController
// input_ports:
// - t [s]
// output_ports:
// - omega_ref [rpm] = sat(profile(t), ±saturation_rpm);  omega_p = 0;  omega_comp = omega_ref
// @endsystem
// The profile is a feedforward command, so it is reported as the compensation part.
#ifndef NF_CONTROL_OPEN_LOOP_CONTROLLER_H_
#define NF_CONTROL_OPEN_LOOP_CONTROLLER_H_

#include <string>

#include "nf/control/controller.h"
#include "nf/control/reference.h"

namespace nf {

class OpenLoopController final : public Controller {
 public:
  // `saturation_rpm` > 0.
  OpenLoopController(Reference profile, double saturation_rpm = 3000.0);
  std::string name() const override { return "open_loop"; }
  void Reset() override {}
  ControllerOutput Step(const ControllerInput& input) override;

 private:
  Reference profile_;
  double saturation_rpm_;
};

}  // namespace nf

#endif  // NF_CONTROL_OPEN_LOOP_CONTROLLER_H_
