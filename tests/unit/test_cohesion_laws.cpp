// Capillary laws of libwetbed_cohesion.so through the loaded plugin, against the source
// formulas written out here (Tang et al. 2017 Eq. 8/9 for Rabinovich, Willett 2000, the
// Mikami/Soulie fit, Weigert & Ripperger): values at several gaps and volumes,
// particle-particle (equal and unequal radii) and particle-wall, S = 0 and S -> 0+, just
// below and beyond the rupture distance, monotone decrease, physical bounds, i <-> j
// symmetry, Newton's third law, deep overlap, rupture criteria. The per-law suite
// (Cohesion/EveryLaw) runs for every cohesion model the registry lists in
// libwetbed_cohesion.so; a law without an entry in kFixtures fails, named.
#include "model_fixtures.hpp"
#include "test_cohesion_support.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

namespace {

using cohesion::BridgeBatch;
using contact::Pair;

constexpr double kPi = std::numbers::pi;
constexpr double kGamma = 0.072;  // water
constexpr double kRp = 1.5e-3;    // Tang et al.: 3 mm glass beads
constexpr double kMinGap = 1e-5;  // the default clamp
const double kMass = contact::sphere_mass(kRp, 2505.0);

double rad(double deg) { return deg * kPi / 180.0; }

// ---- the source formulas, written independently of the plugin ------------------------

// Tang Eq. 8 (equal spheres of radius R): d from Rabinovich eq. 20, phi = sqrt(2d/R).
double tang_eq8(double R, double S, double V, double th) {
  const double d = S > 0 ? 0.5 * S * (-1.0 + std::sqrt(1.0 + 2.0 * V / (kPi * R * S * S)))
                         : std::sqrt(V / (2.0 * kPi * R));
  const double phi = std::sqrt(2.0 * d / R);
  return 2.0 * kPi * kGamma * R * std::cos(th) / (S / (2.0 * d) + 1.0) +
         2.0 * kPi * kGamma * R * std::sin(phi) * std::sin(phi + th);
}
// Tang Eq. 9 (sphere of radius R on a wall): d = -S + sqrt(S^2 + V/(pi R)).
double tang_eq9(double R, double S, double V, double th) {
  const double d = -S + std::sqrt(S * S + V / (kPi * R));
  const double phi = std::sqrt(2.0 * d / R);
  return 4.0 * kPi * kGamma * R * std::cos(th) / (S / d + 1.0) +
         2.0 * kPi * kGamma * R * std::sin(phi) * std::sin(phi + th);
}
// Unequal spheres: Derjaguin radius R = 2 R1 R2/(R1 + R2) in the meniscus term, filling
// angle on the smaller sphere (the plugin's documented convention).
double rabinovich_unequal(double r1, double r2, double S, double V, double th) {
  const double R = 2.0 * r1 * r2 / (r1 + r2), rs = std::min(r1, r2);
  const double d = S > 0 ? 0.5 * S * (-1.0 + std::sqrt(1.0 + 2.0 * V / (kPi * R * S * S)))
                         : std::sqrt(V / (2.0 * kPi * R));
  const double a = std::sqrt(2.0 * R * d) / rs;
  return 2.0 * kPi * kGamma * R * std::cos(th) / (1.0 + S / (2.0 * d)) +
         2.0 * kPi * kGamma * rs * std::sin(a) * std::sin(a + th);
}
double lambert_ref(double R, double S, double V, double th) {
  const double d = S > 0 ? 0.5 * S * (-1.0 + std::sqrt(1.0 + 2.0 * V / (kPi * R * S * S)))
                         : std::sqrt(V / (2.0 * kPi * R));
  return 2.0 * kPi * kGamma * R * std::cos(th) / (1.0 + S / (2.0 * d));
}
double willett_ref(double R, double S, double V, double th) {
  const double s = 0.5 * S / std::sqrt(V / R);
  return 2.0 * kPi * R * kGamma * std::cos(th) / (1.0 + 2.1 * s + 10.0 * s * s);
}
// Willett 2000 regression (appendix coefficients, theta in radians).
double willett_regression_ref(double R, double S, double V, double t) {
  const double L = std::log(V / (R * R * R)), t2 = t * t;
  const double f1 = (-0.44507 + 0.050832 * t - 1.1466 * t2) + (-0.1119 - 0.000411 * t - 0.1490 * t2) * L +
                    (-0.012101 - 0.0036456 * t - 0.01255 * t2) * L * L +
                    (-0.0005 - 0.0003505 * t - 0.00029076 * t2) * L * L * L;
  const double f2 = (1.9222 - 0.57473 * t - 1.2918 * t2) + (-0.0668 - 0.1201 * t - 0.22574 * t2) * L +
                    (-0.0013375 - 0.0068988 * t - 0.01137 * t2) * L * L;
  const double f3 = (1.268 - 0.01396 * t - 0.23566 * t2) + (0.198 + 0.092 * t - 0.06418 * t2) * L +
                    (0.02232 + 0.02238 * t - 0.009853 * t2) * L * L +
                    (0.0008585 + 0.001318 * t - 0.00053 * t2) * L * L * L;
  const double f4 = (-0.010703 + 0.073776 * t - 0.34742 * t2) + (0.03345 + 0.04543 * t - 0.09056 * t2) * L +
                    (0.0018574 + 0.004456 * t - 0.006257 * t2) * L * L;
  const double ls = std::log(0.5 * S * std::sqrt(R / V));
  return 2.0 * kPi * R * kGamma * std::exp(f1 - f2 * std::exp(f3 * ls + f4 * ls * ls));
}
double soulie_ref(double r1, double r2, double S, double V, double th) {
  const double big = std::max(r1, r2), Vs = V / (big * big * big), L = std::log(Vs);
  const double a = -1.1 * std::pow(Vs, -0.53);
  const double b = (-0.148 * L - 0.96) * th * th - 0.0082 * L + 0.48;
  const double c = 0.0018 * L + 0.078;
  return kPi * kGamma * std::sqrt(r1 * r2) * (c + std::exp(a * S / big + b));
}
double weigert_ref(double R, double S, double V, double th) {
  const double Ca = 1.0 + 6.0 * S / (2.0 * R), Ct = 1.0 + 1.1 * std::sin(th);
  const double beta = std::asin(std::pow(V / (0.12 * Ca * Ct * std::pow(2.0 * R, 3)), 0.25));
  const double r1 = (2.0 * R * (1.0 - std::cos(beta)) + S) / (2.0 * std::cos(beta + th));
  const double r2 = R * std::sin(beta) + r1 * (std::sin(beta + th) - 1.0);
  const double F =
      kPi / 4.0 * std::pow(2.0 * R, 2) * std::pow(std::sin(beta), 2) * kGamma * (1.0 / r1 - 1.0 / r2) +
      kGamma * kPi * 2.0 * R * std::sin(beta) * std::sin(beta + th);
  return std::max(F, 0.0);
}
double lian(double V, double th) { return (1.0 + 0.5 * th) * std::cbrt(V); }

// The source formula of each law for particle radii (r1, r2); r2 = 0 is a wall.
double rabinovich_ref(double r1, double r2, double S, double V, double th) {
  if (r2 == 0.0) return tang_eq9(r1, S, V, th);
  if (r1 == r2) return tang_eq8(r1, S, V, th);
  return rabinovich_unequal(r1, r2, S, V, th);
}
// R = 2 r_eff: 2 r1 r2/(r1 + r2), 2 r1 for a wall
double derjaguin_radius(double r1, double r2) { return r2 == 0.0 ? 2.0 * r1 : 2.0 * r1 * r2 / (r1 + r2); }

// The largest capillary force of a pendular bridge is the contact value 2 pi R gamma
// (cos theta for the meniscus term) plus at most 2 pi gamma R_s for a contact-line term;
// each law is checked against its own form of that limit over its fitted range.
double base_limit(double r1, double r2) { return 2.0 * kPi * derjaguin_radius(r1, r2) * kGamma; }

// What the per-law invariants need of a bridge law.
struct CohesionFixture {
  double (*reference)(double r1, double r2, double S, double V, double th);  // the source formula
  double (*bound)(double r1, double r2, double th);                          // its physical limit
  bool closed_form_at_contact = true;  // false for fits: no closed S = 0 value to compare with
  double min_volume_star = 0.0;        // V/R_big^3 below the fit's range (not bounded there)
};

// One entry per bridge law. A new law must add its source formula and bound here: without
// them every Cohesion/EveryLaw test that needs them fails for that law, and so does
// EveryRegisteredLawHasAFixture.
const std::map<std::string, CohesionFixture> kFixtures{
    {"rabinovich",
     {rabinovich_ref,
      [](double r1, double r2, double th) {
        return base_limit(r1, r2) * std::cos(th) + 2.0 * kPi * kGamma * std::min(r1, r2 > 0 ? r2 : r1);
      }}},
    {"lambert",
     {[](double r1, double r2, double S, double V, double th) {
        return lambert_ref(derjaguin_radius(r1, r2), S, V, th);
      },
      [](double r1, double r2, double th) { return base_limit(r1, r2) * std::cos(th); }}},
    {"willett",
     {[](double r1, double r2, double S, double V, double th) {
        return willett_ref(derjaguin_radius(r1, r2), S, V, th);
      },
      [](double r1, double r2, double th) { return base_limit(r1, r2) * std::cos(th); }}},
    {"willett_regression",
     {[](double r1, double r2, double S, double V, double th) {
        return willett_regression_ref(derjaguin_radius(r1, r2), S, V, th);
      },
      [](double r1, double r2, double) { return base_limit(r1, r2); },  // F* <= 1
      false}},
    {"soulie",
     {[](double r1, double r2, double S, double V, double th) {
        const double R = derjaguin_radius(r1, r2);
        return r2 == 0.0 ? soulie_ref(R, R, S, V, th) : soulie_ref(r1, r2, S, V, th);
      },
      [](double r1, double r2, double) {
        const double R = derjaguin_radius(r1, r2);
        return 2.0 * kPi * kGamma * std::sqrt((r2 > 0 ? r1 : R) * (r2 > 0 ? r2 : R));
      },
      false, 1.5e-3}},
    {"weigert",
     {[](double r1, double r2, double S, double V, double th) {
        return weigert_ref(derjaguin_radius(r1, r2), S, V, th);
      },
      [](double r1, double r2, double) { return 2.0 * base_limit(r1, r2); }}},
};

const char *const kFixtureWhere = "kFixtures in tests/unit/test_cohesion_laws.cpp";
const char *const kFixtureWhat = "the source formula, the physical bound, the fit range";

// The law's fixture; the calling test fails (naming the law) when it has none.
const CohesionFixture *fixture_of(const std::string &law) {
  const CohesionFixture *f = wbtest::fixture_for(kFixtures, law);
  if (!f)
    ADD_FAILURE() << wbtest::no_fixture_message("cohesion", law, "libwetbed_cohesion.so", kFixtureWhere,
                                                kFixtureWhat);
  return f;
}

// The source formula of a law (fails the test for a law without fixture).
double reference(const std::string &law, double r1, double r2, double S, double V, double th) {
  const CohesionFixture *f = fixture_of(law);
  return f ? f->reference(r1, r2, S, V, th) : std::numeric_limits<double>::quiet_NaN();
}

// ---- running the plugin ---------------------------------------------------------------

nlohmann::json params(double theta_deg, nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json p = {{"surface_tension", kGamma}, {"contact_angle_deg", theta_deg}};
  for (auto it = extra.begin(); it != extra.end(); ++it) p[it.key()] = it.value();
  return p;
}

Pair pair_of(double r1, double r2, double gap) {
  Pair q;
  q.gap = gap;
  q.rad_i = r1;
  q.rad_j = r2;
  q.r_eff = r2 > 0 ? r1 * r2 / (r1 + r2) : r1;
  q.m_eff = r2 > 0 ? 0.5 * kMass : kMass;
  q.j = r2 > 0 ? 1 : 0;
  return q;
}

struct Result {
  double fn, rupture;
};
Result run_one(const wetbed::ModelInstance &m, double r1, double r2, double gap, double V) {
  BridgeBatch b(1, r2 == 0.0);
  b.set_pair(0, pair_of(r1, r2, gap));
  b.volume[0] = V;
  b.run(m);
  return {b.fn[0], b.rupture[0]};
}
// Capillary force (attractive positive) as the plugin computes it.
double capillary(const wetbed::ModelInstance &m, double r1, double r2, double gap, double V) {
  return -run_one(m, r1, r2, gap, V).fn;
}

struct Geometry {
  const char *name;
  double r1, r2;
};
const Geometry kGeometries[] = {{"equal", kRp, kRp},
                                {"unequal", kRp, 2.5 * kRp},
                                {"unequal_swapped", 2.5 * kRp, kRp},
                                {"wall", kRp, 0.0}};
const double kVolumeStars[] = {1e-3, 1e-2, 0.05};  // V / R_p^3

class EveryLaw : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryLaw, MatchesSourceFormulaAtSeveralGapsVolumesAndGeometries) {
  const std::string law = GetParam();
  if (!fixture_of(law)) return;
  for (double th_deg : {0.0, 20.0}) {
    auto m = cohesion::make(law, params(th_deg));
    const double th = rad(th_deg);
    for (const Geometry &g : kGeometries)
      for (double vs : kVolumeStars) {
        const double V = vs * kRp * kRp * kRp, Sc = lian(V, th);
        for (double frac : {0.0, 0.02, 0.1, 0.3, 0.6, 0.95}) {
          const double S = std::max(frac * Sc, kMinGap);
          const double expect = reference(law, g.r1, g.r2, S, V, th);
          const double got = capillary(*m, g.r1, g.r2, frac * Sc, V);
          EXPECT_NEAR(got, expect, 1e-10 * std::abs(expect) + 1e-18)
              << law << " " << g.name << " theta " << th_deg << " V* " << vs << " S " << S;
          EXPECT_GT(got, 0.0) << law << " " << g.name;
        }
      }
  }
}

TEST_P(EveryLaw, GapIsClampedAtMinGapForAnyOverlap) {
  const std::string law = GetParam();
  auto m = cohesion::make(law, params(10.0));
  const double V = 1e-2 * kRp * kRp * kRp;
  for (const Geometry &g : kGeometries) {
    const double at_clamp = capillary(*m, g.r1, g.r2, kMinGap, V);
    // 0, a touch, and the deep overlap of a k_n = 1000 N/m spout particle (20 % of d)
    for (double gap : {0.0, -1e-9, -1e-5, -0.2 * 2.0 * kRp, -2.0 * kRp}) {
      const double f = capillary(*m, g.r1, g.r2, gap, V);
      EXPECT_TRUE(std::isfinite(f));
      EXPECT_DOUBLE_EQ(f, at_clamp) << law << " " << g.name << " gap " << gap;
    }
  }
}

TEST_P(EveryLaw, SZeroIsTheLimitFromAbove) {
  // min_gap = 0: S = 0 (and any overlap) is evaluated as the limit S -> 0+, no jump
  const std::string law = GetParam();
  const CohesionFixture *fix = fixture_of(law);
  if (!fix) return;
  auto m = cohesion::make(law, params(15.0, {{"min_gap", 0.0}}));
  for (const Geometry &g : kGeometries)
    for (double vs : kVolumeStars) {
      const double V = vs * kRp * kRp * kRp;
      const double at0 = capillary(*m, g.r1, g.r2, 0.0, V);
      const double deep = capillary(*m, g.r1, g.r2, -0.4 * kRp, V);
      const double near = capillary(*m, g.r1, g.r2, 1e-13, V);
      EXPECT_TRUE(std::isfinite(at0) && at0 > 0) << law << " " << g.name;
      EXPECT_DOUBLE_EQ(deep, at0);
      EXPECT_NEAR(near, at0, 2e-3 * at0) << law << " " << g.name << " V* " << vs;
      if (fix->closed_form_at_contact) {  // fits: no closed S = 0 value
        EXPECT_NEAR(at0, reference(law, g.r1, g.r2, 0.0, V, rad(15.0)), 1e-10 * at0) << law << " " << g.name;
      }
    }
}

TEST_P(EveryLaw, ZeroBeyondRuptureAndRuptureDistanceWritten) {
  const std::string law = GetParam();
  if (!fixture_of(law)) return;
  for (const char *rule : {"lian", "willett"}) {
    auto m = cohesion::make(law, params(25.0, {{"rupture", rule}}));
    const double th = rad(25.0);
    for (const Geometry &g : kGeometries)
      for (double vs : kVolumeStars) {
        const double V = vs * kRp * kRp * kRp;
        const double R = g.r2 > 0 ? 2.0 * g.r1 * g.r2 / (g.r1 + g.r2) : 2.0 * g.r1;
        const double Vs = V / (R * R * R);
        const double Sc = std::string(rule) == "lian"
                              ? lian(V, th)
                              : R * (1.0 + 0.5 * th) * (std::cbrt(Vs) + 0.1 * std::cbrt(Vs * Vs));
        const Result below = run_one(*m, g.r1, g.r2, Sc * (1.0 - 1e-9), V);
        EXPECT_NEAR(below.rupture, Sc, 1e-12 * Sc) << law << " " << rule << " " << g.name;
        EXPECT_NEAR(-below.fn, reference(law, g.r1, g.r2, Sc * (1.0 - 1e-9), V, th),
                    1e-9 * std::abs(below.fn));
        EXPECT_GE(-below.fn, 0.0);
        for (double beyond : {Sc * (1.0 + 1e-9), 1.5 * Sc, 10.0 * Sc}) {
          const Result r = run_one(*m, g.r1, g.r2, beyond, V);
          EXPECT_EQ(r.fn, 0.0) << law << " " << rule << " " << g.name;
          EXPECT_NEAR(r.rupture, Sc, 1e-12 * Sc);
        }
        // bridge_range (the kernel's neighbour range) is the same rupture distance
        const auto &d = m->desc();
        ASSERT_NE(d.bridge_range, nullptr);
        EXPECT_NEAR(d.bridge_range(m->self(), g.r1, g.r2, V), Sc, 1e-12 * Sc);
      }
  }
}

TEST_P(EveryLaw, NoBridgeNoForce) {
  auto m = cohesion::make(GetParam(), params(0.0, {{"viscosity", 0.5}}));
  BridgeBatch b(2);
  Pair q = pair_of(kRp, kRp, -1e-5);
  q.vn = 0.3;
  q.vt = {0.2, 0.0, 0.0};
  b.set_pair(0, q);
  b.set_pair(1, q);
  b.volume = {0.0, 1e-11};
  b.run(*m);
  EXPECT_EQ(b.fn[0], 0.0);
  EXPECT_EQ(b.ftx[0], 0.0);
  EXPECT_EQ(b.rupture[0], -1.0);  // untouched
  EXPECT_NE(b.fn[1], 0.0);
}

TEST_P(EveryLaw, DecreasesMonotonicallyWithGap) {
  const std::string law = GetParam();
  for (double th_deg : {0.0, 30.0}) {
    auto m = cohesion::make(law, params(th_deg, {{"min_gap", 0.0}}));
    for (const Geometry &g : kGeometries)
      for (double vs : kVolumeStars) {
        const double V = vs * kRp * kRp * kRp, Sc = lian(V, rad(th_deg));
        double prev = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= 400; ++k) {
          const double f = capillary(*m, g.r1, g.r2, Sc * k / 400.0 * (1 - 1e-12), V);
          EXPECT_LE(f, prev * (1 + 1e-12)) << law << " " << g.name << " V* " << vs << " k " << k;
          prev = f;
        }
      }
  }
}

TEST_P(EveryLaw, BoundedByThePhysicalLimit) {
  // Each law against its own form of the physical limit (kFixtures' bound, see base_limit)
  // over its fitted range.
  const std::string law = GetParam();
  const CohesionFixture *fix = fixture_of(law);
  if (!fix) return;
  for (double th_deg : {0.0, 20.0, 40.0}) {
    const double th = rad(th_deg);
    auto m = cohesion::make(law, params(th_deg, {{"min_gap", 0.0}}));
    for (const Geometry &g : kGeometries) {
      const double R = derjaguin_radius(g.r1, g.r2);
      const double bound = fix->bound(g.r1, g.r2, th);
      for (double vs : {1e-3, 3e-3, 1e-2, 0.03, 0.1})
        for (double gap : {0.0, 1e-6, 1e-4}) {
          const double big = std::max(g.r1, g.r2 > 0 ? g.r2 : R);
          if (vs * std::pow(kRp / big, 3) < fix->min_volume_star) continue;  // fit range
          const double f = capillary(*m, g.r1, g.r2, gap, vs * kRp * kRp * kRp);
          EXPECT_LE(f, bound * (1 + 1e-14))  // round-off of the contact value
              << law << " " << g.name << " theta " << th_deg << " V* " << vs;
          EXPECT_GT(f, 0.0);
        }
    }
  }
}

TEST_P(EveryLaw, SymmetricAndNewtonsThirdLaw) {
  // Swapping i and j (radii swapped, normal reversed, same gap and vn; vt reversed) gives
  // the same fn and the opposite ft: the host applies -fn n + ft on i and the opposite on
  // j, so the forces on the two particles are equal and opposite whichever is "i".
  const std::string law = GetParam();
  auto m = cohesion::make(law, params(12.0, {{"viscosity", 0.05}}));
  const double V = 5e-3 * kRp * kRp * kRp;
  BridgeBatch b(2, false, 2e-5);
  Pair a = pair_of(kRp, 2.0 * kRp, 3e-5);
  const contact::Vec3 n0 =
      contact::scaled(contact::Vec3{0.3, -0.4, 0.866}, 1.0 / contact::norm({0.3, -0.4, 0.866}));
  a.n = n0;
  a.vn = 0.07;
  a.vt = contact::scaled(contact::cross(n0, {1.0, 0.0, 0.0}), 0.2);  // in the tangent plane
  Pair s = a;
  std::swap(s.rad_i, s.rad_j);
  std::swap(s.i, s.j);
  s.n = contact::scaled(n0, -1.0);
  s.vt = contact::scaled(a.vt, -1.0);
  b.set_pair(0, a);
  b.set_pair(1, s);
  b.volume = {V, V};
  b.run(*m);
  EXPECT_DOUBLE_EQ(b.fn[0], b.fn[1]);
  EXPECT_DOUBLE_EQ(b.rupture[0], b.rupture[1]);
  EXPECT_NE(b.ft(0)[1], 0.0);
  // force on particle 1: as j of pair 0 (+fn n0 - ft0) and as i of pair 1 (-fn1 n1 + ft1)
  for (int c = 0; c < 3; ++c) {
    EXPECT_DOUBLE_EQ(b.ft(0)[c], -b.ft(1)[c]);
    EXPECT_NEAR(b.fn[0] * n0[c] - b.ft(0)[c], -b.fn[1] * -n0[c] + b.ft(1)[c], 1e-15);
  }
  // the bridge adds no torque of its own (the host's lever arms carry ft)
  EXPECT_EQ(b.tqx[0], 0.0);
  EXPECT_EQ(b.tqy[0], 0.0);
  EXPECT_EQ(b.tqz[0], 0.0);
}

TEST_P(EveryLaw, ChunksWhereEveryPairActsAgreeBitwiseWithCompactedOnes) {
  // The bridge loop runs a chunk (256 pairs) whose pairs all have an acting bridge on the
  // batch's own columns, any other chunk on compacted columns. Both must give the same
  // bits: the same 300 bridges (two chunks, particle pairs and wall pairs, overlap and
  // gaps, stiff and soft lubrication) run once all acting, and once with a pair without a
  // bridge and a pair beyond its rupture distance in each chunk.
  const std::string law = GetParam();
  for (const bool wall : {false, true}) {
    auto m = cohesion::make(law, params(25.0, {{"viscosity", 0.02}}));
    constexpr size_t n = 300;
    BridgeBatch all(n, wall, 2e-5), mixed(n, wall, 2e-5);
    for (size_t p = 0; p < n; ++p) {
      const double u = static_cast<double>(p) / n;
      const double r2 = wall ? 0.0 : kRp * (0.5 + u);
      const double V = (1e-3 + 0.02 * u) * kRp * kRp * kRp;
      Pair q = pair_of(kRp, r2, (static_cast<double>(p % 7) - 2.0) * 1.3e-5);
      q.vn = 0.05 * std::sin(static_cast<double>(p));
      q.vt = {0.1 * std::cos(static_cast<double>(p)), 0.0, 0.02};
      q.m_eff *= p % 5 == 0 ? 1e-3 : 1.0;  // x > 40/256 in some chunks: the doubling path
      all.set_pair(p, q);
      all.volume[p] = V;
      const bool beyond = p == 17 || p == 283;
      if (beyond) q.gap = 2.0 * lian(V, rad(25.0));
      mixed.set_pair(p, q);
      mixed.volume[p] = p == 40 || p == 260 ? 0.0 : V;
    }
    all.run(*m);
    mixed.run(*m);
    for (size_t p = 0; p < n; ++p) {
      const bool idle = p == 17 || p == 283 || p == 40 || p == 260;
      if (idle) {
        EXPECT_EQ(mixed.fn[p], 0.0) << law << " pair " << p;
        EXPECT_EQ(mixed.ftx[p], 0.0) << law << " pair " << p;
        continue;
      }
      EXPECT_EQ(all.fn[p], mixed.fn[p]) << law << " wall " << wall << " pair " << p;
      EXPECT_EQ(all.ftx[p], mixed.ftx[p]) << law << " wall " << wall << " pair " << p;
      EXPECT_EQ(all.ftz[p], mixed.ftz[p]) << law << " wall " << wall << " pair " << p;
      EXPECT_EQ(all.rupture[p], mixed.rupture[p]) << law << " wall " << wall << " pair " << p;
      EXPECT_NE(all.fn[p], 0.0);
    }
    EXPECT_EQ(mixed.rupture[40], -1.0);  // no bridge: untouched
  }
}

INSTANTIATE_TEST_SUITE_P(Cohesion, EveryLaw,
                         ::testing::ValuesIn(wbtest::stage_models_or_empty(
                             [] { return &cohesion::registry(); }, {WB_STAGE_COHESION})),
                         wbtest::model_param_name);

TEST(Cohesion, EveryRegisteredLawHasAFixture) {
  // Asks the registry at run time: a law added to the plugin after this binary was built
  // (so not yet among the EveryLaw instances ctest lists) still fails here.
  const std::vector<std::string> laws = cohesion::laws();
  ASSERT_FALSE(laws.empty()) << "libwetbed_cohesion.so lists no cohesion law";
  for (const auto &m : wbtest::missing_fixtures(laws, kFixtures))
    ADD_FAILURE() << wbtest::no_fixture_message("cohesion", m, "libwetbed_cohesion.so", kFixtureWhere,
                                                kFixtureWhat);
  for (const auto &m : wbtest::stale_fixtures(laws, kFixtures))
    ADD_FAILURE() << "kFixtures names '" << m
                  << "', which libwetbed_cohesion.so does not list (renamed or removed?)";
}

TEST(Cohesion, ALawWithoutFixtureIsReportedByName) {
  // The detection itself: a law unknown to the table is found missing, and looking up its
  // source formula fails the test that asks, naming the law.
  std::vector<std::string> laws = cohesion::laws();
  laws.push_back("made_up_law");
  EXPECT_EQ(wbtest::fixture_for(kFixtures, "made_up_law"), nullptr);
  EXPECT_EQ(wbtest::missing_fixtures(laws, kFixtures), std::vector<std::string>{"made_up_law"});
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter catcher(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    EXPECT_TRUE(std::isnan(reference("made_up_law", kRp, kRp, 1e-5, 1e-11, 0.0)));
  }
  ASSERT_EQ(failures.size(), 1);
  EXPECT_TRUE(failures.GetTestPartResult(0).failed());
  EXPECT_NE(std::string(failures.GetTestPartResult(0).message()).find("cohesion model 'made_up_law'"),
            std::string::npos)
      << failures.GetTestPartResult(0).message();
}

// ---- law-specific checks ----------------------------------------------------------------

TEST(Rabinovich, TangEq8AndEq9Numbers) {
  // Tang et al. case: 3 mm glass, water, V = 1e-3 R^3, S = 2e-5 m, theta = 0
  auto m = cohesion::make("rabinovich", params(0.0));
  const double V = 1e-3 * kRp * kRp * kRp, S = 2e-5;
  EXPECT_NEAR(capillary(*m, kRp, kRp, S, V), tang_eq8(kRp, S, V, 0.0), 1e-15);
  EXPECT_NEAR(capillary(*m, kRp, 0.0, S, V), tang_eq9(kRp, S, V, 0.0), 1e-15);
  // the wall doubles the meniscus term at contact (Derjaguin: 4 pi R gamma vs 2 pi R gamma)
  auto lam = cohesion::make("lambert", params(0.0, {{"min_gap", 0.0}}));
  EXPECT_NEAR(capillary(*lam, kRp, 0.0, 0.0, V), 4.0 * kPi * kRp * kGamma, 1e-12);
  EXPECT_NEAR(capillary(*lam, kRp, kRp, 0.0, V), 2.0 * kPi * kRp * kGamma, 1e-12);
}

TEST(Rabinovich, UnequalSpheresTendToTheWall) {
  // R_j -> inf: the particle-particle law becomes the particle-wall law
  auto m = cohesion::make("rabinovich", params(20.0));
  const double V = 1e-2 * kRp * kRp * kRp;
  for (double S : {1e-5, 5e-5, 2e-4}) {
    const double wall = capillary(*m, kRp, 0.0, S, V);
    EXPECT_NEAR(capillary(*m, kRp, 1e6 * kRp, S, V), wall, 1e-5 * wall);
  }
}

TEST(Willett, ClosedFormNearRegressionForSmallBridges) {
  // Willett's closed form approximates his regression at theta = 0: within 10 % over the
  // first 30 % of the bridge's range (S_c = 1.5e-4 m) for V* = 1e-3 (Tang's regime)
  auto closed = cohesion::make("willett", params(0.0));
  auto reg = cohesion::make("willett_regression", params(0.0));
  const double V = 1e-3 * kRp * kRp * kRp;
  for (double S : {1e-5, 2e-5, 3e-5, 4.5e-5}) {
    const double a = capillary(*closed, kRp, kRp, S, V), b = capillary(*reg, kRp, kRp, S, V);
    EXPECT_NEAR(a / b, 1.0, 0.1) << S;
  }
}

TEST(Cohesion, TimeScaleDoesNotBoundTheStep) {
  auto m = cohesion::make("rabinovich", params(0.0, {{"viscosity", 1.0}}));
  ASSERT_NE(m->desc().time_scale, nullptr);
  double steps = 0;
  EXPECT_EQ(m->desc().time_scale(m->self(), kMass, kRp, &steps), HUGE_VAL);
  EXPECT_EQ(steps, 1.0);
  EXPECT_EQ(m->desc().fields_read & WB_FIELD_BRIDGE, static_cast<uint32_t>(WB_FIELD_BRIDGE));
}

TEST(Cohesion, MissingBridgeFieldsIsAnError) {
  auto m = cohesion::make("willett", params(0.0));
  contact::Batch b(1);
  EXPECT_THROW(b.run(*m), std::runtime_error);
}

}  // namespace
