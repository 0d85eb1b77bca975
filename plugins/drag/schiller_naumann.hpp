// drag closure `schiller_naumann`: Schiller & Naumann (1933) for an isolated sphere at the
// particle's slip speed W, no crowding correction. It takes the single-sphere Reynolds
// number Re_p = rho d W / mu = Re/eps (the common Re divided by eps), so F_d depends on W
// only, as for a sphere alone in the gas.
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

// F_d = 3 pi mu d W (1 + 0.15 Re_p^0.687) for Re_p < 1000, Cd = 0.44 above
// (F_d = 3 pi mu d W 0.44 Re_p/24), so f_hat = (Cd Re_p/24)/eps.
struct SchillerNaumann {
  static constexpr const char *name = "schiller_naumann";
  static double f_hat(double eps, double re) { return schiller_naumann_cd_re_24(re / eps) / eps; }
};

inline constexpr const char *kSchillerNaumannDoc =
    "Schiller & Naumann (1933), isolated sphere, no crowding correction: F_d = 3 pi mu d W "
    "(1 + 0.15 Re_p^0.687) for Re_p < 1000, Cd = 0.44 above; Re_p = rho d W/mu = Re/eps "
    "(single-sphere Re, not the common one); f_hat = (Cd Re_p/24)/eps.";

inline constexpr wb_model_desc kSchillerNaumannModel = wb::sdk::particle_model<ClosureModel<SchillerNaumann>>(
    WB_STAGE_DRAG, SchillerNaumann::name, "1.0.0", kSchillerNaumannDoc);

}  // namespace wb::drag
