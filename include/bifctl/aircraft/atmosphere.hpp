// Air data: the F-16 book's atmosphere (Stevens & Lewis subroutine ADC, data
// in shared/data/f16/constants.csv), English units, generic in T.
#pragma once

#include "bifctl/aircraft/scalar.hpp"
#include "bifctl/model/jet.hpp"

namespace bifctl {

template <class T>
struct AirData {
  T density;           // slug/ft^3
  T temperature;       // degR
  T mach;              // 1
  T dynamic_pressure;  // lbf/ft^2, (1/2) rho V^2
  T static_pressure;   // lbf/ft^2
};

// TFAC = 1 - 0.703e-5 h, T = 519 TFAC degR (390 degR from 35 000 ft up; the
// temperature, and so Mach, has a kink there), rho = 2.377e-3 TFAC^4.14,
// Mach = V / sqrt(1.4 * 1716.3 * T), qbar = rho V^2 / 2, ps = 1715 rho T.
// Speed in ft/s, altitude in ft.
template <class T>
AirData<T> StevensLewisAtmosphere(const T& speed, const T& altitude) {
  using std::pow, std::sqrt;
  const T tfac = 1.0 - 0.703e-5 * altitude;
  const T temperature = BaseValue(altitude) >= 35000.0 ? T(390.0) : 519.0 * tfac;
  const T density = 2.377e-3 * pow(tfac, 4.14);
  AirData<T> air{density, temperature, speed / sqrt(1.4 * 1716.3 * temperature),
                 0.5 * density * speed * speed, 1715.0 * density * temperature};
  return air;
}

}  // namespace bifctl
