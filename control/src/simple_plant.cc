#include "nf/control/simple_plant.h"

#include <algorithm>
#include <cmath>

#include "nf/core/check.h"
#include "nf/core/options.h"

namespace nf {
namespace {
[[noreturn, gnu::noinline, gnu::cold]] void FailNotAMultiple(double dt, double h) {
  NF_DEMAND_MSG(false, "SimplePlant::Advance(): dt = " << dt << " is not a multiple of h = " << h);
}
}  // namespace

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

void SimplePlant::Advance(double omega_ref, double dt, Eigen::VectorXd* state) const {
  NF_DEMAND(state != nullptr && state->size() == kNumStates);
  const SimplePlantParams& q = params_;
  const double h = q.integration_step;
  // One step per call is the usual case (the default step equals the default sampling period).
  long steps = 1;
  if (dt != h) {
    steps = std::lround(dt / h);
    if (!(steps >= 0 && std::abs(steps * h - dt) <= 1e-9 * std::max(dt, h))) FailNotAMultiple(dt, h);
  }
  const double w_ref = std::clamp(omega_ref, -q.speed_limit_rpm, q.speed_limit_rpm);
  const double half_play = 0.5 * q.backlash_width_rpm;
  double* s = state->data();
  double w = s[kOmega], b = s[kBacklash], v = s[kVelocity], y = s[kPosition];
  for (long i = 0; i < steps; ++i) {
    w = w_ref + (w - w_ref) * motor_decay_;
    b = std::clamp(b, w - half_play, w + half_play);
    double v_target = 0.0;
    if (b > q.dead_zone_upper_rpm) {
      v_target = q.gain_positive * (b - q.dead_zone_upper_rpm);
    } else if (b < q.dead_zone_lower_rpm) {
      v_target = q.gain_negative * (b - q.dead_zone_lower_rpm);
    }
    const double v_new = v_target + (v - v_target) * velocity_decay_;
    y += 0.5 * (v + v_new) * h;
    v = v_new;
    if (y <= 0.0) {
      y = 0.0;
      v = std::max(v, 0.0);
    } else if (y >= q.stroke) {
      y = q.stroke;
      v = std::min(v, 0.0);
    }
  }
  s[kOmega] = w;
  s[kBacklash] = b;
  s[kVelocity] = v;
  s[kPosition] = y;
}

PlantOutputs SimplePlant::Outputs(const Eigen::VectorXd& state) const {
  NF_DEMAND(state.size() == kNumStates);
  PlantOutputs out;
  out.y = state[kPosition];
  out.v = state[kVelocity];
  out.omega = state[kOmega];
  out.p_load = 0.0;
  return out;
}

}  // namespace nf
