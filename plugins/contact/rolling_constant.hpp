// rolling: constant directional rolling resistance torque (model type A of Ai et al.
// 2011; Zhou et al. 1999 form with the contact normal force).
#pragma once

#include "contact_math.hpp"
#include "contact_params.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>

namespace wb::contact {

inline constexpr const char *kRollingConstantDoc =
    "Constant directional rolling resistance (Ai, Chen, Rotter & Ooi 2011, model A). For "
    "a pair in contact (gap < 0): w = omega_i - omega_j projected onto the tangent plane "
    "(rolling only, the twisting part along n is left alone), torque on i "
    "tq = -mu_r r_eff max(fn, 0) w/|w|, zero when |w| < 1e-10 rad/s (no direction). fn is "
    "the normal force accumulated by the earlier stages. The torque does not vanish as "
    "w -> 0, so a pair at rest chatters: the torque flips sign every step around w = 0 "
    "and never holds a static rolling moment; use rolling_epsd (elastic-plastic spring-"
    "dashpot) for packings at rest. Walls: friction = wall_friction[j] of the batch when "
    "finite, else wall_friction (null = friction).";

// Below this relative rolling speed the direction of w is round-off: no torque.
inline constexpr double kRollingOmegaTiny = 1e-10;  // rad/s

class RollingConstant {
 public:
  RollingConstant(const wb::sdk::Params &p, const wb_host *)
      : mu_(p.number("friction")), mu_wall_(p.has("wall_friction") ? p.number("wall_friction") : mu_) {}

  void compute(const wb_pair_batch &b) const {
    if (!b.wrx || !b.wry || !b.wrz)
      throw wb::sdk::Failure("rolling_constant: batch carries no rolling velocity");
    with_friction(b, mu_, mu_wall_, [&](auto friction) { run(b, friction); });
  }

 private:
  template <class Friction>
  void run(const wb_pair_batch &b, Friction friction) const {
    const size_t n = b.n;
    const double *__restrict gap = b.gap;
    const double *__restrict nx = b.nx, *__restrict ny = b.ny, *__restrict nz = b.nz;
    const double *__restrict wrx = b.wrx, *__restrict wry = b.wry, *__restrict wrz = b.wrz;
    const double *__restrict r_eff = b.r_eff;
    const double *__restrict fn = b.fn;
    double *__restrict tqx = b.tqx, *__restrict tqy = b.tqy, *__restrict tqz = b.tqz;
    constexpr double tiny2 = kRollingOmegaTiny * kRollingOmegaTiny;
    for (size_t p = 0; p < n; ++p) {
      const double d = wrx[p] * nx[p] + wry[p] * ny[p] + wrz[p] * nz[p];
      const double wx = wrx[p] - d * nx[p], wy = wry[p] - d * ny[p], wz = wrz[p] - d * nz[p];
      const double w2 = wx * wx + wy * wy + wz * wz;
      const bool active = gap[p] < 0.0 && w2 > tiny2;
      const double m = friction(p) * r_eff[p] * std::max(fn[p], 0.0);
      const double s = active ? -m / std::sqrt(w2) : 0.0;
      tqx[p] += s * wx;
      tqy[p] += s * wy;
      tqz[p] += s * wz;
    }
  }

  double mu_, mu_wall_;
};

inline constexpr wb_param kRollingConstantParams[] = {
    wb::sdk::number("friction", "1", 0, HUGE_VAL, nullptr,
                    "rolling friction coefficient mu_r (torque mu_r r_eff fn), dimensionless"),
    wb::sdk::number("wall_friction", "1", 0, HUGE_VAL, "null", kWallFrictionDoc),
};

inline constexpr wb_model_desc kRollingConstantModel =
    wb::sdk::pair_model<RollingConstant>(WB_STAGE_ROLLING, "rolling_constant", "1.0.0", kRollingConstantDoc,
                                         kRollingConstantParams, WB_FIELD_ROLLING_VELOCITY, 0);

}  // namespace wb::contact
