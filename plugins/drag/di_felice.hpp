// Di Felice (1994), Int. J. Multiphase Flow 20:153:
//   F_d = 0.5 Cd rho (pi d^2/4) eps^(2-chi) W^2,  Cd = (0.63 + 4.8/sqrt(Re))^2,
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),  common Re = rho eps d W / mu,
// so f_hat = F_d/(3 pi mu d eps W) = (Cd Re/24) eps^-chi = (0.63 sqrt(Re) + 4.8)^2/24 eps^-chi.
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

// At Re = 0: chi = 3.7 (its limit) and f_hat = 4.8^2/24 eps^-3.7 = 0.96 eps^-3.7: the
// Dallavalle Cd does not reduce to Stokes' 24/Re exactly, so the single-particle Stokes
// limit is 0.96, not 1.
struct DiFelice {
  static constexpr const char *name = "di_felice";
  static double chi(double re) {
    if (re <= 0) return 3.7;
    const double t = 1.5 - std::log10(re);
    return 3.7 - 0.65 * std::exp(-t * t / 2);
  }
  static double f_hat(double eps, double re) {
    const double a = 0.63 * std::sqrt(re) + 4.8;
    return a * a / 24 * std::pow(eps, -chi(re));
  }
};

inline constexpr const char *kDiFeliceDoc =
    "Di Felice (1994): F_d = 0.5 Cd rho (pi d^2/4) eps^(2-chi) W^2, Cd = (0.63 + "
    "4.8/sqrt(Re))^2, chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2); f_hat = (0.63 sqrt(Re) "
    "+ 4.8)^2/24 eps^-chi, chi = 3.7 at Re = 0. Stokes limit 0.96 (Dallavalle's Cd), not 1.";

inline constexpr wb_model_desc kDiFeliceModel =
    wb::sdk::particle_model<ClosureModel<DiFelice>>(WB_STAGE_DRAG, DiFelice::name, "1.0.0", kDiFeliceDoc);

}  // namespace wb::drag
