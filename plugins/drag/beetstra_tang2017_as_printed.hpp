// drag closure `beetstra_tang2017_as_printed`: Tang et al. (2017) Eq. 15-17 as printed,
// a misprinted Beetstra kept so that Tang's results can be reproduced (it reuses
// Beetstra's viscous part and inertial bracket).
#pragma once

#include "beetstra.hpp"

namespace wb::drag {

// Tang et al. (2017) Eq. 15-17 taken literally:
//   beta = K1 mu phi^2/(d^2 eps) + K2 mu phi Re/d^2,
//   K1 = 180 + 18 eps^4/phi (1 + 1.5 sqrt(phi)),
//   K2 = 0.31 (1/eps + 3 eps phi + 8.4 Re^-0.343)/(1 + 10^(3 phi) Re^(2 eps - 2.5)),
// i.e. f_hat = beta d^2/(18 mu eps phi) = viscous part of Beetstra (identical; written
// without the 0/0 of K1 phi^2 at eps = 1) + (0.31/18) Re/eps (...)/(...). Against
// Beetstra the inertial term lacks one factor 1/eps (and rounds 0.413*18/24 = 0.30975 to
// 0.31): at eps = 0.4, Re = 1000 it gives 45 % of Beetstra's drag. Provided so that
// Tang's results can be reproduced and the difference shown; do not use it otherwise.
struct BeetstraTang2017AsPrinted {
  static constexpr const char *name = "beetstra_tang2017_as_printed";
  static double f_hat(double eps, double re) {
    return Beetstra::viscous(eps) + 0.31 / (18 * eps) * Beetstra::inertial_shape(eps, re);
  }
};

inline constexpr const char *kBeetstraTang2017AsPrintedDoc =
    "Tang et al. (2017) Eq. 15-17 AS PRINTED: beta = K1 mu phi^2/(d^2 eps) + K2 mu phi "
    "Re/d^2, K1 = 180 + 18 eps^4/phi (1 + 1.5 sqrt(phi)), K2 = 0.31 (1/eps + 3 eps phi + "
    "8.4 Re^-0.343)/(1 + 10^(3 phi) Re^(2 eps - 2.5)); f_hat = viscous Beetstra + 0.31/18 "
    "Re/eps (...). The inertial term lacks Beetstra's 1/eps: 45 % of Beetstra at eps = "
    "0.4, Re = 1000. Only for reproducing Tang's results.";

inline constexpr wb_model_desc kBeetstraTang2017AsPrintedModel =
    wb::sdk::particle_model<ClosureModel<BeetstraTang2017AsPrinted>>(
        WB_STAGE_DRAG, BeetstraTang2017AsPrinted::name, "1.0.0", kBeetstraTang2017AsPrintedDoc);

}  // namespace wb::drag
