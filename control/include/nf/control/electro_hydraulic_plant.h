// The physical model of the chapter's electro-hydraulic actuator (section 5, Figs. 5-7): a PM motor under a
// PI speed drive turning a fixed-displacement pump, which pressurises the lines of a single-rod piston.
//
// @system
// name: ElectroHydraulicPlant
// input_ports:
// - omega_ref [rpm]  (speed reference to the drive, clamped to ±speed_limit_rpm; zero-order hold)
// output_ports:
// - y [m], v [m/s], omega [rpm], p_load [bar]
// @endsystem
//
// Equations (SI units, ω in rad/s, parameters in nf/control/electro_hydraulic_params.h):
//   speed PI with back-calculation anti-windup:
//     e = ω_ref - ω,  T_u = K_p e + x_i,  T_c = sat(T_u, ±T_max),  dx_i/dt = K_i e + (T_c - T_u)/T_t
//   current loop (first-order lag):        τ_i dT_m/dt = T_c - T_m
//   motor and pump (ω = ω_p):              J dω/dt = T_m - B_m ω - D p / (2π η_hm)
//   load pressure (V per side):            (V / 2β) dp/dt = q_net(ω, p) - q_relief(p) - A(v) v
//   pump net flow [m³/s], per dead_zone_mechanism (nf/control/electro_hydraulic_params.h):
//     load_pressure: q_net = D ω/(2π) - C_L p
//     flow_cutoff:   q_net = D/(2π) (ω - ω_+) above ω_+, D/(2π) (ω - ω_-) below ω_-, -C_L p in between
//   piston:                                m dv/dt = A(p) p - F_g + F_stop(y, v) - F_f(v),  dy/dt = v
//   A(·) = full bore area for positive argument, annulus (rod side) for negative;
//   F_f(v) = sign(v) [F_c + (F_s - F_c) exp(-(v/v_s)²)] + b v (Stribeck);
//   F_stop: spring-damper pushing back when y < 0 or y > stroke.
// Stiction uses a stick-slip scheme: a piston whose speed crosses zero (or falls below stick_velocity)
// while the net applied force |A p - F_g + F_stop| <= F_s is stuck (v = 0 exactly, position frozen) until
// that force exceeds F_s. Integration: classic fixed-step RK4 with step `integration_step`; the stick
// state is updated between steps.
//
// State vector (state_names()): omega [rad/s], pi_integrator [N·m], motor_torque [N·m], p_load [Pa],
// y [m], v [m/s], stuck (1 or 0).
#ifndef NF_CONTROL_ELECTRO_HYDRAULIC_PLANT_H_
#define NF_CONTROL_ELECTRO_HYDRAULIC_PLANT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nf/control/electro_hydraulic_params.h"
#include "nf/control/plant.h"

namespace nf {

class ElectroHydraulicPlant final : public Plant {
 public:
  using Params = ElectroHydraulicParams;
  enum StateIndex { kOmega = 0, kPiIntegrator, kMotorTorque, kPressure, kPosition, kVelocity, kStuck,
                    kNumStates };

  // Throws InputError if !params.IsValid().
  explicit ElectroHydraulicPlant(const ElectroHydraulicParams& params);

  std::string name() const override { return "electro_hydraulic"; }
  std::vector<std::string> state_names() const override;
  // At rest at params.initial_position, zero pressure, stuck.
  Eigen::VectorXd InitialState() const override;
  double integration_step() const override { return params_.integration_step; }
  double stroke() const override { return params_.stroke; }
  void Advance(double omega_ref, double dt, Eigen::VectorXd* state) const override;
  PlantOutputs Outputs(const Eigen::VectorXd& state) const override;

  const ElectroHydraulicParams& params() const { return params_; }

 private:
  struct X {
    double w, xi, tm, p, y, v;
  };
  // Inlined into Step: the four RK4 stages then pass their states in registers, not through memory.
  // kFlowCutoff: dead_zone_mechanism == kFlowCutoff (chosen once per Advance, not per stage).
  template <bool kFlowCutoff>
  [[gnu::always_inline]] X Derivative(const X& x, double w_ref, bool stuck) const;
  [[gnu::always_inline]] double AppliedForce(const X& x) const;  // A(p) p - F_g + F_stop
  // q_net(ω, p) of the flow_cutoff mechanism [m³/s]: the delivered flow, or the open bypass's -C_L p.
  [[gnu::always_inline]] double FlowCutoffNetFlow(double w, double p) const;
  template <bool kFlowCutoff>
  void Step(double w_ref, X* x, bool* stuck) const;

  ElectroHydraulicParams params_;
  double d_rad_;  // displacement per radian [m³/rad]
  double a_cap_, a_ann_, inv_mass_, inv_capacitance_, w_max_;
  double inv_inertia_, inv_tau_i_, inv_t_t_, pump_torque_per_pa_;
  bool flow_cutoff_;                  // dead_zone_mechanism == kFlowCutoff
  double w_cut_lower_, w_cut_upper_;  // flow cut-off edges [rad/s]
};

}  // namespace nf

#endif  // NF_CONTROL_ELECTRO_HYDRAULIC_PLANT_H_
