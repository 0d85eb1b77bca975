// contact.normal: linear spring-dashpot (Cundall & Strack 1979; Tsuji et al. 1992 for
// the damping-restitution relation; Tang et al. 2017 Table 2 use it with k = 1000 N/m).
#pragma once

#include "contact_math.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wb::contact {

inline constexpr const char *kLinearSpringDashpotDoc =
    "Linear spring-dashpot normal contact (Cundall & Strack 1979). For overlap "
    "delta = -gap > 0: fn = k delta + eta_n vn, eta_n = 2 zeta sqrt(k m_eff), "
    "zeta = -ln e / sqrt(pi^2 + ln^2 e) (e = 1 gives zeta = 0); fn = 0 for gap >= 0 "
    "(no range beyond contact). With tensile_clip (default) fn = max(fn, 0): the dashpot "
    "cannot pull, so the contact ends early with a higher effective restitution than the "
    "input (input 0.2 gives about 0.32; the exact value follows from the damped "
    "oscillator, see tests); without the clip the input restitution is exact but the "
    "dashpot pulls the particles together at the end of the contact. Stored energy "
    "e_elastic += k delta^2 / 2. Time scale: t_c = pi / sqrt(k/m_eff - (eta_n/(2 m_eff))^2) "
    "with m_eff = m_min/2 (two smallest particles), 20 steps wanted per t_c (Tang et al. "
    "2017 use t_c/21, MFiX defaults to t_c/50). Walls: r_eff = R_i, m_eff = m_i.";

class LinearSpringDashpot {
 public:
  LinearSpringDashpot(const wb::sdk::Params &p, const wb_host *)
      : k_(p.number("k")),
        zeta_(damping_ratio_from_restitution(p.number("restitution"))),
        clip_(p.flag("tensile_clip")) {
    if (!(k_ > 0.0)) throw wb::sdk::Failure("linear_spring_dashpot: k must be > 0");
  }

  void compute(const wb_pair_batch &b) const {
    with_energy(b, [&]<bool Energy>() {
      if (clip_)
        run<Energy, true>(b);
      else
        run<Energy, false>(b);
    });
  }

  double time_scale(double m_min, double /*r_min*/, double *steps_wanted) const {
    if (steps_wanted) *steps_wanted = 20.0;
    const double m_eff = 0.5 * m_min;
    // eta/(2 m_eff) = zeta sqrt(k/m_eff), hence omega_d = sqrt(k/m_eff) sqrt(1 - zeta^2)
    return std::numbers::pi / (std::sqrt(k_ / m_eff) * std::sqrt(1.0 - zeta_ * zeta_));
  }

 private:
  template <bool Energy, bool Clip>
  void run(const wb_pair_batch &b) const {
    const size_t n = b.n;
    const double *__restrict gap = b.gap;
    const double *__restrict vn = b.vn;
    const double *__restrict m_eff = b.m_eff;
    double *__restrict fn = b.fn;
    double *__restrict en = b.e_elastic;
    const double k = k_, two_zeta_sqrt_k = 2.0 * zeta_ * std::sqrt(k_);
    for (size_t p = 0; p < n; ++p) {
      const double delta = std::max(-gap[p], 0.0);
      const double in = gap[p] < 0.0 ? 1.0 : 0.0;
      double f = in * (k * delta + two_zeta_sqrt_k * std::sqrt(m_eff[p]) * vn[p]);
      if constexpr (Clip) f = std::max(f, 0.0);
      fn[p] += f;
      if constexpr (Energy) en[p] += 0.5 * k * delta * delta;
    }
  }

  double k_, zeta_;
  bool clip_;
};

}  // namespace wb::contact
