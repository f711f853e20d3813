#include "nf/control/electro_hydraulic_params.h"

#include <numbers>

#include "nf/core/options.h"

namespace nf {

const char* DeadZoneMechanismToString(DeadZoneMechanism mechanism) {
  switch (mechanism) {
    case DeadZoneMechanism::kLoadPressure:
      return "load_pressure";
    case DeadZoneMechanism::kFlowCutoff:
      return "flow_cutoff";
  }
  return "load_pressure";
}

bool StringToDeadZoneMechanism(const std::string& name, DeadZoneMechanism* mechanism) {
  if (name == "load_pressure") {
    *mechanism = DeadZoneMechanism::kLoadPressure;
  } else if (name == "flow_cutoff") {
    *mechanism = DeadZoneMechanism::kFlowCutoff;
  } else {
    return false;
  }
  return true;
}

double ElectroHydraulicParams::cap_area() const {
  return std::numbers::pi / 4.0 * bore_diameter * bore_diameter;
}

double ElectroHydraulicParams::annulus_area() const {
  return std::numbers::pi / 4.0 * (bore_diameter * bore_diameter - rod_diameter * rod_diameter);
}

bool ElectroHydraulicParams::IsValid(std::string* error) const {
  NF_OPTION_GT(motor_inertia, 0.0);
  NF_OPTION_GE(motor_viscous_friction, 0.0);
  NF_OPTION_GT(current_loop_time_constant, 0.0);
  NF_OPTION_GT(torque_limit, 0.0);
  NF_OPTION_GT(speed_limit_rpm, 0.0);
  NF_OPTION_GT(speed_kp, 0.0);
  NF_OPTION_GE(speed_ki, 0.0);
  NF_OPTION_GT(anti_windup_time_constant, 0.0);
  NF_OPTION_GT(pump_displacement, 0.0);
  NF_OPTION_GT(pump_efficiency_hm, 0.0);
  NF_OPTION_LE(pump_efficiency_hm, 1.0);
  NF_OPTION_GE(leakage_coefficient, 0.0);
  NF_OPTION_GT(relief_pressure, 0.0);
  NF_OPTION_GT(relief_conductance, 0.0);
  NF_OPTION_GT(line_volume, 0.0);
  NF_OPTION_GT(bulk_modulus, 0.0);
  NF_OPTION_GT(bore_diameter, 0.0);
  NF_OPTION_GE(rod_diameter, 0.0);
  NF_OPTION_LT_OPTION(rod_diameter, bore_diameter);
  NF_OPTION_GT(piston_mass, 0.0);
  NF_OPTION_GE(load_mass, 0.0);
  NF_OPTION_GE(coulomb_friction, 0.0);
  NF_OPTION_LE_OPTION(coulomb_friction, static_friction);
  NF_OPTION_GT(stribeck_velocity, 0.0);
  NF_OPTION_GE(viscous_friction, 0.0);
  NF_OPTION_GT(stroke, 0.0);
  NF_OPTION_GT(end_stop_stiffness, 0.0);
  NF_OPTION_GE(end_stop_damping, 0.0);
  NF_OPTION_GT(stick_velocity, 0.0);
  NF_OPTION_GE(initial_position, 0.0);
  NF_OPTION_LE_OPTION(initial_position, stroke);
  NF_OPTION_GT(integration_step, 0.0);
  NF_OPTION_LT(flow_cutoff_lower_rpm, 0.0);
  NF_OPTION_GT(flow_cutoff_upper_rpm, 0.0);
  NF_OPTION_GT(flow_cutoff_lower_rpm, -speed_limit_rpm);
  NF_OPTION_LT_OPTION(flow_cutoff_upper_rpm, speed_limit_rpm);
  return true;
}

}  // namespace nf
