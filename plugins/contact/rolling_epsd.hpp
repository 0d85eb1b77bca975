// rolling: elastic-plastic spring-dashpot rolling resistance (EPSD, model C of Ai et al.
// 2011; Iwashita & Oda 1998; Jiang et al. 2005).
#pragma once

#include "contact_math.hpp"
#include "contact_params.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>

namespace wb::contact {

inline constexpr const char *kRollingEpsdDoc =
    "Elastic-plastic spring-dashpot rolling resistance (Ai, Chen, Rotter & Ooi 2011, "
    "model C). History: the elastic rolling torque M_k (3 slots). For a pair in contact "
    "(gap < 0): w = omega_i - omega_j projected onto the tangent plane (rolling only); "
    "rolling stiffness k_r = 2.25 k_n mu_r^2 r_eff^2 (Ai et al. eq. 11, with k_n the "
    "normal stiffness given as a parameter, since this stage does not see the normal "
    "law); M_k is rotated into the tangent plane (magnitude kept), M_k += -k_r w dt, and "
    "limited to |M_k| <= M_m = mu_r r_eff max(fn, 0) (fn accumulated by the earlier "
    "stages). Viscous part M_d = -C_r w with C_r = 2 damping_ratio sqrt(I_r k_r) while "
    "|M_k| < M_m, and 0 at full mobilisation (Ai et al. f = 0). I_r is Ai et al.'s "
    "reduced rolling inertia 1/I_r = 1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2) for solid "
    "spheres (I = 2/5 m r^2) of equal density, written with the batch's m_eff and radii: "
    "I_r = (7/5) m_eff (r_i^3 + r_j^3) r_i^2 r_j^2 / (r_i^5 + r_j^5) (equal spheres: "
    "(7/5) m_eff r_i^2 = (28/5) m_eff r_eff^2); against a wall I_r = (7/5) m_i r_i^2. "
    "Torque on i: M_k + M_d. gap >= 0: no torque, history zeroed. e_elastic += "
    "|M_k|^2/(2 k_r). Walls: friction = wall_friction[j] of the batch when finite, else "
    "wall_friction (null = friction); k_r uses the pair's friction. No time scale is "
    "reported: the rolling half-period pi sqrt(I_r/k_r) is about 1.6/mu_r times the "
    "normal collision time of a linear contact with the same k_n.";

class RollingEpsd {
 public:
  static constexpr size_t kSlots = 3;

  RollingEpsd(const wb::sdk::Params &p, const wb_host *)
      : mu_(p.number("friction")),
        mu_wall_(p.has("wall_friction") ? p.number("wall_friction") : mu_),
        k_n_(p.number("k_n")),
        damping_ratio_(p.number("damping_ratio")) {
    if (!(k_n_ > 0.0)) throw wb::sdk::Failure("rolling_epsd: k_n must be > 0");
  }

  void compute(const wb_pair_batch &b) const {
    if (!b.wrx || !b.wry || !b.wrz) throw wb::sdk::Failure("rolling_epsd: batch carries no rolling velocity");
    with_friction(b, mu_, mu_wall_, [&](auto friction) {
      with_energy(b, [&]<bool Energy>() {
        if (b.is_wall)
          run<Energy, true>(b, friction);
        else
          run<Energy, false>(b, friction);
      });
    });
  }

 private:
  template <bool Energy, bool Wall, class Friction>
  void run(const wb_pair_batch &b, Friction friction) const {
    const size_t n = b.n, stride = b.hist_stride;
    const double dt = b.dt, k225 = 2.25 * k_n_, two_ratio = 2.0 * damping_ratio_;
    const double *__restrict gap = b.gap;
    const double *__restrict nx = b.nx, *__restrict ny = b.ny, *__restrict nz = b.nz;
    const double *__restrict wrx = b.wrx, *__restrict wry = b.wry, *__restrict wrz = b.wrz;
    const double *__restrict rad_i = b.rad_i, *__restrict rad_j = b.rad_j;
    const double *__restrict r_eff = b.r_eff;
    const double *__restrict m_eff = b.m_eff;
    const double *__restrict fn = b.fn;
    double *__restrict tqx = b.tqx, *__restrict tqy = b.tqy, *__restrict tqz = b.tqz;
    double *__restrict en = b.e_elastic;
    double *__restrict hist = b.hist;
    for (size_t p = 0; p < n; ++p) {
      double *__restrict mk = hist + p * stride;
      if (!(gap[p] < 0.0)) {
        mk[0] = mk[1] = mk[2] = 0.0;
        continue;
      }
      const double mu = friction(p), r = r_eff[p];
      const double k_r = k225 * mu * mu * r * r;
      double i_r;
      if constexpr (Wall) {
        i_r = 1.4 * m_eff[p] * rad_i[p] * rad_i[p];
      } else {
        const double ri = rad_i[p], rj = rad_j[p];
        const double ri2 = ri * ri, rj2 = rj * rj;
        i_r = 1.4 * m_eff[p] * (ri2 * ri + rj2 * rj) * ri2 * rj2 / (ri2 * ri2 * ri + rj2 * rj2 * rj);
      }
      const double c_r = two_ratio * std::sqrt(i_r * k_r);
      const double d = wrx[p] * nx[p] + wry[p] * ny[p] + wrz[p] * nz[p];
      const double wx = wrx[p] - d * nx[p], wy = wry[p] - d * ny[p], wz = wrz[p] - d * nz[p];
      double x = mk[0], y = mk[1], z = mk[2];
      rotate_into_plane(x, y, z, nx[p], ny[p], nz[p]);
      x -= k_r * wx * dt;
      y -= k_r * wy * dt;
      z -= k_r * wz * dt;
      const double lim = mu * r * std::max(fn[p], 0.0);
      const double m2 = x * x + y * y + z * z;
      double c = c_r;
      if (m2 > lim * lim) {  // full mobilisation: plastic rolling, no dashpot
        const double s = lim / std::sqrt(m2);
        x *= s;
        y *= s;
        z *= s;
        c = 0.0;
      }
      mk[0] = x;
      mk[1] = y;
      mk[2] = z;
      tqx[p] += x - c * wx;
      tqy[p] += y - c * wy;
      tqz[p] += z - c * wz;
      if constexpr (Energy) en[p] += k_r > 0.0 ? 0.5 * (x * x + y * y + z * z) / k_r : 0.0;
    }
  }

  double mu_, mu_wall_, k_n_, damping_ratio_;
};

inline constexpr wb_param kRollingEpsdParams[] = {
    wb::sdk::number("friction", "1", 0, HUGE_VAL, nullptr,
                    "rolling friction coefficient mu_r (limit torque mu_r r_eff fn), dimensionless"),
    wb::sdk::number("k_n", "N/m", 0, HUGE_VAL, nullptr,
                    "normal contact stiffness used for the rolling stiffness k_r = 2.25 k_n mu_r^2 "
                    "r_eff^2 (Ai et al. 2011); for Hertz use its stiffness at a typical overlap",
                    true),
    wb::sdk::number("damping_ratio", "1", 0, HUGE_VAL, "0.3",
                    "rolling dashpot C_r = 2 damping_ratio sqrt(I_r k_r) (Ai et al. use 0.3)"),
    wb::sdk::number("wall_friction", "1", 0, HUGE_VAL, "null", kWallFrictionDoc),
};

inline constexpr wb_model_desc kRollingEpsdModel =
    wb::sdk::pair_model<RollingEpsd>(WB_STAGE_ROLLING, "rolling_epsd", "1.0.0", kRollingEpsdDoc,
                                     kRollingEpsdParams, WB_FIELD_ROLLING_VELOCITY, RollingEpsd::kSlots);

}  // namespace wb::contact
