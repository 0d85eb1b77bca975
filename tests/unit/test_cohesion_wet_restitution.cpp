// Wet restitution of the normal contact (linear_spring_dashpot_wet, libwetbed_contact.so):
// dry pairs are bit-identical to linear_spring_dashpot; a bridged pair's integrated
// head-on collision rebounds with e_dry exp(-St_c/St), St = m_eff v_impact/(6 pi mu r_eff^2);
// slow impacts end critically damped without NaN; the impact speed is kept for the whole
// contact and forgotten when the surfaces part.
#include "test_cohesion_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using cohesion::BridgeBatch;
using contact::Pair;

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.5e-3, kK = 1000.0, kEdry = 0.9, kMu = 0.05, kStc = 10.0;
const double kMass = contact::sphere_mass(kR, 2505.0), kMeff = 0.5 * kMass;
constexpr double kReff = 0.5 * kR;

std::unique_ptr<wetbed::ModelInstance> wet(bool clip = false) {
  return contact::make("linear_spring_dashpot_wet", {{"k", kK},
                                                     {"restitution", kEdry},
                                                     {"tensile_clip", clip},
                                                     {"viscosity", kMu},
                                                     {"critical_stokes", kStc}});
}

TEST(WetRestitution, DryPairsAreExactlyTheDryLaw) {
  for (bool clip : {true, false}) {
    auto w = wet(clip);
    auto dry =
        contact::make("linear_spring_dashpot", {{"k", kK}, {"restitution", kEdry}, {"tensile_clip", clip}});
    BridgeBatch b(1);
    contact::Batch d(1);
    for (double gap : {-2e-4, -1e-6, 0.0, 1e-5})
      for (double vn : {1.3, 0.01, -0.4}) {
        const Pair q{.gap = gap, .vn = vn, .r_eff = kReff, .m_eff = kMeff};
        b.set_pair(0, q);
        d.set_pair(0, q);
        b.run(*w);  // bridge_volume 0: no bridge
        d.run(*dry);
        EXPECT_EQ(b.fn[0], d.fn[0]) << gap << " " << vn;
      }
  }
  EXPECT_EQ(contact::model("linear_spring_dashpot_wet").desc->fields_read & WB_FIELD_BRIDGE,
            static_cast<uint32_t>(WB_FIELD_BRIDGE));
  EXPECT_EQ(contact::model("linear_spring_dashpot").desc->fields_read, 0u);
}

// Head-on collision of the relative coordinate (velocity Verlet as in
// test_contact_normal.cpp), a bridge present throughout; returns the restitution.
double collide(const wetbed::ModelInstance &m, double v0, double V, double dt) {
  BridgeBatch b(1, false, dt);
  b.volume[0] = V;
  double delta = 0.0, v = v0, f = 0.0;
  for (long step = 0; step < 10000000; ++step) {
    const double vh = v - 0.5 * dt * f / kMeff;
    const double dnew = delta + dt * vh;
    if (dnew <= 0.0 && step > 0) return -vh / v0;
    b.set_pair(0, {.gap = -dnew, .vn = vh - 0.5 * dt * f / kMeff, .r_eff = kReff, .m_eff = kMeff});
    b.run(m);
    f = b.fn[0];
    v = vh - 0.5 * dt * f / kMeff;
    delta = dnew;
  }
  ADD_FAILURE() << "collision did not end";
  return 0.0;
}

TEST(WetRestitution, BridgedCollisionFollowsTheStokesLaw) {
  auto m = wet(false);  // no clip: the input restitution is exact for a linear dashpot
  const double tc = kPi / std::sqrt(kK / kMeff);
  for (double v0 : {0.05, 0.2, 1.0, 5.0}) {
    const double St = kMeff * v0 / (6.0 * kPi * kMu * kReff * kReff);
    const double expect = kEdry * std::exp(-kStc / St);
    EXPECT_NEAR(collide(*m, v0, 1e-11, tc / 4000), expect, 2e-3 * expect + 1e-5)
        << "v0 " << v0 << " St " << St;
    // and dry (no bridge) it is e_dry whatever the speed
    EXPECT_NEAR(collide(*m, v0, 0.0, tc / 4000), kEdry, 2e-3);
  }
}

TEST(WetRestitution, SlowImpactIsCriticallyDampedAndFinite) {
  // St -> 0: e_wet -> 0, zeta -> 1; a pair created in overlap with vn <= 0 too
  auto m = wet(true);
  BridgeBatch b(1);
  b.volume[0] = 1e-11;
  for (double vn : {0.0, -0.3, 1e-300}) {
    b.slots(0)[0] = 0.0;
    b.set_pair(0, {.gap = -1e-5, .vn = vn, .r_eff = kReff, .m_eff = kMeff});
    b.run(*m);
    EXPECT_TRUE(std::isfinite(b.fn[0]));
    EXPECT_GT(b.slots(0)[0], 0.0);  // stored
    // next step moving in at 0.1 m/s: critically damped dashpot 2 sqrt(k m_eff) vn
    b.set_pair(0, {.gap = -1e-5, .vn = 0.1, .r_eff = kReff, .m_eff = kMeff});
    b.run(*m);
    EXPECT_NEAR(b.fn[0], kK * 1e-5 + 2.0 * std::sqrt(kK * kMeff) * 0.1, 1e-9);
  }
}

TEST(WetRestitution, ImpactSpeedKeptDuringContactForgottenApart) {
  auto m = wet(false);
  BridgeBatch b(1);
  b.volume[0] = 1e-11;
  b.set_pair(0, {.gap = -1e-6, .vn = 0.8, .r_eff = kReff, .m_eff = kMeff});
  b.run(*m);
  EXPECT_EQ(b.slots(0)[0], 0.8);
  b.set_pair(0, {.gap = -3e-5, .vn = -0.2, .r_eff = kReff, .m_eff = kMeff});
  b.run(*m);
  EXPECT_EQ(b.slots(0)[0], 0.8);  // the damping of this contact is that of the impact
  const double St = kMeff * 0.8 / (6.0 * kPi * kMu * kReff * kReff);
  const double L = -std::log(kEdry) + kStc / St;
  const double zeta = L / std::sqrt(kPi * kPi + L * L);
  EXPECT_NEAR(b.fn[0], kK * 3e-5 + 2.0 * zeta * std::sqrt(kK * kMeff) * -0.2, 1e-12);
  b.set_pair(0, {.gap = 1e-6, .vn = -0.2, .r_eff = kReff, .m_eff = kMeff});
  b.run(*m);
  EXPECT_EQ(b.slots(0)[0], 0.0);
  EXPECT_EQ(b.fn[0], 0.0);
}

}  // namespace
