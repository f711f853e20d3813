// The coarse position controller of the rig (Fig. 5, exterior loop): the speed reference is proportional
// to the position error, saturated at the drive's speed limit.
//
// @system
// name: ProportionalController
// input_ports:
// - y_ref [m], y [m] (sensor)
// output_ports:
// - omega_ref [rpm] = sat(K (y_ref - y), ±saturation_rpm);  omega_p = the same; omega_comp = 0
// @endsystem
#ifndef NF_CONTROL_PROPORTIONAL_CONTROLLER_H_
#define NF_CONTROL_PROPORTIONAL_CONTROLLER_H_

#include <algorithm>
#include <string>

#include "nf/control/controller.h"
#include "nf/core/option_archive.h"

namespace nf {

struct ProportionalControllerConfig {
  // Position gain K [rpm/m], > 0. 7.0e4 rpm/m gives a closed-loop bandwidth near 1 Hz on the rig.
  double gain = 7.0e4;
  // Saturation of the speed reference [rpm], > 0 (the motor's ±3000 rpm).
  double saturation_rpm = 3000.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Field("gain", &gain).Unit("rpm/m").Greater(0).Doc("position gain K"));
    a->Visit(
        Field("saturation_rpm", &saturation_rpm).Unit("rpm").Greater(0).Doc("speed reference saturation"));
  }
  bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
};

class ProportionalController final : public Controller {
 public:
  // Throws InputError if !config.IsValid().
  explicit ProportionalController(const ProportionalControllerConfig& config);
  std::string name() const override { return "proportional"; }
  void Reset() override {}
  ControllerOutput Step(const ControllerInput& input) override {
    ControllerOutput out;
    out.omega_ref =
        std::clamp(config_.gain * (input.y_ref - input.y), -config_.saturation_rpm, config_.saturation_rpm);
    out.omega_p = out.omega_ref;
    out.omega_comp = 0.0;
    return out;
  }

 private:
  ProportionalControllerConfig config_;
};

}  // namespace nf

#endif  // NF_CONTROL_PROPORTIONAL_CONTROLLER_H_
