// Pieces shared by the drag closures, all in the normalised form of plugin_abi.h:
//   f_hat = F_d / (3 pi mu d eps W),  Re = rho_g eps d W / mu,  phi = 1 - eps.
// Every function here is finite for eps in (0, 1] and Re >= 0, Re = 0 included.
#pragma once

#include <wetbed/plugin_sdk.hpp>

#include <cmath>
#include <cstdio>

namespace wb::drag {

// Cd Re / 24 of an isolated sphere, Schiller & Naumann (1933) with Cd = 0.44 above
// Re = 1000: the form that stays finite at Re = 0 (Cd itself is 24/Re there). Shared by
// schiller_naumann (at the single-sphere Re) and wen_yu (at the common Re).
inline double schiller_naumann_cd_re_24(double re) {
  return re < 1000 ? 1 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24;
}

// The host guards eps and forms Re >= 0; a value outside that is a kernel bug, reported
// with the particle instead of turned into a NaN force.
inline void check_input(const char *model, const wb_particle_batch &b, size_t k) {
  const double eps = b.eps[k], re = b.re[k];
  if (eps > 0 && eps <= 1 && re >= 0 && re < HUGE_VAL) return;
  char msg[256];
  std::snprintf(msg, sizeof msg,
                "drag %s: particle %u has eps = %.17g, Re = %.17g (allowed: eps in (0, 1], "
                "finite Re >= 0)",
                model, b.index ? b.index[k] : static_cast<unsigned>(k), eps, re);
  throw wb::sdk::Failure(msg);
}

// One model class per closure: `Closure` has `static constexpr const char *name` and
// `static double f_hat(double eps, double re)`; its header defines the descriptor
// `particle_model<ClosureModel<Closure>>(WB_STAGE_DRAG, Closure::name, version, doc)`.
template <class Closure>
struct ClosureModel {
  ClosureModel(const wb::sdk::Params &, const wb_host *) {}
  void compute(wb_particle_batch &b) const {
    for (size_t k = 0; k < b.n; ++k) {
      check_input(Closure::name, b, k);
      b.f_hat[k] = Closure::f_hat(b.eps[k], b.re[k]);
    }
  }
};

}  // namespace wb::drag
