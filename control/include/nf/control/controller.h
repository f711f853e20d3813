// A discrete-time controller sampled at a fixed period (the chapter's PC with A/D and D/A).
//
// @system
// name: Controller
// input_ports:
// - t [s], y_ref [m], y [m] (sensor), v [m/s] (sensor), omega [rpm] (sensor)
// output_ports:
// - omega_ref [rpm] = omega_p + omega_comp
// @endsystem
#ifndef NF_CONTROL_CONTROLLER_H_
#define NF_CONTROL_CONTROLLER_H_

#include <string>

namespace nf {

// What the controller sees: sensor values only.
struct ControllerInput {
  double t = 0.0;
  double y_ref = 0.0;
  double y = 0.0;
  double v = 0.0;
  double omega = 0.0;
};

struct ControllerOutput {
  double omega_ref = 0.0;   // the command [rpm], after saturation
  double omega_p = 0.0;     // proportional part (0 where absent)
  double omega_comp = 0.0;  // compensation (feedforward) part (0 where absent)
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // Back to the initial state (for a learning controller: the initial model).
  virtual void Reset() = 0;
  // One sampling period. Called at t = 0, T, 2T, ...
  virtual ControllerOutput Step(const ControllerInput& input) = 0;
};

}  // namespace nf

#endif  // NF_CONTROL_CONTROLLER_H_
