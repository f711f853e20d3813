#include "nf/control/electro_hydraulic_params.h"

#include <numbers>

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

}  // namespace nf
