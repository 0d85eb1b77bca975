// drag closure `ergun`: Ergun (1952) as Gidaspow writes it (Tang et al. 2017 Eq. 22-23),
// for every eps; also the dense branch of gidaspow (gidaspow.hpp).
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

// beta = 150 phi^2 mu/(eps d^2) + 1.75 rho phi W/d, divided by 18 mu eps phi / d^2
// (rho W d / mu = Re/eps):
//   f_hat = (150/18) phi/eps^2 + (1.75/18) Re/eps^2
inline double ergun_f_hat(double eps, double re) {
  const double phi = 1 - eps;
  return (150.0 / 18.0) * phi / (eps * eps) + (1.75 / 18.0) * re / (eps * eps);
}

// A packed-bed correlation: it has no single-particle limit (f_hat -> 0 as eps -> 1 at
// Re = 0, instead of 1); use it for dense beds only.
struct Ergun {
  static constexpr const char *name = "ergun";
  static double f_hat(double eps, double re) { return ergun_f_hat(eps, re); }
};

inline constexpr const char *kErgunDoc =
    "Ergun (1952), Gidaspow's dense branch for every eps: beta = 150 phi^2 mu/(eps d^2) + "
    "1.75 rho phi W/d, f_hat = (150/18) phi/eps^2 + (1.75/18) Re/eps^2. Packed beds only: "
    "no single-particle limit (f_hat -> 0 as eps -> 1, Re -> 0).";

inline constexpr wb_model_desc kErgunModel =
    wb::sdk::particle_model<ClosureModel<Ergun>>(WB_STAGE_DRAG, Ergun::name, "1.0.0", kErgunDoc);

}  // namespace wb::drag
