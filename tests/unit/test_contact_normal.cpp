// Normal contact laws (linear_spring_dashpot, hertz) against closed forms: force and
// energy values, no range beyond contact, finiteness at extreme inputs, restitution and
// collision time of an integrated head-on collision, Hertz impact peak and duration.
#include "contact_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace {

using contact::Batch;
using contact::Pair;

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 2505.0, kR = 1.5e-3;  // Tang et al. glass beads
const double kMass = contact::sphere_mass(kR, kRho);
const double kMeff = 0.5 * kMass;  // two equal spheres
constexpr double kReff = 0.5 * kR;

double zeta_of(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

double fn_one(const wetbed::ModelInstance &m, const Pair &q, bool wall = false, double *energy = nullptr) {
  Batch b(1, 3, wall);
  b.set_pair(0, q);
  b.run(m);
  if (energy) *energy = b.e_elastic[0];
  return b.fn[0];
}

// ---- linear spring-dashpot -----------------------------------------------------------

TEST(LinearSpringDashpot, ForceEnergyAndClip) {
  const double k = 1000.0, e = 0.7;
  auto clip = contact::make("linear_spring_dashpot", {{"k", k}, {"restitution", e}});
  auto noclip =
      contact::make("linear_spring_dashpot", {{"k", k}, {"restitution", e}, {"tensile_clip", false}});
  const double eta = 2.0 * zeta_of(e) * std::sqrt(k * kMeff);
  const double delta = 1e-4;
  for (double vn : {0.3, 0.0, -0.05, -2.0}) {
    Pair q{.gap = -delta, .vn = vn, .r_eff = kReff, .m_eff = kMeff};
    double en = 0.0;
    const double expect = k * delta + eta * vn;
    EXPECT_NEAR(fn_one(*noclip, q, false, &en), expect, 1e-12 * k * delta) << vn;
    EXPECT_NEAR(en, 0.5 * k * delta * delta, 1e-15);
    EXPECT_NEAR(fn_one(*clip, q), std::max(expect, 0.0), 1e-12 * k * delta) << vn;
  }
  // e = 1: no dashpot at all
  auto elastic = contact::make("linear_spring_dashpot", {{"k", k}, {"restitution", 1.0}});
  EXPECT_DOUBLE_EQ(fn_one(*elastic, {.gap = -delta, .vn = 3.0, .m_eff = kMeff}), k * delta);
}

TEST(LinearSpringDashpot, WallBatchUsesParticleMass) {
  const double k = 1000.0, e = 0.5, delta = 2e-5, vn = 0.4;
  auto m = contact::make("linear_spring_dashpot", {{"k", k}, {"restitution", e}, {"tensile_clip", false}});
  Pair q{.gap = -delta, .vn = vn, .rad_j = 0.0, .r_eff = kR, .m_eff = kMass, .j = 4};
  EXPECT_NEAR(fn_one(*m, q, true), k * delta + 2 * zeta_of(e) * std::sqrt(k * kMass) * vn, 1e-12);
}

TEST(LinearSpringDashpot, TimeScaleIsCollisionTime) {
  // Tang et al. Table 2: k = 1000 N/m, e = 0.97, d = 3 mm, rho = 2505 -> t_c = 4.18e-4 s
  auto m = contact::make("linear_spring_dashpot", {{"k", 1000.0}, {"restitution", 0.97}});
  ASSERT_NE(m->desc().time_scale, nullptr);
  double steps = 0.0;
  const double tc = m->desc().time_scale(m->self(), kMass, kR, &steps);
  const double z = zeta_of(0.97);
  EXPECT_NEAR(tc, kPi / std::sqrt(1000.0 / kMeff * (1 - z * z)), 1e-12);
  EXPECT_NEAR(tc, 4.18e-4, 0.005e-4);
  EXPECT_EQ(steps, 20.0);
}

// ---- Hertz -----------------------------------------------------------------------------

constexpr double kE = 1e8, kNu = 0.3;
const double kEstar = kE / (2.0 * (1.0 - kNu * kNu));

TEST(Hertz, ForceEnergyDampingAndWall) {
  const double e = 0.6, delta = 3e-5;
  auto m = contact::make(
      "hertz", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"restitution", e}, {"tensile_clip", false}});
  const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi);
  for (bool wall : {false, true}) {
    const double es = wall ? kE / (1 - kNu * kNu) : kEstar;
    const double r = wall ? kR : kReff, meff = wall ? kMass : kMeff;
    for (double vn : {0.7, -0.2}) {
      double en = 0.0;
      const double sn = 2.0 * es * std::sqrt(r * delta);
      const double expect = 4.0 / 3.0 * es * std::sqrt(r) * std::pow(delta, 1.5) -
                            2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(sn * meff) * vn;
      const double f = fn_one(
          *m, {.gap = -delta, .vn = vn, .rad_j = wall ? 0.0 : kR, .r_eff = r, .m_eff = meff}, wall, &en);
      EXPECT_NEAR(f, expect, 1e-12 * std::abs(expect)) << wall << " " << vn;
      EXPECT_NEAR(en, 8.0 / 15.0 * es * std::sqrt(r) * std::pow(delta, 2.5),
                  1e-12 * es * std::sqrt(r) * std::pow(delta, 2.5));
    }
  }
}

TEST(Hertz, TensileClip) {
  auto m = contact::make("hertz", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"restitution", 0.1}});
  // strongly separating at small overlap: the dashpot would pull
  EXPECT_EQ(fn_one(*m, {.gap = -1e-7, .vn = -5.0, .r_eff = kReff, .m_eff = kMeff}), 0.0);
  EXPECT_GT(fn_one(*m, {.gap = -1e-5, .vn = 0.0, .r_eff = kReff, .m_eff = kMeff}), 0.0);
}

TEST(Hertz, TimeScaleIsContactTimeAtOneMetrePerSecond) {
  auto m = contact::make("hertz", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"restitution", 0.9}});
  ASSERT_NE(m->desc().time_scale, nullptr);
  double steps = 0.0;
  const double t = m->desc().time_scale(m->self(), kMass, kR, &steps);
  EXPECT_NEAR(t, 2.868 * std::pow(kMeff * kMeff / (kReff * kEstar * kEstar * 1.0), 0.2), 1e-15);
  EXPECT_EQ(steps, 20.0);
}

// ---- invariants of every normal law ---------------------------------------------------

std::vector<std::pair<std::string, nlohmann::json>> normal_laws() {
  std::vector<std::pair<std::string, nlohmann::json>> v;
  for (double e : {1.0, 0.01})
    for (bool clip : {true, false}) {
      v.push_back({"linear_spring_dashpot", {{"k", 1e5}, {"restitution", e}, {"tensile_clip", clip}}});
      v.push_back(
          {"hertz",
           {{"youngs_modulus", 7e10}, {"poisson_ratio", 0.25}, {"restitution", e}, {"tensile_clip", clip}}});
    }
  return v;
}

TEST(NormalLaws, NoForceOutsideContact) {
  for (const auto &[name, params] : normal_laws()) {
    auto m = contact::make(name, params);
    for (double gap : {0.0, 1e-9, 1e-4})
      for (double vn : {-3.0, 0.0, 3.0}) {
        double en = 1.0;
        for (bool wall : {false, true}) {
          EXPECT_EQ(fn_one(*m, {.gap = gap, .vn = vn, .r_eff = kReff, .m_eff = kMeff}, wall, &en), 0.0)
              << name << " gap " << gap;
          EXPECT_EQ(en, 0.0);
        }
      }
  }
}

TEST(NormalLaws, FiniteForExtremeInputsAndNullEnergy) {
  for (const auto &[name, params] : normal_laws()) {
    auto m = contact::make(name, params);
    for (double r : {kR, 1e-9})
      for (double frac : {0.2, 0.9})
        for (double vn : {50.0, -50.0, 0.0}) {
          const double mass = contact::sphere_mass(r, kRho);
          Pair q{.gap = -frac * 2 * r, .vn = vn, .rad_i = r, .rad_j = r, .r_eff = r / 2, .m_eff = mass / 2};
          Batch b(1);
          b.set_pair(0, q);
          b.run(*m);
          EXPECT_TRUE(std::isfinite(b.fn[0]) && std::isfinite(b.e_elastic[0]))
              << name << " r " << r << " frac " << frac << " vn " << vn;
          const double f = b.fn[0];
          b.run(*m, /*with_energy=*/false);  // e_elastic = NULL must be accepted
          EXPECT_EQ(b.fn[0], f);
        }
  }
}

TEST(NormalLaws, SymmetricUnderSwap) {
  // swapping i and j flips n, keeps gap and vn: fn must be identical
  for (const auto &[name, params] : normal_laws()) {
    auto m = contact::make(name, params);
    Batch b(2);
    b.set_pair(0, {.gap = -2e-5,
                   .n = {0.3, -0.4, 0.866},
                   .vn = 0.8,
                   .vt = {0.1, 0.2, 0.1},
                   .r_eff = kReff,
                   .m_eff = kMeff,
                   .i = 3,
                   .j = 7});
    b.set_pair(1, {.gap = -2e-5,
                   .n = {-0.3, 0.4, -0.866},
                   .vn = 0.8,
                   .vt = {-0.1, -0.2, -0.1},
                   .r_eff = kReff,
                   .m_eff = kMeff,
                   .i = 7,
                   .j = 3});
    b.run(*m);
    EXPECT_EQ(b.fn[0], b.fn[1]) << name;
    EXPECT_EQ(b.e_elastic[0], b.e_elastic[1]) << name;
  }
}

// ---- integrated head-on collision -----------------------------------------------------

struct Impact {
  double e = 0.0;        // rebound / impact relative normal velocity
  double t_contact = 0;  // time with gap < 0 (interpolated at both ends)
  double delta_max = 0;  // largest overlap
  double f_max = 0;      // largest normal force
};

// Relative motion of two equal spheres along the normal: m_eff d(vn)/dt = -fn, d(delta)/dt
// = vn. Velocity Verlet; the force at the new position uses the half-step velocity
// advanced by a full explicit half-step (the usual kernel predictor for dashpots).
Impact collide(const wetbed::ModelInstance &m, double v0, double dt, double m_eff = kMeff,
               double r_eff = kReff) {
  Batch b(1, 3, false, dt);
  double delta = 0.0, v = v0, t = 0.0;
  auto force = [&](double d, double vel) {
    b.set_pair(0, {.gap = -d, .vn = vel, .r_eff = r_eff, .m_eff = m_eff});
    b.run(m);
    return b.fn[0];
  };
  // enter the contact from exactly delta = 0
  double f = 0.0;
  Impact out;
  for (long step = 0; step < 100000000; ++step) {
    const double vh = v - 0.5 * dt * f / m_eff;
    const double dnew = delta + dt * vh;
    if (dnew <= 0.0 && step > 0) {  // left the contact during this step: interpolate
      const double frac = delta / (delta - dnew);
      out.t_contact = t + frac * dt;
      out.e = -vh / v0;  // no force acts beyond contact: the half-step velocity is final
      return out;
    }
    const double fnew = force(dnew, vh - 0.5 * dt * f / m_eff);
    v = vh - 0.5 * dt * fnew / m_eff;
    delta = dnew;
    f = fnew;
    t += dt;
    out.delta_max = std::max(out.delta_max, delta);
    out.f_max = std::max(out.f_max, f);
  }
  ADD_FAILURE() << "collision did not end";
  return out;
}

// Damped oscillator x(t) = v0/w e^{-z w0 t} sin(w t): with the clip the contact force
// k x + c x' first vanishes at t* after the maximum; the rebound velocity is x'(t*).
double clipped_restitution(double e) {
  const double z = zeta_of(e), w0 = 1.0, w = w0 * std::sqrt(1 - z * z);
  auto x = [&](double t) { return std::exp(-z * w0 * t) * std::sin(w * t) / w; };
  auto xd = [&](double t) {
    return std::exp(-z * w0 * t) * (std::cos(w * t) - z * w0 / w * std::sin(w * t));
  };
  auto force = [&](double t) { return w0 * w0 * x(t) + 2 * z * w0 * xd(t); };
  if (z == 0.0) return 1.0;
  // maximum: x' = 0 at w t = atan(w/(z w0)); force > 0 there and < 0 at w t = pi
  double lo = std::atan2(w, z * w0) / w, hi = kPi / w;
  EXPECT_GT(force(lo), 0.0);
  EXPECT_LT(force(hi), 0.0);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > 0.0 ? lo : hi) = mid;
  }
  return std::abs(xd(lo));
}

TEST(LinearSpringDashpot, RestitutionAndCollisionTimeWithoutClip) {
  const double k = 1000.0, v0 = 1.0;
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    auto m = contact::make("linear_spring_dashpot", {{"k", k}, {"restitution", e}, {"tensile_clip", false}});
    const double z = zeta_of(e);
    const double tc = kPi / std::sqrt(k / kMeff * (1 - z * z));
    const Impact r = collide(*m, v0, tc / 4000);
    EXPECT_NEAR(r.e, e, 1e-3) << e;
    EXPECT_NEAR(r.t_contact, tc, 1e-3 * tc) << e;
  }
}

TEST(LinearSpringDashpot, RestitutionWithClipFollowsDampedOscillator) {
  const double k = 1000.0, v0 = 1.0;
  // the documented example: input 0.2 gives about 0.32
  EXPECT_NEAR(clipped_restitution(0.2), 0.32, 0.01);
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    auto m = contact::make("linear_spring_dashpot", {{"k", k}, {"restitution", e}});
    const double z = zeta_of(e);
    const double tc = kPi / std::sqrt(k / kMeff * (1 - z * z));
    const Impact r = collide(*m, v0, tc / 4000);
    const double e_eff = clipped_restitution(e);
    EXPECT_NEAR(r.e, e_eff, 1e-3) << e;
    if (e < 1.0) {
      EXPECT_GT(e_eff, e + 1e-3) << "the clip must raise the restitution";
    }
  }
}

TEST(Hertz, ElasticImpactPeakAndDuration) {
  auto m = contact::make("hertz", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"restitution", 1.0}});
  for (double v : {0.5, 2.0}) {
    const double dmax = std::pow(15 * kMeff * v * v / (16 * kEstar * std::sqrt(kReff)), 0.4);
    const double fmax = 4.0 / 3.0 * kEstar * std::sqrt(kReff) * std::pow(dmax, 1.5);
    const double tc = 2.868 * std::pow(kMeff * kMeff / (kReff * kEstar * kEstar * v), 0.2);
    const Impact r = collide(*m, v, tc / 4000);
    EXPECT_NEAR(r.delta_max, dmax, 0.01 * dmax) << v;
    EXPECT_NEAR(r.f_max, fmax, 0.01 * fmax) << v;
    EXPECT_NEAR(r.t_contact, tc, 0.01 * tc) << v;
    EXPECT_NEAR(r.e, 1.0, 1e-3) << v;
  }
}

TEST(Hertz, RestitutionIndependentOfImpactVelocity) {
  // Tsuji damping scales with sqrt(m_eff dF/ddelta): the equation of motion is then
  // self-similar in the impact velocity, so e(v) is constant.
  for (double e : {0.3, 0.8}) {
    for (bool clip : {false, true}) {
      auto m = contact::make(
          "hertz",
          {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"restitution", e}, {"tensile_clip", clip}});
      const double t1 = 2.868 * std::pow(kMeff * kMeff / (kReff * kEstar * kEstar), 0.2);
      const Impact slow = collide(*m, 0.1, t1 * std::pow(0.1, -0.2) / 4000);
      const Impact fast = collide(*m, 5.0, t1 * std::pow(5.0, -0.2) / 4000);
      EXPECT_NEAR(slow.e, fast.e, 2e-3) << e << " clip " << clip;
      EXPECT_LT(slow.e, 1.0);
      std::printf("hertz input e %.2f clip %d: measured e %.6f (v = 0.1), %.6f (v = 5)\n", e, clip ? 1 : 0,
                  slow.e, fast.e);
    }
  }
}

}  // namespace
