#include "nf/control/electro_hydraulic_plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nf/core/check.h"

namespace nf {
namespace {
constexpr double kRpmToRadS = 2.0 * std::numbers::pi / 60.0;
}  // namespace

ElectroHydraulicPlant::ElectroHydraulicPlant(const ElectroHydraulicParams& params) : params_(params) {
  std::string error;
  NF_THROW_UNLESS(params_.IsValid(&error), "ElectroHydraulicPlant: invalid parameters: " << error);
  d_rad_ = params_.pump_displacement / (2.0 * std::numbers::pi);
  a_cap_ = params_.cap_area();
  a_ann_ = params_.annulus_area();
  inv_mass_ = 1.0 / params_.moving_mass();
  inv_inertia_ = 1.0 / params_.motor_inertia;
  inv_tau_i_ = 1.0 / params_.current_loop_time_constant;
  inv_t_t_ = 1.0 / params_.anti_windup_time_constant;
  pump_torque_per_pa_ = d_rad_ / params_.pump_efficiency_hm;
  inv_capacitance_ = 2.0 * params_.bulk_modulus / params_.line_volume;
  w_max_ = params_.speed_limit_rpm * kRpmToRadS;
  flow_cutoff_ = params_.dead_zone_mechanism == DeadZoneMechanism::kFlowCutoff;
  w_cut_lower_ = params_.flow_cutoff_lower_rpm * kRpmToRadS;
  w_cut_upper_ = params_.flow_cutoff_upper_rpm * kRpmToRadS;
}

inline double ElectroHydraulicPlant::FlowCutoffNetFlow(double w, double p) const {
  if (w > w_cut_upper_) return d_rad_ * (w - w_cut_upper_);
  if (w < w_cut_lower_) return d_rad_ * (w - w_cut_lower_);
  return -params_.leakage_coefficient * p;  // bypass open: no delivery, the lines relax
}

std::vector<std::string> ElectroHydraulicPlant::state_names() const {
  return {"omega", "pi_integrator", "motor_torque", "p_load", "y", "v", "stuck"};
}

Eigen::VectorXd ElectroHydraulicPlant::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumStates);
  x[kPosition] = params_.initial_position;
  x[kStuck] = 1.0;
  return x;
}

inline double ElectroHydraulicPlant::AppliedForce(const X& x) const {
  const ElectroHydraulicParams& q = params_;
  double f = (x.p >= 0.0 ? a_cap_ : a_ann_) * x.p - q.gravity_load;
  if (x.y < 0.0) {
    f += std::max(0.0, -q.end_stop_stiffness * x.y - q.end_stop_damping * x.v);
  } else if (x.y > q.stroke) {
    f += std::min(0.0, -q.end_stop_stiffness * (x.y - q.stroke) - q.end_stop_damping * x.v);
  }
  return f;
}

template <bool kFlowCutoff>
inline ElectroHydraulicPlant::X ElectroHydraulicPlant::Derivative(const X& x, double w_ref,
                                                                  bool stuck) const {
  const ElectroHydraulicParams& q = params_;
  X d;
  const double e = w_ref - x.w;
  const double t_unsat = q.speed_kp * e + x.xi;
  const double t_cmd = std::clamp(t_unsat, -q.torque_limit, q.torque_limit);
  d.xi = q.speed_ki * e + (t_cmd - t_unsat) * inv_t_t_;
  d.tm = (t_cmd - x.tm) * inv_tau_i_;
  d.w = (x.tm - q.motor_viscous_friction * x.w - pump_torque_per_pa_ * x.p) * inv_inertia_;
  double q_relief = 0.0;
  const double excess = std::abs(x.p) - q.relief_pressure;
  if (excess > 0.0) q_relief = std::copysign(q.relief_conductance * excess, x.p);
  const double v = stuck ? 0.0 : x.v;
  const double q_piston = (v >= 0.0 ? a_cap_ : a_ann_) * v;
  if constexpr (kFlowCutoff) {
    d.p = (FlowCutoffNetFlow(x.w, x.p) - q_relief - q_piston) * inv_capacitance_;
  } else {  // load_pressure: the pump's flow less the leakage
    d.p = (d_rad_ * x.w - q.leakage_coefficient * x.p - q_relief - q_piston) * inv_capacitance_;
  }
  if (stuck) {
    d.y = 0.0;
    d.v = 0.0;
    return d;
  }
  const double f_applied = AppliedForce(x);
  double friction;
  if (v == 0.0) {
    friction = std::clamp(f_applied, -q.static_friction, q.static_friction);
  } else {
    const double r = v / q.stribeck_velocity;
    const double r2 = r * r;
    const double stribeck = r2 < 40.0 ? (q.static_friction - q.coulomb_friction) * std::exp(-r2) : 0.0;
    friction = std::copysign(q.coulomb_friction + stribeck, v) + q.viscous_friction * v;
  }
  d.y = v;
  d.v = (f_applied - friction) * inv_mass_;
  return d;
}

template <bool kFlowCutoff>
void ElectroHydraulicPlant::Step(double w_ref, X* x, bool* stuck) const {
  if (*stuck && std::abs(AppliedForce(*x)) > params_.static_friction) *stuck = false;
  const double h = params_.integration_step;
  const double v_old = x->v;
  auto add = [](const X& a, const X& k, double s) {
    return X{a.w + s * k.w, a.xi + s * k.xi, a.tm + s * k.tm, a.p + s * k.p, a.y + s * k.y, a.v + s * k.v};
  };
  X k1 = Derivative<kFlowCutoff>(*x, w_ref, *stuck);
  // Stick-slip: if the speed would reach zero within this step (explicit-Euler prediction) and the applied
  // force cannot overcome stiction, the piston sticks now. Without this, RK4 stages on both sides of
  // v = 0 see opposite friction signs and the speed chatters around zero instead of stopping.
  if (!*stuck && v_old != 0.0 && v_old * (v_old + h * k1.v) <= 0.0 &&
      std::abs(AppliedForce(*x)) <= params_.static_friction) {
    *stuck = true;
    x->v = 0.0;
    k1 = Derivative<kFlowCutoff>(*x, w_ref, true);
  }
  const X k2 = Derivative<kFlowCutoff>(add(*x, k1, 0.5 * h), w_ref, *stuck);
  const X k3 = Derivative<kFlowCutoff>(add(*x, k2, 0.5 * h), w_ref, *stuck);
  const X k4 = Derivative<kFlowCutoff>(add(*x, k3, h), w_ref, *stuck);
  const double s = h / 6.0;
  x->w += s * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
  x->xi += s * (k1.xi + 2.0 * k2.xi + 2.0 * k3.xi + k4.xi);
  x->tm += s * (k1.tm + 2.0 * k2.tm + 2.0 * k3.tm + k4.tm);
  x->p += s * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
  if (*stuck) return;
  x->y += s * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y);
  x->v += s * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
  // Stick-slip: a piston reaching zero speed is held by stiction while the applied force stays below F_s.
  const bool crossed = v_old != 0.0 && (x->v * v_old <= 0.0 || std::abs(x->v) < params_.stick_velocity);
  if (crossed && std::abs(AppliedForce(*x)) <= params_.static_friction) {
    x->v = 0.0;
    *stuck = true;
  }
}

void ElectroHydraulicPlant::Advance(double omega_ref, double dt, Eigen::VectorXd* state) const {
  NF_DEMAND(state != nullptr && state->size() == kNumStates);
  const double h = params_.integration_step;
  const long steps = std::lround(dt / h);
  NF_DEMAND_MSG(std::abs(steps * h - dt) <= 1e-9 * std::max(dt, h),
                "ElectroHydraulicPlant::Advance(): dt = " << dt << " is not a multiple of h = " << h);
  const double w_ref = std::clamp(omega_ref * kRpmToRadS, -w_max_, w_max_);
  Eigen::VectorXd& s = *state;
  X x{s[kOmega], s[kPiIntegrator], s[kMotorTorque], s[kPressure], s[kPosition], s[kVelocity]};
  bool stuck = s[kStuck] != 0.0;
  if (flow_cutoff_) {
    for (long i = 0; i < steps; ++i) Step<true>(w_ref, &x, &stuck);
  } else {
    for (long i = 0; i < steps; ++i) Step<false>(w_ref, &x, &stuck);
  }
  s[kOmega] = x.w;
  s[kPiIntegrator] = x.xi;
  s[kMotorTorque] = x.tm;
  s[kPressure] = x.p;
  s[kPosition] = x.y;
  s[kVelocity] = stuck ? 0.0 : x.v;
  s[kStuck] = stuck ? 1.0 : 0.0;
}

PlantOutputs ElectroHydraulicPlant::Outputs(const Eigen::VectorXd& state) const {
  NF_DEMAND(state.size() == kNumStates);
  PlantOutputs out;
  out.y = state[kPosition];
  out.v = state[kStuck] != 0.0 ? 0.0 : state[kVelocity];
  out.omega = state[kOmega] / kRpmToRadS;
  out.p_load = state[kPressure] * 1e-5;
  return out;
}

}  // namespace nf
