#include "nf/control/simple_plant.h"

#include <cmath>

#include "nf/core/check.h"

namespace nf {
void SimplePlant::FailNotAMultiple(double dt, double h) {
  NF_DEMAND_MSG(false, "SimplePlant::Advance(): dt = " << dt << " is not a multiple of h = " << h);
}

SimplePlant::SimplePlant(const SimplePlantParams& params) : params_(params) {
  std::string error;
  NF_THROW_UNLESS(params_.IsValid(&error), "SimplePlant: invalid parameters: " << error);
  motor_decay_ = std::exp(-params_.integration_step / params_.motor_time_constant);
  velocity_decay_ = std::exp(-params_.integration_step / params_.velocity_time_constant);
}

std::vector<std::string> SimplePlant::state_names() const { return {"omega", "backlash", "v", "y"}; }

Eigen::VectorXd SimplePlant::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumStates);
  x[kPosition] = params_.initial_position;
  return x;
}

}  // namespace nf
