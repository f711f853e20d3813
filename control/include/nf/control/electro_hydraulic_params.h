// Every physical parameter of the simulated electro-hydraulic actuator (chapter section 5, Figs. 5-7), in
// one place, with its unit and the reason for its value.
//
// The chapter reports what the rig does, not what it is made of (except the motor: 220 V / 1.2 N·m /
// ±3000 rpm, and the circuit pressure of 40 bar). The values below are a starting set that reproduces
// the reported behaviour: no piston motion at -700 rpm and +900 rpm, motion at -750 rpm and +950 rpm
// (the asymmetric dead zone of Fig. 8), about +0.20 m/s and -0.23 m/s at ±3000 rpm, hysteresis at the
// dead-zone edges, drift to one end of the stroke in open loop (Fig. 9) and a closed-loop bandwidth near
// 1 Hz with the position gain 7.0e4 rpm/m. None of these numbers is written into the model: they emerge
// from leakage, breakaway friction and the gravity load, and the tests measure them (see
// tests/control/electro_hydraulic_plant_test.cc).
//
// Why a dead zone emerges. With the piston stuck, the pump flow D·ω only feeds the leakage C_L·p, so the
// load pressure settles at p = D·ω / C_L. The piston breaks away once p·A beats the static friction
// plus (extending) or minus (retracting) the gravity load:
//   ω_+ = C_L (F_s + F_g) / (A_cap · D),   ω_- = -C_L (F_s - F_g) / (A_ann · D)
// i.e. about +907 rpm and -706 rpm with the values below. Once moving, friction falls to the Coulomb
// level, so the piston stops only at a smaller |ω| (about +790 / -577 rpm): the hysteresis. Above the
// dead zone v ≈ (D·ω - C_L·p(v)) / A, with a different area per direction: the per-direction slopes.
//
// What the chapter gives: the torque limit, the speed limit, the 40 bar circuit pressure and the 0.20 m
// stroke. Modelling choices the chapter leaves open:
//   - the Stribeck curve's shape, F_c + (F_s - F_c) exp(-(v/v_s)²) (Gaussian);
//   - the load pressure is one state p = p_A - p_B over the two line volumes (V/2β per side in series),
//     not two chamber pressures: the pump is a closed circuit and the rod-side area difference enters only
//     through A(v) (bore extending, annulus retracting);
//   - the gravity load is a constant force opposing extension, with or without the inertial load.
// The tests and the fig08 / fig09 / fig10 configs check the emergent dead zone, hysteresis, speeds, drift
// and bandwidth against the chapter.
//
// The chapter's own explanation of the dead zone is another one: "the piston stops as the fluid stream
// q_p debited by the pump is near zero" and "the pump, although rotating, does not debit fluid into the
// hydraulic system and so there is no pressure difference on the piston to move it" (section 5). The
// option dead_zone_mechanism = kFlowCutoff models that instead (see DeadZoneMechanism below); the
// default kLoadPressure is the mechanism described above. Every other parameter keeps its value and its
// meaning in both, except the leakage path C_L, whose role the flow cut-off takes over.
//
// Units are SI unless the field name says otherwise (rpm for the speed limit).
#ifndef NF_CONTROL_ELECTRO_HYDRAULIC_PARAMS_H_
#define NF_CONTROL_ELECTRO_HYDRAULIC_PARAMS_H_

#include <string>

#include <span>

#include "nf/core/option_archive.h"

namespace nf {

// Where the dead zone of Fig. 8 comes from.
enum class DeadZoneMechanism {
  // The pump always delivers D·ω/(2π); inside the dead zone the load pressure p = D·ω/(2π C_L) that the
  // leakage lets build up is too small to break the piston away against static friction and the gravity
  // load (the derivation above). A stuck piston sees a load pressure of up to about 14 bar.
  kLoadPressure,
  // The chapter's mechanism: the pump's delivered flow vanishes between the dead-zone edges ω_- and ω_+
  // (flow_cutoff_lower_rpm, flow_cutoff_upper_rpm) and grows with the displacement D beyond them, as a
  // volumetric efficiency η_v(ω) = 1 - ω_±/ω outside and 0 inside:
  //   q_p(ω) = D/(2π) (ω - ω_+)  for ω > ω_+,
  //   q_p(ω) = 0                 for ω_- <= ω <= ω_+,          [m³/s, ω in rad/s]
  //   q_p(ω) = D/(2π) (ω - ω_-)  for ω < ω_-,
  // continuous at both edges with the same slope D/(2π) outside on both sides (the piston speed's
  // slopes then differ by the two areas, D/(2π A_cap) and D/(2π A_ann): slightly more speed retracting).
  // Inside the dead zone the pump's internal bypass is open: the two lines are connected through the
  // conductance C_L (leakage_coefficient), q_bypass = C_L·p, so that the load pressure relaxes to zero
  // (time constant V/(2β C_L), about 0.6 ms) and "there is no pressure difference on the piston";
  // outside it the bypass is closed and q_p is the whole delivered flow (no pressure-driven leakage: the
  // pump's volumetric losses are η_v). The piston is held inside the dead zone by static friction alone
  // (the gravity load, 63 N, is below F_s). Nothing else changes: the pump torque is D p/(2π η_hm) in
  // both mechanisms. The edges are the chapter's -700 / +900 rpm; no other value is fitted to it.
  kFlowCutoff,
};
inline constexpr EnumName<DeadZoneMechanism> kDeadZoneMechanismNames[] = {
    {DeadZoneMechanism::kLoadPressure, "load_pressure"}, {DeadZoneMechanism::kFlowCutoff, "flow_cutoff"}};
inline std::span<const EnumName<DeadZoneMechanism>> EnumNames(DeadZoneMechanism) {
  return kDeadZoneMechanismNames;
}
// ToString / FromString (nf/core/option_archive.h) give and read "load_pressure" / "flow_cutoff".

struct ElectroHydraulicParams {
  // ---- Dead-zone mechanism (Fig. 8) ----------------------------------------------------------------
  // See DeadZoneMechanism. The default keeps the load-pressure model.
  DeadZoneMechanism dead_zone_mechanism = DeadZoneMechanism::kLoadPressure;
  // Edges of the flow cut-off ω_- < 0 < ω_+ [rpm] (kFlowCutoff only; the chapter: "an asymmetric
  // dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."), each inside
  // ±speed_limit_rpm.
  double flow_cutoff_lower_rpm = -700.0;
  double flow_cutoff_upper_rpm = 900.0;

  // ---- PM synchronous motor and its electrical drive (Fig. 6) -------------------------------------
  // Rotor plus pump inertia J [kg·m²], > 0. A small servo motor of 1.2 N·m class (~1e-4) plus the pump.
  double motor_inertia = 1.5e-4;
  // Viscous friction of motor and pump bearings B_m [N·m·s/rad], >= 0. Small: 6 mN·m at 3000 rpm.
  double motor_viscous_friction = 2e-5;
  // Time constant of the current (torque) loop τ_i [s], > 0. The inverter's current loop is modelled as
  // a first-order lag; 0.5 ms is typical of an IGBT drive with a few kHz current bandwidth.
  double current_loop_time_constant = 0.5e-3;
  // Torque limit of the drive [N·m], > 0. The motor's rating (chapter: 220 V / 1.2 N·m / ±3000 rpm).
  double torque_limit = 1.2;
  // Speed limit [rpm], > 0: the speed reference is clamped to ±speed_limit_rpm (chapter: ±3000 rpm).
  double speed_limit_rpm = 3000.0;
  // Proportional gain of the speed PI regulator K_p [N·m·s/rad], > 0. Gives a speed-loop bandwidth of
  // about K_p/J ≈ 190 rad/s (30 Hz), well above the 1 Hz position loop, as in a real drive.
  double speed_kp = 0.028;
  // Integral gain of the speed PI regulator K_i [N·m/rad], >= 0. Zero at K_i/K_p ≈ 46 rad/s, removing
  // the steady speed error against the pump torque.
  double speed_ki = 1.3;
  // Anti-windup tracking time constant T_t [s], > 0 (back-calculation: the integrator is pulled back by
  // (T_sat - T_unsat)/T_t while the torque saturates). 5 ms: fast against the PI zero, slow against h.
  double anti_windup_time_constant = 5e-3;

  // ---- Fixed-displacement pump (Fig. 7) ------------------------------------------------------------
  // Displacement D [m³/rev], > 0. 2.0 cm³/rev: 1e-4 m³/s (6 L/min) at 3000 rpm, i.e. 0.32 m/s on the
  // 20 mm bore before leakage; leakage brings it down to the reported 0.20 m/s.
  double pump_displacement = 2.0e-6;
  // Hydro-mechanical efficiency η_hm, in (0, 1]. Pump torque T_H = D/(2π) · p / η_hm.
  double pump_efficiency_hm = 0.9;
  // Leakage coefficient C_L [m³/(s·Pa)], >= 0: flow lost across the pump (internal plus external,
  // laminar) q_L = C_L · p. This is what makes the dead zone: 2.2e-11 puts its edges near -700/+900 rpm.
  double leakage_coefficient = 2.2e-11;
  // Relief-valve cracking pressure [Pa], > 0 (chapter: the circuit operates at 40 bar).
  double relief_pressure = 40e5;
  // Relief-valve conductance above the cracking pressure [m³/(s·Pa)], > 0. 1e-10 (0.6 L/min per bar):
  // stiff enough to clamp the pressure, soft enough for the explicit step (pole ≈ 8000 1/s).
  double relief_conductance = 1e-10;

  // ---- Lines and oil ----------------------------------------------------------------------------
  // Oil and hose volume on each side of the piston V [m³], > 0. 20 cm³ per side: about 1 m of 5 mm hose
  // plus the pump and cylinder dead volumes. With β it sets the hydraulic stiffness 2βA²/V ≈ 7.9e6 N/m,
  // i.e. the resonance near 78 Hz with the 33 kg moving mass, and the leakage pole 2βC_L/V ≈ 1760 1/s.
  double line_volume = 20e-6;
  // Effective bulk modulus β [Pa], > 0. 0.8 GPa: mineral oil with some air and hose compliance.
  // The load pressure obeys (V / 2β) dp/dt = D·ω/(2π) - C_L·p - q_relief - A(v)·v.
  double bulk_modulus = 0.8e9;

  // ---- Piston and load ----------------------------------------------------------------------------
  // Bore (piston) diameter [m], > 0. Extending (v > 0) the pressure acts on the full bore area.
  double bore_diameter = 0.020;
  // Rod diameter [m], in [0, bore). Retracting (v < 0) the pressure acts on the annulus: 9 % smaller area,
  // hence faster retraction for the same flow (the two slopes of Fig. 8).
  double rod_diameter = 0.006;
  // Moving mass of piston and rod [kg], > 0. 3 kg: a 20 mm steel cylinder's piston, rod and carriage.
  double piston_mass = 3.0;
  // Inertial load connected to the piston (the chapter's F_x, "an inertial variable load") [kg], >= 0.
  // 30 kg: ten times the piston, so that the load (not the piston) dominates the mechanical dynamics.
  double load_mass = 30.0;
  // Constant external load force opposing extension [N] (e.g. a vertical load's weight), any sign.
  // 63 N shifts the breakaway pressures apart: it widens the positive side of the dead zone and
  // narrows the negative side, making the dead zone asymmetric (-700 / +900 rpm).
  double gravity_load = 63.0;
  // Static (breakaway) friction F_s [N], >= coulomb_friction. Seal friction of a small cylinder; with
  // C_L, D and the areas it places the dead-zone edges (formula above): 369 N gives -706 / +907 rpm.
  double static_friction = 369.0;
  // Coulomb (sliding) friction F_c [N], >= 0. The drop F_s - F_c = 56 N makes the edge hysteresis.
  double coulomb_friction = 313.0;
  // Stribeck velocity v_s [m/s], > 0: friction F_c + (F_s - F_c) exp(-(v/v_s)²) + b·v. 5 mm/s: the
  // breakaway peak is gone within 1 % of the top speed, typical of lip seals.
  double stribeck_velocity = 5e-3;
  // Viscous friction b [N·s/m], >= 0. 160 N at 0.2 m/s: it damps the hydraulic resonance and bends the
  // speed-vs-pump-speed lines slightly (the pressure, hence the leakage, grows with speed).
  double viscous_friction = 800.0;
  // Stroke [m], > 0: end stops at 0 and `stroke` (chapter: the piston course of 0.20 m).
  double stroke = 0.20;
  // End-stop stiffness [N/m], > 0, and damping [N·s/m], >= 0 (a spring-damper that only pushes). 1e7 N/m:
  // 0.13 mm of penetration at the 1250 N of 40 bar on the bore; contact mode sqrt(k/m) ≈ 550 rad/s and
  // damping ratio ≈ 0.27, both resolved by the 1e-4 s step.
  double end_stop_stiffness = 1e7;
  double end_stop_damping = 1e4;
  // Speed below which a piston crossing zero speed is caught by stiction [m/s], > 0 (stick-slip scheme:
  // a stuck piston has v = 0 exactly until |net force| exceeds F_s).
  double stick_velocity = 1e-6;

  // ---- Initial condition and integration ---------------------------------------------------------
  // Initial piston position [m], in [0, stroke]. Mid-stroke.
  double initial_position = 0.10;
  // Fixed integration step h [s], > 0 (classic RK4). The fastest modes are the hydraulic resonance
  // (≈ 80 Hz with the 30 kg load, ≈ 260 Hz without), the leakage pole (≈ 1800 1/s), the current loop
  // (2000 1/s) and the end-stop contact; with h = 1e-4 s every |λ|·h < 0.9, inside RK4's stability
  // region (2.78), and halving h changes the trajectories by less than the tolerance stated in the tests.
  double integration_step = 1e-4;

  // Derived quantities.
  double cap_area() const;      // full bore area [m²]
  double annulus_area() const;  // rod-side area [m²]
  double moving_mass() const { return piston_mass + load_mass; }

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Field("dead_zone_mechanism", &dead_zone_mechanism)
                 .Unit("-")
                 .Doc("where the dead zone comes from: load_pressure (leakage keeps the load pressure below "
                      "breakaway) or flow_cutoff (the chapter's: no delivered flow inside the edges)"));
    a->Visit(Field("flow_cutoff_lower_rpm", &flow_cutoff_lower_rpm)
                 .Unit("rpm")
                 .Less(0)
                 .Doc("lower edge of the flow cut-off omega_- (flow_cutoff only)"));
    a->Visit(Field("flow_cutoff_upper_rpm", &flow_cutoff_upper_rpm)
                 .Unit("rpm")
                 .Greater(0)
                 .Doc("upper edge of the flow cut-off omega_+ (flow_cutoff only)"));
    a->Visit(
        Field("motor_inertia", &motor_inertia).Unit("kg m^2").Greater(0).Doc("rotor plus pump inertia J"));
    a->Visit(Field("motor_viscous_friction", &motor_viscous_friction)
                 .Unit("N m s/rad")
                 .AtLeast(0)
                 .Doc("viscous friction of motor and pump bearings B_m"));
    a->Visit(Field("current_loop_time_constant", &current_loop_time_constant)
                 .Unit("s")
                 .Greater(0)
                 .Doc("time constant of the current (torque) loop tau_i"));
    a->Visit(Field("torque_limit", &torque_limit).Unit("N m").Greater(0).Doc("torque limit of the drive"));
    a->Visit(Field("speed_limit_rpm", &speed_limit_rpm)
                 .Unit("rpm")
                 .Greater(0)
                 .Doc("the speed reference is clamped to +-speed_limit_rpm"));
    a->Visit(Field("speed_kp", &speed_kp)
                 .Unit("N m s/rad")
                 .Greater(0)
                 .Doc("proportional gain K_p of the speed PI"));
    a->Visit(
        Field("speed_ki", &speed_ki).Unit("N m/rad").AtLeast(0).Doc("integral gain K_i of the speed PI"));
    a->Visit(Field("anti_windup_time_constant", &anti_windup_time_constant)
                 .Unit("s")
                 .Greater(0)
                 .Doc("back-calculation anti-windup time constant T_t"));
    a->Visit(
        Field("pump_displacement", &pump_displacement).Unit("m^3/rev").Greater(0).Doc("pump displacement D"));
    a->Visit(Field("pump_efficiency_hm", &pump_efficiency_hm)
                 .Unit("1")
                 .Greater(0)
                 .AtMost(1)
                 .Doc("hydro-mechanical efficiency eta_hm"));
    a->Visit(Field("leakage_coefficient", &leakage_coefficient)
                 .Unit("m^3/(s Pa)")
                 .AtLeast(0)
                 .Doc("leakage coefficient C_L: q_L = C_L p"));
    a->Visit(Field("relief_pressure", &relief_pressure)
                 .Unit("Pa")
                 .Greater(0)
                 .Doc("relief-valve cracking pressure"));
    a->Visit(Field("relief_conductance", &relief_conductance)
                 .Unit("m^3/(s Pa)")
                 .Greater(0)
                 .Doc("relief-valve conductance above the cracking pressure"));
    a->Visit(
        Field("line_volume", &line_volume).Unit("m^3").Greater(0).Doc("oil and hose volume on each side V"));
    a->Visit(Field("bulk_modulus", &bulk_modulus).Unit("Pa").Greater(0).Doc("effective bulk modulus beta"));
    a->Visit(Field("bore_diameter", &bore_diameter).Unit("m").Greater(0).Doc("bore (piston) diameter"));
    a->Visit(Field("rod_diameter", &rod_diameter)
                 .Unit("m")
                 .AtLeast(0)
                 .LessOption("bore_diameter", bore_diameter)
                 .Doc("rod diameter"));
    a->Visit(Field("piston_mass", &piston_mass).Unit("kg").Greater(0).Doc("moving mass of piston and rod"));
    a->Visit(Field("load_mass", &load_mass).Unit("kg").AtLeast(0).Doc("inertial load on the piston"));
    a->Visit(
        Field("gravity_load", &gravity_load).Unit("N").Doc("constant external force opposing extension"));
    a->Visit(Field("static_friction", &static_friction).Unit("N").Doc("static (breakaway) friction F_s"));
    a->Visit(Field("coulomb_friction", &coulomb_friction)
                 .Unit("N")
                 .AtLeast(0)
                 .AtMostOption("static_friction", static_friction)
                 .Doc("Coulomb (sliding) friction F_c"));
    a->Visit(
        Field("stribeck_velocity", &stribeck_velocity).Unit("m/s").Greater(0).Doc("Stribeck velocity v_s"));
    a->Visit(Field("viscous_friction", &viscous_friction).Unit("N s/m").AtLeast(0).Doc("viscous friction b"));
    a->Visit(Field("stroke", &stroke).Unit("m").Greater(0).Doc("stroke: end stops at 0 and stroke"));
    a->Visit(
        Field("end_stop_stiffness", &end_stop_stiffness).Unit("N/m").Greater(0).Doc("end-stop stiffness"));
    a->Visit(Field("end_stop_damping", &end_stop_damping).Unit("N s/m").AtLeast(0).Doc("end-stop damping"));
    a->Visit(Field("stick_velocity", &stick_velocity)
                 .Unit("m/s")
                 .Greater(0)
                 .Doc("speed below which a piston crossing zero speed sticks"));
    a->Visit(Field("initial_position", &initial_position)
                 .Unit("m")
                 .AtLeast(0)
                 .AtMostOption("stroke", stroke)
                 .Doc("initial piston position"));
    a->Visit(Field("integration_step", &integration_step).Unit("s").Greater(0).Doc("fixed RK4 step h"));
    a->Check(flow_cutoff_lower_rpm > -speed_limit_rpm, "flow_cutoff_lower_rpm", "> -speed_limit_rpm");
    a->Check(flow_cutoff_upper_rpm < speed_limit_rpm, "flow_cutoff_upper_rpm", "< speed_limit_rpm");
  }
  bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
};

}  // namespace nf

#endif  // NF_CONTROL_ELECTRO_HYDRAULIC_PARAMS_H_
