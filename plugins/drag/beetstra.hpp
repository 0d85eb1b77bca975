// drag closure `beetstra`: Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489,
// lattice-Boltzmann fit for monodisperse arrays, 0.1 <= phi <= 0.6, Re <= 1000.
#pragma once

#include "drag_common.hpp"

#include <numbers>

namespace wb::drag {

// f_hat = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//       + 0.413 Re/(24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1+4 phi)/2)
// The inertial term is 0 at Re = 0 (its limit; Re^-0.343 and Re^-a are not evaluated).
struct Beetstra {
  static constexpr const char *name = "beetstra";
  static double viscous(double eps) {
    const double phi = 1 - eps;
    return 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi));
  }
  // the bracket (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-a), times Re;
  // one log and two exp instead of three pow (measured ~20 % faster, bench/microbench)
  static double inertial_shape(double eps, double re) {
    if (re <= 0) return 0;
    const double phi = 1 - eps, ln_re = std::log(re);
    const double re_m0343 = std::exp(-0.343 * ln_re);
    const double denom = 1 + std::exp(3 * phi * std::numbers::ln10 - (1 + 4 * phi) / 2 * ln_re);
    return re * (1 / eps + 3 * eps * phi + 8.4 * re_m0343) / denom;
  }
  static double f_hat(double eps, double re) {
    return viscous(eps) + 0.413 / (24 * eps * eps) * inertial_shape(eps, re);
  }
};

inline constexpr const char *kBeetstraDoc =
    "Beetstra, van der Hoef & Kuipers (2007): f_hat = 10 phi/eps^2 + eps^2 (1 + 1.5 "
    "sqrt(phi)) + 0.413 Re/(24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + "
    "10^(3 phi) Re^(-(1+4 phi)/2)); inertial term 0 at Re = 0. Fitted for phi <= 0.6, "
    "Re <= 1000; -> 1 as Re -> 0, eps -> 1.";

inline constexpr wb_model_desc kBeetstraModel =
    wb::sdk::particle_model<ClosureModel<Beetstra>>(WB_STAGE_DRAG, Beetstra::name, "1.0.0", kBeetstraDoc);

}  // namespace wb::drag
