#include "nf/control/electro_hydraulic_params.h"

#include <numbers>

namespace nf {

double ElectroHydraulicParams::cap_area() const {
  return std::numbers::pi / 4.0 * bore_diameter * bore_diameter;
}

double ElectroHydraulicParams::annulus_area() const {
  return std::numbers::pi / 4.0 * (bore_diameter * bore_diameter - rod_diameter * rod_diameter);
}

}  // namespace nf
