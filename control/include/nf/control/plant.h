// A simulated plant with explicit state (Drake-style: the Plant object is const, state lives outside).
//
// @system
// name: Plant
// input_ports:
// - omega_ref [rpm]  (motor speed reference, held constant over one control period: zero-order hold)
// output_ports:
// - y [m], v [m/s], omega [rpm], p_load [bar]
// @endsystem
#ifndef NF_CONTROL_PLANT_H_
#define NF_CONTROL_PLANT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace nf {

// True (noise-free) plant outputs.
struct PlantOutputs {
  double y = 0.0;       // piston position [m], 0 .. stroke
  double v = 0.0;       // piston speed [m/s]
  double omega = 0.0;   // motor = pump speed [rpm]
  double p_load = 0.0;  // load pressure difference [bar]
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual std::string name() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  virtual Eigen::VectorXd InitialState() const = 0;
  // Fixed integration step [s]; every Advance dt must be a multiple of it.
  virtual double integration_step() const = 0;
  // Stroke length [m].
  virtual double stroke() const = 0;
  // Integrates `state` over `dt` seconds with the input held at omega_ref [rpm].
  virtual void Advance(double omega_ref, double dt, Eigen::VectorXd* state) const = 0;
  virtual PlantOutputs Outputs(const Eigen::VectorXd& state) const = 0;
};

}  // namespace nf

#endif  // NF_CONTROL_PLANT_H_
