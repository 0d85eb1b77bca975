// contact.tangential: linear tangential spring with history and Coulomb limit
// (Cundall & Strack 1979; the LIGGGHTS/LAMMPS "history" tangential model; Tang et al.
// 2017 Table 2: k_t = 286 N/m = 2/7 k_n).
#pragma once

#include "contact_math.hpp"
#include "contact_params.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <cmath>
#include <numbers>

namespace wb::contact {

inline constexpr const char *kCoulombHistoryDoc =
    "Linear tangential spring with history and Coulomb limit (Cundall & Strack 1979). "
    "History: the spring displacement vector xi (3 slots). Each step, for a pair in "
    "contact (gap < 0): xi is rotated into the current tangent plane (xi -= (xi.n) n) and "
    "rescaled to its previous magnitude; xi += vt dt; F_t = -k xi - eta_t vt with "
    "eta_t = 2 damping_ratio sqrt(k m_eff). Coulomb limit mu max(fn, 0), fn = the normal "
    "force accumulated so far in this batch (contact.normal and cohesion ran before): if "
    "|F_t| > mu fn then F_t = mu fn F_t/|F_t| and xi = -(F_t + eta_t vt)/k, so the stored "
    "spring is consistent with the limited force. Pairs in range but not touching "
    "(gap >= 0) get no force and their history is zeroed. Walls: friction = "
    "wall_friction[j] of the batch when finite, else the parameter wall_friction (null = "
    "friction). e_elastic += k |xi|^2 / 2. Time scale: pi sqrt(m_t/k) with m_t = "
    "(2/7) m_eff, the tangential inertia of two solid spheres (rotation included), "
    "m_eff = m_min/2, 20 steps wanted.";

class CoulombHistory {
 public:
  static constexpr size_t kSlots = 3;

  CoulombHistory(const wb::sdk::Params &p, const wb_host *)
      : k_(p.number("k")),
        mu_(p.number("friction")),
        mu_wall_(p.has("wall_friction") ? p.number("wall_friction") : mu_),
        damping_ratio_(p.number("damping_ratio")) {
    if (!(k_ > 0.0)) throw wb::sdk::Failure("coulomb_history: k must be > 0");
  }

  void compute(const wb_pair_batch &b) const {
    with_friction(b, mu_, mu_wall_,
                  [&](auto friction) { with_energy(b, [&]<bool Energy>() { run<Energy>(b, friction); }); });
  }

  double time_scale(double m_min, double /*r_min*/, double *steps_wanted) const {
    if (steps_wanted) *steps_wanted = 20.0;
    const double m_t = (2.0 / 7.0) * 0.5 * m_min;
    return std::numbers::pi * std::sqrt(m_t / k_);
  }

 private:
  template <bool Energy, class Friction>
  void run(const wb_pair_batch &b, Friction friction) const {
    const size_t n = b.n, stride = b.hist_stride;
    const double dt = b.dt, k = k_, inv_k = 1.0 / k_;
    const double two_ratio_sqrt_k = 2.0 * damping_ratio_ * std::sqrt(k_);
    const double *__restrict gap = b.gap;
    const double *__restrict nx = b.nx, *__restrict ny = b.ny, *__restrict nz = b.nz;
    const double *__restrict vtx = b.vtx, *__restrict vty = b.vty, *__restrict vtz = b.vtz;
    const double *__restrict m_eff = b.m_eff;
    const double *__restrict fn = b.fn;
    double *__restrict ftx = b.ftx, *__restrict fty = b.fty, *__restrict ftz = b.ftz;
    double *__restrict en = b.e_elastic;
    double *__restrict hist = b.hist;
    double last_m = -1.0, eta_last = 0.0;
    for (size_t p = 0; p < n; ++p) {
      double *__restrict xi = hist + p * stride;
      if (!(gap[p] < 0.0)) {  // in range of a longer-range stage but not touching
        xi[0] = xi[1] = xi[2] = 0.0;
        continue;
      }
      double x = xi[0], y = xi[1], z = xi[2];
      rotate_into_plane(x, y, z, nx[p], ny[p], nz[p]);
      x += vtx[p] * dt;
      y += vty[p] * dt;
      z += vtz[p] * dt;
      // sqrt(m_eff) changes only between particle sizes: reuse it (a monodisperse bed
      // takes the sqrt once per batch)
      if (m_eff[p] != last_m) {
        last_m = m_eff[p];
        eta_last = two_ratio_sqrt_k * std::sqrt(last_m);
      }
      const double eta = eta_last;
      double fx = -k * x - eta * vtx[p];
      double fy = -k * y - eta * vty[p];
      double fz = -k * z - eta * vtz[p];
      const double lim = friction(p) * std::max(fn[p], 0.0);
      const double f2 = fx * fx + fy * fy + fz * fz;
      if (f2 > lim * lim) {  // sliding: the force sits on the Coulomb cone
        const double s = lim / std::sqrt(f2);
        fx *= s;
        fy *= s;
        fz *= s;
        x = -(fx + eta * vtx[p]) * inv_k;
        y = -(fy + eta * vty[p]) * inv_k;
        z = -(fz + eta * vtz[p]) * inv_k;
      }
      xi[0] = x;
      xi[1] = y;
      xi[2] = z;
      ftx[p] += fx;
      fty[p] += fy;
      ftz[p] += fz;
      if constexpr (Energy) en[p] += 0.5 * k * (x * x + y * y + z * z);
    }
  }

  double k_, mu_, mu_wall_, damping_ratio_;
};

inline constexpr wb_param kCoulombHistoryParams[] = {
    wb::sdk::number("k", "N/m", 0, HUGE_VAL, nullptr,
                    "tangential spring stiffness (2/7 of the normal one matches the normal and "
                    "tangential periods of solid spheres)",
                    true),
    wb::sdk::number("friction", "1", 0, HUGE_VAL, nullptr,
                    "Coulomb sliding friction coefficient between particles"),
    wb::sdk::number("wall_friction", "1", 0, HUGE_VAL, "null",
                    "Coulomb friction against walls; null: same as friction. A wall's own "
                    "friction in the scene overrides it"),
    wb::sdk::number("damping_ratio", "1", 0, HUGE_VAL, "0",
                    "tangential dashpot eta_t = 2 damping_ratio sqrt(k m_eff); 0: no dashpot"),
};

inline constexpr wb_model_desc kCoulombHistoryModel =
    wb::sdk::pair_model<CoulombHistory>(WB_STAGE_CONTACT_TANGENTIAL, "coulomb_history", "1.0.0",
                                        kCoulombHistoryDoc, kCoulombHistoryParams, 0, CoulombHistory::kSlots);

}  // namespace wb::contact
