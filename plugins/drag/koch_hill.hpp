// Koch & Hill (2001), Annu. Rev. Fluid Mech. 33:619, the Hill-Koch-Ladd fits as Tang
// et al. (2017) Eq. 19-21 write them:
//   beta = 18 mu eps^2 phi/d^2 [F0(phi) + 0.5 F3(phi) Re]
//   F0 = [1 + 3 sqrt(phi/2) + (135/64) phi ln phi + 16.14 phi] /
//        [1 + 0.681 phi - 8.48 phi^2 + 8.16 phi^3]          phi < 0.4
//      = 10 phi/eps^3                                        phi >= 0.4
//   F3 = 0.0673 + 0.212 phi + 0.0232/eps^5
// so f_hat = beta d^2/(18 mu eps phi) = eps (F0 + 0.5 F3 Re).
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

// Re convention: the common diameter-based Re = rho eps d W / mu. Hill, Koch & Ladd fit
// against a radius-based Re_HKL = Re/2: the "0.5 F3 Re" above is F3 Re_HKL. (MFiX's
// koch_hill is a blended variant with 17.14 and a further half of Re; this is not it.)
// The two F0 branches differ by 1 % at phi = 0.4 (18.33 below, 18.52 above).
struct KochHill {
  static constexpr const char *name = "koch_hill";
  static double f0(double phi) {
    const double eps = 1 - phi;
    if (phi >= 0.4) return 10 * phi / (eps * eps * eps);
    const double phi_ln_phi = phi > 0 ? phi * std::log(phi) : 0.0;  // -> 0 as phi -> 0
    return (1 + 3 * std::sqrt(phi / 2) + (135.0 / 64.0) * phi_ln_phi + 16.14 * phi) /
           (1 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
  }
  static double f3(double phi) { return 0.0673 + 0.212 * phi + 0.0232 / std::pow(1 - phi, 5); }
  static double f_hat(double eps, double re) {
    const double phi = 1 - eps;
    return eps * (f0(phi) + 0.5 * f3(phi) * re);
  }
};

inline constexpr const char *kKochHillDoc =
    "Koch & Hill (2001) as Tang et al. (2017) Eq. 19-21: f_hat = eps (F0 + 0.5 F3 Re), "
    "F0 = [1 + 3 sqrt(phi/2) + (135/64) phi ln phi + 16.14 phi]/[1 + 0.681 phi - 8.48 "
    "phi^2 + 8.16 phi^3] for phi < 0.4, 10 phi/eps^3 otherwise (1 % step at 0.4); F3 = "
    "0.0673 + 0.212 phi + 0.0232/eps^5. Hill-Koch-Ladd's radius-based Re is Re/2, hence "
    "0.5 F3 Re. Not MFiX's blended variant.";

inline constexpr wb_model_desc kKochHillModel =
    wb::sdk::particle_model<ClosureModel<KochHill>>(WB_STAGE_DRAG, KochHill::name, "1.0.0", kKochHillDoc);

}  // namespace wb::drag
