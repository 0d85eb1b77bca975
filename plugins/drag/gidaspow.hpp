// drag closure `gidaspow`: Gidaspow (1994) as Tang et al. (2017) Eq. 22-23 write it,
// Ergun (ergun.hpp) below eps = 0.8 and Wen & Yu (wen_yu.hpp) above.
#pragma once

#include "ergun.hpp"
#include "wen_yu.hpp"

namespace wb::drag {

// Ergun for eps <= 0.8, Wen-Yu for eps > 0.8, as published: DISCONTINUOUS at eps = 0.8
// (at Re = 0 Ergun gives 2.60 and Wen-Yu 2.26, at Re = 1000 154.5 and 41.4).
struct Gidaspow {
  static constexpr const char *name = "gidaspow";
  static constexpr double switch_eps = 0.8;
  static double f_hat(double eps, double re) {
    return eps <= switch_eps ? ergun_f_hat(eps, re) : wen_yu_f_hat(eps, re);
  }
};

inline constexpr const char *kGidaspowDoc =
    "Gidaspow (1994) as Tang et al. (2017) Eq. 22-23: eps <= 0.8 Ergun, f_hat = (150/18) "
    "phi/eps^2 + (1.75/18) Re/eps^2; eps > 0.8 Wen-Yu, f_hat = (Cd Re/24) eps^-3.65, Cd = "
    "24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above. Discontinuous at eps = 0.8, as "
    "published (no blending).";

inline constexpr wb_model_desc kGidaspowModel =
    wb::sdk::particle_model<ClosureModel<Gidaspow>>(WB_STAGE_DRAG, Gidaspow::name, "1.0.0", kGidaspowDoc);

}  // namespace wb::drag
