// A fast, simple stand-in for the electro-hydraulic actuator: the static characteristic of Fig. 8 written
// as a block diagram, without any physics behind it. Used by fast tests and to show how much the
// physical model (ElectroHydraulicPlant) matters.
//
// @system
// name: SimplePlant
// input_ports:
// - omega_ref [rpm]  (clamped to ±speed_limit_rpm; zero-order hold)
// output_ports:
// - y [m], v [m/s], omega [rpm], p_load [bar] (always 0: no hydraulics here)
// @endsystem
//
// Blocks, in order:
//   motor:      τ_m dω/dt = sat(ω_ref) - ω                         (first-order lag, exact discretisation)
//   backlash:   ω_b = clamp(ω_b, ω - w/2, ω + w/2)                  (play operator: the hysteresis)
//   dead zone:  v* = g_+ (ω_b - ω_+) if ω_b > ω_+;  g_- (ω_b - ω_-) if ω_b < ω_-;  0 otherwise
//   piston:     τ_v dv/dt = v* - v,  dy/dt = v,  y clamped to [0, stroke] (v = 0 against a limit)
// With backlash the rising branch starts moving at ω_+ + w/2 and the falling branch stops at ω_+ - w/2.
//
// State vector: omega [rpm], backlash [rpm], v [m/s], y [m].
#ifndef NF_CONTROL_SIMPLE_PLANT_H_
#define NF_CONTROL_SIMPLE_PLANT_H_

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nf/control/plant.h"
#include "nf/core/check.h"
#include "nf/core/option_archive.h"

namespace nf {

struct SimplePlantParams {
  // Motor-speed lag τ_m [s], > 0 (the closed speed loop of the drive).
  double motor_time_constant = 0.01;
  // Speed limit [rpm], > 0.
  double speed_limit_rpm = 3000.0;
  // Centres of the dead-zone edges [rpm]: lower < 0 < upper. Defaults: the centres of the
  // ElectroHydraulicPlant's edges, midway between its breakaway and stopping speeds.
  double dead_zone_lower_rpm = -640.0;
  double dead_zone_upper_rpm = 850.0;
  // Backlash (play) width [rpm], >= 0: the hysteresis of the edges.
  double backlash_width_rpm = 120.0;
  // Slopes outside the dead zone [(m/s)/rpm], > 0: 0.2 m/s at +3000 rpm, 0.23 m/s at -3000 rpm.
  double gain_positive = 9.3e-5;
  double gain_negative = 9.8e-5;
  // Piston-speed lag τ_v [s], > 0 (the hydraulic dynamics lumped into one lag).
  double velocity_time_constant = 0.005;
  // Stroke [m], > 0, and initial position [m], in [0, stroke].
  double stroke = 0.20;
  double initial_position = 0.10;
  // Integration step [s], > 0 (the lags are discretised exactly, so the step only sets the time grid).
  double integration_step = 1e-3;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Field("motor_time_constant", &motor_time_constant).Unit("s").Greater(0).Doc("motor speed lag"));
    a->Visit(Field("speed_limit_rpm", &speed_limit_rpm).Unit("rpm").Greater(0).Doc("speed reference clamp"));
    a->Visit(
        Field("dead_zone_lower_rpm", &dead_zone_lower_rpm).Unit("rpm").Less(0).Doc("lower dead-zone edge"));
    a->Visit(Field("dead_zone_upper_rpm", &dead_zone_upper_rpm)
                 .Unit("rpm")
                 .Greater(0)
                 .Doc("upper dead-zone edge"));
    a->Visit(Field("backlash_width_rpm", &backlash_width_rpm)
                 .Unit("rpm")
                 .AtLeast(0)
                 .Doc("width of the backlash (hysteresis) at the dead-zone edges"));
    a->Visit(
        Field("gain_positive", &gain_positive).Unit("(m/s)/rpm").Greater(0).Doc("slope above the dead zone"));
    a->Visit(
        Field("gain_negative", &gain_negative).Unit("(m/s)/rpm").Greater(0).Doc("slope below the dead zone"));
    a->Visit(Field("velocity_time_constant", &velocity_time_constant)
                 .Unit("s")
                 .Greater(0)
                 .Doc("piston speed lag"));
    a->Visit(Field("stroke", &stroke).Unit("m").Greater(0).Doc("stroke: end stops at 0 and stroke"));
    a->Visit(Field("initial_position", &initial_position)
                 .Unit("m")
                 .AtLeast(0)
                 .AtMostOption("stroke", stroke)
                 .Doc("initial piston position"));
    a->Visit(Field("integration_step", &integration_step).Unit("s").Greater(0).Doc("fixed integration step"));
  }
  bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
};

class SimplePlant final : public Plant {
 public:
  using Params = SimplePlantParams;
  enum StateIndex { kOmega = 0, kBacklash, kVelocity, kPosition, kNumStates };

  // Throws InputError if !params.IsValid().
  explicit SimplePlant(const SimplePlantParams& params);

  std::string name() const override { return "simple"; }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd InitialState() const override;
  double integration_step() const override { return params_.integration_step; }
  double stroke() const override { return params_.stroke; }
  // Both inline (below): the closed loop calls them through this final class without a virtual call.
  void Advance(double omega_ref, double dt, Eigen::VectorXd* state) const override;
  PlantOutputs Outputs(const Eigen::VectorXd& state) const override;

  const SimplePlantParams& params() const { return params_; }

 private:
  [[noreturn, gnu::noinline, gnu::cold]] static void FailNotAMultiple(double dt, double h);

  SimplePlantParams params_;
  double motor_decay_, velocity_decay_;  // exp(-h/τ)
};

inline void SimplePlant::Advance(double omega_ref, double dt, Eigen::VectorXd* state) const {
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

inline PlantOutputs SimplePlant::Outputs(const Eigen::VectorXd& state) const {
  NF_DEMAND(state.size() == kNumStates);
  PlantOutputs out;
  out.y = state[kPosition];
  out.v = state[kVelocity];
  out.omega = state[kOmega];
  out.p_load = 0.0;
  return out;
}

}  // namespace nf

#endif  // NF_CONTROL_SIMPLE_PLANT_H_
