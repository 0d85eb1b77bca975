// contact.normal: Hertz elastic sphere contact with the Tsuji et al. (1992) nonlinear
// dashpot, in the form used by LIGGGHTS (normal_model_hertz.h).
#pragma once

#include "contact_math.hpp"
#include "contact_params.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>

namespace wb::contact {

inline constexpr const char *kHertzDoc =
    "Hertz normal contact with Tsuji damping (Hertz 1882; Tsuji, Tanaka & Ishida 1992; "
    "the LIGGGHTS normal_model_hertz form). For overlap delta = -gap > 0, a = sqrt(R* "
    "delta): fn = (4/3) E* a delta + 2 sqrt(5/6) (-beta) sqrt(S_n m_eff) vn, S_n = 2 E* a, "
    "beta = ln e / sqrt(ln^2 e + pi^2) (i.e. F_d = -2 sqrt(5/6) beta sqrt(S_n m_eff) (-vn) "
    "along n, repulsive while approaching); fn = 0 for gap >= 0. E* for two spheres of the "
    "same material: E/(2(1-nu^2)); against a rigid wall: E/(1-nu^2). R* = r_eff (R_i for a "
    "wall). The damping makes the restitution independent of the impact velocity (it is "
    "close to, not exactly, the input e). tensile_clip (default): fn = max(fn, 0). "
    "e_elastic += (8/15) E* sqrt(R*) delta^(5/2). Time scale: the elastic Hertz contact "
    "time of a head-on impact at the reference velocity 1 m/s, t = 2.868 (m_eff^2/(R* E*^2 "
    "v))^(1/5) with m_eff = m_min/2, R* = r_min/2 (Johnson 1985), 20 steps wanted; faster "
    "impacts are shorter (t ~ v^-1/5).";

class Hertz {
 public:
  Hertz(const wb::sdk::Params &p, const wb_host *)
      : e_star_(p.number("youngs_modulus") /
                (2.0 * (1.0 - p.number("poisson_ratio") * p.number("poisson_ratio")))),
        damp_(2.0 * std::sqrt(5.0 / 6.0) * -tsuji_beta(p.number("restitution"))),
        clip_(p.flag("tensile_clip")) {
    if (!(e_star_ > 0.0)) throw wb::sdk::Failure("hertz: youngs_modulus must be > 0");
  }

  void compute(const wb_pair_batch &b) const {
    // a rigid wall takes no part of the deformation: twice the particle pair's E*
    const double e_star = b.is_wall ? 2.0 * e_star_ : e_star_;
    with_energy(b, [&]<bool Energy>() {
      if (clip_)
        run<Energy, true>(b, e_star);
      else
        run<Energy, false>(b, e_star);
    });
  }

  double time_scale(double m_min, double r_min, double *steps_wanted) const {
    if (steps_wanted) *steps_wanted = 20.0;
    const double m_eff = 0.5 * m_min, r_star = 0.5 * r_min, v_ref = 1.0;
    return 2.868 * std::pow(m_eff * m_eff / (r_star * e_star_ * e_star_ * v_ref), 0.2);
  }

 private:
  template <bool Energy, bool Clip>
  void run(const wb_pair_batch &b, double e_star) const {
    const size_t n = b.n;
    const double *__restrict gap = b.gap;
    const double *__restrict vn = b.vn;
    const double *__restrict r_eff = b.r_eff;
    const double *__restrict m_eff = b.m_eff;
    double *__restrict fn = b.fn;
    double *__restrict en = b.e_elastic;
    const double k43 = 4.0 / 3.0 * e_star, two_e = 2.0 * e_star, damp = damp_;
    const double k815 = 8.0 / 15.0 * e_star;
    for (size_t p = 0; p < n; ++p) {
      const double delta = std::max(-gap[p], 0.0);  // zero outside contact: all terms vanish
      const double a = std::sqrt(r_eff[p] * delta);
      double f = k43 * a * delta + damp * std::sqrt(two_e * a * m_eff[p]) * vn[p];
      if constexpr (Clip) f = std::max(f, 0.0);
      fn[p] += f;
      if constexpr (Energy) en[p] += k815 * a * delta * delta;
    }
  }

  double e_star_, damp_;
  bool clip_;
};

inline constexpr wb_param kHertzParams[] = {
    wb::sdk::number("youngs_modulus", "Pa", 0, HUGE_VAL, nullptr,
                    "Young's modulus E of the particle material", true),
    wb::sdk::number("poisson_ratio", "1", 0, 0.5, nullptr, "Poisson ratio nu of the particle material", false,
                    true),
    wb::sdk::number("restitution", "1", 0, 1, nullptr,
                    "restitution e setting the Tsuji dashpot (beta = ln e / sqrt(ln^2 e + pi^2))", true),
    wb::sdk::flag("tensile_clip", "true", kTensileClipDoc),
};

inline constexpr wb_model_desc kHertzModel =
    wb::sdk::pair_model<Hertz>(WB_STAGE_CONTACT_NORMAL, "hertz", "1.0.0", kHertzDoc, kHertzParams);

}  // namespace wb::contact
