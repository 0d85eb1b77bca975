// drag closure `wen_yu`: Wen & Yu (1966) as Tang et al. (2017) Eq. 22-23 write it, for
// every eps; also the dilute branch of gidaspow (gidaspow.hpp). Common Re in Cd.
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

// beta = 3/4 Cd rho phi W eps^-1.65 / d, Cd from Schiller-Naumann at the common Re,
// divided by 18 mu eps phi / d^2:   f_hat = (Cd Re/24) eps^-3.65
inline double wen_yu_f_hat(double eps, double re) {
  return schiller_naumann_cd_re_24(re) * std::pow(eps, -3.65);
}

// Cd = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above (so f_hat = (1 + 0.15 Re^0.687)
// eps^-3.65 below Re = 1000).
struct WenYu {
  static constexpr const char *name = "wen_yu";
  static double f_hat(double eps, double re) { return wen_yu_f_hat(eps, re); }
};

inline constexpr const char *kWenYuDoc =
    "Wen & Yu (1966), Gidaspow's dilute branch for every eps: f_hat = (Cd Re/24) "
    "eps^-3.65, Cd = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above.";

inline constexpr wb_model_desc kWenYuModel =
    wb::sdk::particle_model<ClosureModel<WenYu>>(WB_STAGE_DRAG, WenYu::name, "1.0.0", kWenYuDoc);

}  // namespace wb::drag
