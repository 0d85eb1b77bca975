// contact.tangential: Mindlin no-slip tangential stiffness in incremental form with a
// Coulomb limit, the tangential partner of `hertz` (Mindlin 1949; Di Renzo & Di Maio
// 2004 "no-slip" model; LIGGGHTS tangential_model_history with Hertz-Mindlin stiffness).
#pragma once

#include "contact_math.hpp"
#include "contact_params.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wb::contact {

inline constexpr const char *kMindlinDoc =
    "Mindlin tangential contact, incremental no-slip form (Mindlin 1949; Di Renzo & Di "
    "Maio 2004; LIGGGHTS Hertz-Mindlin). History: the tangential elastic force F_e (3 "
    "slots). For a pair in contact (gap < 0), a = sqrt(R* delta): k_t = 8 G* a with "
    "G = E/(2(1+nu)), G* = G/(2(2-nu)) = E/(4(2-nu)(1+nu)) for two spheres of the same "
    "material and G/(2-nu) against a rigid wall. F_e is rotated into the current tangent "
    "plane (magnitude kept), F_e += -k_t vt dt; damping F_d = -2 sqrt(5/6) (-beta) "
    "sqrt(S_t m_eff) vt, S_t = k_t, beta = ln e / sqrt(ln^2 e + pi^2) (Tsuji form); "
    "F_t = F_e + F_d. Coulomb limit mu max(fn, 0) with fn the normal force accumulated so "
    "far (normal and cohesion stages): if |F_t| > mu fn, F_t = mu fn F_t/|F_t| and the "
    "stored force becomes F_e = F_t - F_d, consistent with the limited force (as in "
    "coulomb_history). The stored force is not rescaled when k_t changes with the overlap "
    "(the simple incremental form, no Mindlin-Deresiewicz unloading). gap >= 0: no force, "
    "history zeroed. Walls: friction = wall_friction[j] of the batch when finite, else "
    "wall_friction (null = friction). e_elastic += |F_e|^2/(2 k_t). Time scale: pi "
    "sqrt(m_t/k_t) with m_t = (2/7) m_eff (solid spheres), k_t at the peak overlap of a "
    "1 m/s Hertz impact of two smallest particles (m_eff = m_min/2, R* = r_min/2), 20 "
    "steps wanted.";

class Mindlin {
 public:
  static constexpr size_t kSlots = 3;

  Mindlin(const wb::sdk::Params &p, const wb_host *)
      : e_(p.number("youngs_modulus")),
        nu_(p.number("poisson_ratio")),
        g_star_(e_ / (4.0 * (2.0 - nu_) * (1.0 + nu_))),
        damp_(2.0 * std::sqrt(5.0 / 6.0) * -tsuji_beta(p.number("restitution"))),
        mu_(p.number("friction")),
        mu_wall_(p.has("wall_friction") ? p.number("wall_friction") : mu_) {
    if (!(e_ > 0.0)) throw wb::sdk::Failure("mindlin: youngs_modulus must be > 0");
  }

  void compute(const wb_pair_batch &b) const {
    const double g_star = b.is_wall ? 2.0 * g_star_ : g_star_;  // rigid wall: G/(2-nu)
    with_friction(b, mu_, mu_wall_, [&](auto friction) {
      with_energy(b, [&]<bool Energy>() { run<Energy>(b, friction, g_star); });
    });
  }

  double time_scale(double m_min, double r_min, double *steps_wanted) const {
    if (steps_wanted) *steps_wanted = 20.0;
    const double m_eff = 0.5 * m_min, r_star = 0.5 * r_min, v_ref = 1.0;
    const double e_star = e_ / (2.0 * (1.0 - nu_ * nu_));
    const double delta_max =
        std::pow(15.0 * m_eff * v_ref * v_ref / (16.0 * e_star * std::sqrt(r_star)), 0.4);
    const double k_t = 8.0 * g_star_ * std::sqrt(r_star * delta_max);
    return std::numbers::pi * std::sqrt((2.0 / 7.0) * m_eff / k_t);
  }

 private:
  template <bool Energy, class Friction>
  void run(const wb_pair_batch &b, Friction friction, double g_star) const {
    const size_t n = b.n, stride = b.hist_stride;
    const double dt = b.dt, eight_g = 8.0 * g_star, damp = damp_;
    const double *__restrict gap = b.gap;
    const double *__restrict nx = b.nx, *__restrict ny = b.ny, *__restrict nz = b.nz;
    const double *__restrict vtx = b.vtx, *__restrict vty = b.vty, *__restrict vtz = b.vtz;
    const double *__restrict r_eff = b.r_eff;
    const double *__restrict m_eff = b.m_eff;
    const double *__restrict fn = b.fn;
    double *__restrict ftx = b.ftx, *__restrict fty = b.fty, *__restrict ftz = b.ftz;
    double *__restrict en = b.e_elastic;
    double *__restrict hist = b.hist;
    for (size_t p = 0; p < n; ++p) {
      double *__restrict fe = hist + p * stride;
      if (!(gap[p] < 0.0)) {
        fe[0] = fe[1] = fe[2] = 0.0;
        continue;
      }
      const double k_t = eight_g * std::sqrt(r_eff[p] * -gap[p]);
      double x = fe[0], y = fe[1], z = fe[2];
      rotate_into_plane(x, y, z, nx[p], ny[p], nz[p]);
      x -= k_t * vtx[p] * dt;
      y -= k_t * vty[p] * dt;
      z -= k_t * vtz[p] * dt;
      const double eta = damp * std::sqrt(k_t * m_eff[p]);
      const double dx = -eta * vtx[p], dy = -eta * vty[p], dz = -eta * vtz[p];
      double fx = x + dx, fy = y + dy, fz = z + dz;
      const double lim = friction(p) * std::max(fn[p], 0.0);
      const double f2 = fx * fx + fy * fy + fz * fz;
      if (f2 > lim * lim) {
        const double s = lim / std::sqrt(f2);
        fx *= s;
        fy *= s;
        fz *= s;
        x = fx - dx;
        y = fy - dy;
        z = fz - dz;
      }
      fe[0] = x;
      fe[1] = y;
      fe[2] = z;
      ftx[p] += fx;
      fty[p] += fy;
      ftz[p] += fz;
      if constexpr (Energy) en[p] += 0.5 * (x * x + y * y + z * z) / k_t;
    }
  }

  double e_, nu_, g_star_, damp_, mu_, mu_wall_;
};

inline constexpr wb_param kMindlinParams[] = {
    wb::sdk::number("youngs_modulus", "Pa", 0, HUGE_VAL, nullptr,
                    "Young's modulus E of the particle material (use the normal law's value)", true),
    wb::sdk::number("poisson_ratio", "1", 0, 0.5, nullptr, "Poisson ratio nu of the particle material", false,
                    true),
    wb::sdk::number("friction", "1", 0, HUGE_VAL, nullptr,
                    "Coulomb sliding friction coefficient between particles"),
    wb::sdk::number("wall_friction", "1", 0, HUGE_VAL, "null", kWallFrictionDoc),
    wb::sdk::number("restitution", "1", 0, 1, nullptr,
                    "restitution e setting the tangential Tsuji dashpot (S_t = 8 G* sqrt(R* delta))", true),
};

inline constexpr wb_model_desc kMindlinModel = wb::sdk::pair_model<Mindlin>(
    WB_STAGE_CONTACT_TANGENTIAL, "mindlin", "1.0.0", kMindlinDoc, kMindlinParams, 0, Mindlin::kSlots);

}  // namespace wb::contact
