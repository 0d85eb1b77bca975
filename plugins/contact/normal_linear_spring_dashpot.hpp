// contact.normal: linear spring-dashpot (Cundall & Strack 1979; Tsuji et al. 1992 for
// the damping-restitution relation; Tang et al. 2017 Table 2 use it with k = 1000 N/m).
#pragma once

#include "contact_math.hpp"
#include "contact_params.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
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

inline constexpr const char *kLinearSpringDashpotWetDoc =
    "Linear spring-dashpot normal contact with wet restitution: as linear_spring_dashpot "
    "(fn = k delta + eta_n vn, eta_n = 2 zeta sqrt(k m_eff), tensile_clip as there), but "
    "for a pair holding a liquid bridge (bridge_volume > 0) the restitution is "
    "e_wet = e_dry exp(-St_c/St), St = m_eff v_impact / (6 pi mu r_eff^2) (Stokes number "
    "of the approach; r_eff = R_i R_j/(R_i + R_j), R_i for a wall), so zeta = -ln e_wet / "
    "sqrt(pi^2 + ln^2 e_wet) (slow impacts tend to critical damping, zeta -> 1). v_impact "
    "is vn at the first step in contact, kept in history slot 0 until the surfaces part. "
    "Dry pairs behave exactly as linear_spring_dashpot. This models the viscous loss of "
    "the bridge as a restitution: do NOT also give the cohesion law a viscosity > 0 (its "
    "lubrication force removes the same energy; the two would count it twice).";

// Wet = false is `linear_spring_dashpot`; Wet = true `linear_spring_dashpot_wet` (same
// loop, the damping ratio of a wet pair from its Stokes number; a dry scene keeps the
// dry instantiation and pays nothing).
template <bool Wet>
class LinearSpringDashpotModel {
 public:
  static constexpr size_t kSlots = Wet ? 1 : 0;  // impact speed of the current contact

  LinearSpringDashpotModel(const wb::sdk::Params &p, const wb_host *)
      : k_(p.number("k")),
        zeta_(damping_ratio_from_restitution(p.number("restitution"))),
        clip_(p.flag("tensile_clip")) {
    if (!(k_ > 0.0)) throw wb::sdk::Failure("linear_spring_dashpot: k must be > 0");
    if constexpr (Wet) {
      minus_ln_e_dry_ = -std::log(p.number("restitution"));
      critical_stokes_ = p.number("critical_stokes");
      six_pi_mu_ = 6.0 * std::numbers::pi * p.number("viscosity");
    }
  }

  void compute(const wb_pair_batch &b) const {
    if constexpr (Wet) {
      if (!b.bridge_volume || !b.hist)
        throw wb::sdk::Failure(
            "linear_spring_dashpot_wet: the host passed no bridge_volume or history "
            "(the model declares WB_FIELD_BRIDGE and one history slot)");
    }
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
  // Damping ratio of pair p: the dry one, or for a bridged pair the one of e_wet. Written
  // with selects instead of branches (contact starts and ends are unpredictable).
  double wet_damping_ratio(const wb_pair_batch &b, size_t p) const {
    double *h = b.hist + p * b.hist_stride;
    const bool apart = b.gap[p] >= 0.0;  // apart: the next contact is a new impact
    const double first = std::max(b.vn[p], std::numeric_limits<double>::min());
    const double v_impact = apart ? 0.0 : (h[0] == 0.0 ? first : h[0]);
    h[0] = v_impact;
    const bool wet = !apart && b.bridge_volume[p] > 0.0;
    const double r = b.r_eff[p];
    // St_c / St = St_c 6 pi mu r_eff^2 / (m_eff v_impact); -ln e_wet = -ln e_dry + St_c/St
    const double inv_stokes = six_pi_mu_ * r * r / (b.m_eff[p] * (wet ? v_impact : 1.0));
    // capped so that L^2 stays finite: zeta = L / sqrt(L^2 + pi^2) -> 1 for slow impacts
    const double L = std::min(minus_ln_e_dry_ + (wet ? critical_stokes_ * inv_stokes : 0.0), 1e150);
    return L / std::sqrt(L * L + std::numbers::pi * std::numbers::pi);
  }

  template <bool Energy, bool Clip>
  void run(const wb_pair_batch &b) const {
    const size_t n = b.n;
    const double *__restrict gap = b.gap;
    const double *__restrict vn = b.vn;
    const double *__restrict m_eff = b.m_eff;
    double *__restrict fn = b.fn;
    double *__restrict en = b.e_elastic;
    const double k = k_, sqrt_k = std::sqrt(k_);
    for (size_t p = 0; p < n; ++p) {
      double zeta = zeta_;
      if constexpr (Wet) zeta = wet_damping_ratio(b, p);
      const double delta = std::max(-gap[p], 0.0);
      const double in = gap[p] < 0.0 ? 1.0 : 0.0;
      double f = in * (k * delta + 2.0 * zeta * sqrt_k * std::sqrt(m_eff[p]) * vn[p]);
      if constexpr (Clip) f = std::max(f, 0.0);
      fn[p] += f;
      if constexpr (Energy) en[p] += 0.5 * k * delta * delta;
    }
  }

  double k_, zeta_;
  bool clip_;
  double minus_ln_e_dry_ = 0.0, critical_stokes_ = 0.0, six_pi_mu_ = 0.0;
};

using LinearSpringDashpot = LinearSpringDashpotModel<false>;
using LinearSpringDashpotWet = LinearSpringDashpotModel<true>;

inline constexpr wb_param kLinearSpringDashpotParams[] = {
    wb::sdk::number("k", "N/m", 0, HUGE_VAL, nullptr, "normal spring stiffness", true),
    wb::sdk::number("restitution", "1", 0, 1, nullptr,
                    "normal coefficient of restitution e of a binary collision (exact without the "
                    "tensile clip); sets the dashpot via zeta = -ln e / sqrt(pi^2 + ln^2 e)",
                    true),
    wb::sdk::flag("tensile_clip", "true", kTensileClipDoc),
};

inline constexpr wb_model_desc kLinearSpringDashpotModel =
    wb::sdk::pair_model<LinearSpringDashpot>(WB_STAGE_CONTACT_NORMAL, "linear_spring_dashpot", "1.0.0",
                                             kLinearSpringDashpotDoc, kLinearSpringDashpotParams);

inline constexpr wb_param kLinearSpringDashpotWetParams[] = {
    wb::sdk::number("k", "N/m", 0, HUGE_VAL, nullptr, "normal spring stiffness", true),
    wb::sdk::number("restitution", "1", 0, 1, nullptr,
                    "dry restitution e_dry (pairs without a liquid bridge; wet pairs get "
                    "e_dry exp(-St_c/St))",
                    true),
    wb::sdk::flag("tensile_clip", "true", kTensileClipDoc),
    wb::sdk::number("viscosity", "Pa s", 0, HUGE_VAL, nullptr,
                    "liquid viscosity mu of the Stokes number St = m_eff v_impact/(6 pi mu r_eff^2); "
                    "leave the cohesion law's own viscosity at 0 (no double counting)",
                    true),
    wb::sdk::number("critical_stokes", "1", 0, HUGE_VAL, "10",
                    "St_c of e_wet = e_dry exp(-St_c/St): of order 10, below which wet pairs "
                    "hardly rebound (docs/closures.md)"),
};

inline constexpr wb_model_desc kLinearSpringDashpotWetModel = wb::sdk::pair_model<LinearSpringDashpotWet>(
    WB_STAGE_CONTACT_NORMAL, "linear_spring_dashpot_wet", "1.0.0", kLinearSpringDashpotWetDoc,
    kLinearSpringDashpotWetParams, WB_FIELD_BRIDGE, LinearSpringDashpotWet::kSlots);

}  // namespace wb::contact
