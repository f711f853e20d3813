#include "nf/control/simple_plant.h"

#include <cmath>

#include "nf/core/check.h"
#include "nf/core/options.h"

namespace nf {
void SimplePlant::FailNotAMultiple(double dt, double h) {
  NF_DEMAND_MSG(false, "SimplePlant::Advance(): dt = " << dt << " is not a multiple of h = " << h);
}

bool SimplePlantParams::IsValid(std::string* error) const {
  NF_OPTION_GT(motor_time_constant, 0.0);
  NF_OPTION_GT(speed_limit_rpm, 0.0);
  NF_OPTION_LT(dead_zone_lower_rpm, 0.0);
  NF_OPTION_GT(dead_zone_upper_rpm, 0.0);
  NF_OPTION_GE(backlash_width_rpm, 0.0);
  NF_OPTION_GT(gain_positive, 0.0);
  NF_OPTION_GT(gain_negative, 0.0);
  NF_OPTION_GT(velocity_time_constant, 0.0);
  NF_OPTION_GT(stroke, 0.0);
  NF_OPTION_GE(initial_position, 0.0);
  NF_OPTION_LE_OPTION(initial_position, stroke);
  NF_OPTION_GT(integration_step, 0.0);
  return true;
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
