// Rolling resistance laws (rolling_constant, rolling_epsd): constant torque magnitude and
// direction, twisting ignored, EPSD spring build-up, damping, saturation and history.
#include "contact_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using contact::Batch;
using contact::kNaN;
using contact::Pair;
using contact::Vec3;

constexpr double kR = 1.5e-3, kRho = 2505.0, kReff = 0.5 * kR;
const double kMass = contact::sphere_mass(kR, kRho);
const double kMeff = 0.5 * kMass;
constexpr double kDt = 1e-5;

void expect_vec_near(const Vec3 &a, const Vec3 &b, double tol, const char *what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << what << " component " << c;
}

Vec3 step(Batch &b, const wetbed::ModelInstance &m, double fn) {
  b.clear_outputs();
  for (size_t p = 0; p < b.size(); ++p) b.fn[p] = fn;
  b.add(m);
  return b.tq(0);
}

TEST(RollingConstant, TorqueOpposesRollingAndIgnoresTwisting) {
  const double mu_r = 0.05, fn = 0.02;
  auto m = contact::make("rolling_constant", {{"friction", mu_r}});
  EXPECT_EQ(m->desc().fields_read & WB_FIELD_ROLLING_VELOCITY, WB_FIELD_ROLLING_VELOCITY);
  Batch b(1);
  // n = z; w has a twisting part along z that must not matter
  for (const Vec3 &w : {Vec3{3.0, 4.0, 100.0}, Vec3{-1e-3, 0, 0}, Vec3{0, 200.0, -5.0}}) {
    b.set_pair(0, {.gap = -1e-5, .wr = w, .r_eff = kReff, .m_eff = kMeff});
    const Vec3 tq = step(b, *m, fn);
    const Vec3 wt{w[0], w[1], 0.0};
    expect_vec_near(tq, contact::scaled(wt, -mu_r * kReff * fn / contact::norm(wt)), 1e-18, "torque");
    EXPECT_NEAR(contact::norm(tq), mu_r * kReff * fn, 1e-18);  // independent of |w|
  }
}

TEST(RollingConstant, NoTorqueWithoutRollingContactOrCompression) {
  auto m = contact::make("rolling_constant", {{"friction", 0.1}});
  Batch b(1);
  b.set_pair(0, {.gap = -1e-5, .wr = {1e-12, 0, 0}, .r_eff = kReff, .m_eff = kMeff});
  expect_vec_near(step(b, *m, 1.0), {0, 0, 0}, 0.0, "below threshold");
  b.set_pair(0, {.gap = -1e-5, .wr = {0, 0, 50.0}, .r_eff = kReff, .m_eff = kMeff});
  expect_vec_near(step(b, *m, 1.0), {0, 0, 0}, 0.0, "pure twisting");
  b.set_pair(0, {.gap = 1e-6, .wr = {10, 0, 0}, .r_eff = kReff, .m_eff = kMeff});
  expect_vec_near(step(b, *m, 1.0), {0, 0, 0}, 0.0, "not touching");
  b.set_pair(0, {.gap = -1e-6, .wr = {10, 0, 0}, .r_eff = kReff, .m_eff = kMeff});
  expect_vec_near(step(b, *m, -1.0), {0, 0, 0}, 0.0, "net attraction");
}

TEST(RollingConstant, WallFriction) {
  auto m = contact::make("rolling_constant", {{"friction", 0.1}, {"wall_friction", 0.02}});
  Batch b(2, 3, true);
  b.wall_friction = {kNaN, 0.3};
  for (uint32_t w = 0; w < 2; ++w)
    b.set_pair(w, {.gap = -1e-5, .wr = {0, 7.0, 0}, .rad_j = 0, .r_eff = kR, .m_eff = kMass, .j = w});
  step(b, *m, 0.5);
  EXPECT_NEAR(b.tqy[0], -0.02 * kR * 0.5, 1e-18);
  EXPECT_NEAR(b.tqy[1], -0.3 * kR * 0.5, 1e-18);
}

// ---- EPSD ------------------------------------------------------------------------------

TEST(RollingEpsd, SpringBuildsUpWithDampingThenSaturates) {
  const double mu_r = 0.1, k_n = 1000.0, ratio = 0.3, fn = 0.05;
  auto m = contact::make("rolling_epsd", {{"friction", mu_r}, {"k_n", k_n}});  // default 0.3
  const double k_r = 2.25 * k_n * mu_r * mu_r * kReff * kReff;
  const double i_r = 1.4 * kMass * kR * kR / 2;  // Ai et al.: (7/5 m R^2)/2 for equal spheres
  EXPECT_NEAR(i_r, 28.0 / 5.0 * kMeff * kReff * kReff, 1e-20);
  const double c_r = 2 * ratio * std::sqrt(i_r * k_r);
  const double m_max = mu_r * kReff * fn;
  Batch b(1, 3, false, kDt);
  const Vec3 w{0.0, 2.0, 0.3};  // n = z: only the y part rolls
  b.set_pair(0, {.gap = -1e-5, .wr = w, .r_eff = kReff, .m_eff = kMeff});
  const double per_step = k_r * w[1] * kDt;
  const int n_elastic = static_cast<int>(m_max / per_step);  // steps below the limit
  ASSERT_GT(n_elastic, 10);
  for (int s = 1; s <= n_elastic; ++s) {
    const Vec3 tq = step(b, *m, fn);
    EXPECT_NEAR(b.slot3(0)[1], -per_step * s, 1e-12 * m_max);
    EXPECT_NEAR(tq[1], -per_step * s - c_r * w[1], 1e-12 * m_max) << s;
    EXPECT_EQ(tq[0], 0.0);
    EXPECT_EQ(tq[2], 0.0);
    EXPECT_NEAR(b.e_elastic[0], per_step * s * per_step * s / (2 * k_r), 1e-10 * m_max * m_max / k_r);
  }
  for (int s = 0; s < 5; ++s) {
    const Vec3 tq = step(b, *m, fn);
    EXPECT_NEAR(tq[1], -m_max, 1e-15);  // full mobilisation: spring at the limit, no dashpot
    EXPECT_NEAR(b.slot3(0)[1], -m_max, 1e-15);
  }
  // reversing the rolling unloads the spring elastically from the limit
  b.set_pair(0, {.gap = -1e-5, .wr = {0, -2.0, 0}, .r_eff = kReff, .m_eff = kMeff});
  const Vec3 tq = step(b, *m, fn);
  EXPECT_NEAR(tq[1], -m_max + per_step + c_r * 2.0, 1e-12 * m_max);
}

TEST(RollingEpsd, ReducedInertiaOfUnequalSpheresAndWall) {
  const double mu_r = 0.2, k_n = 500.0, ratio = 0.5;
  auto m = contact::make("rolling_epsd", {{"friction", mu_r}, {"k_n", k_n}, {"damping_ratio", ratio}});
  const double r1 = 1e-3, r2 = 2.5e-3;
  const double m1 = contact::sphere_mass(r1, kRho), m2 = contact::sphere_mass(r2, kRho);
  const double i1 = 1.4 * m1 * r1 * r1, i2 = 1.4 * m2 * r2 * r2;  // I + m r^2, solid spheres
  struct Case {
    bool wall;
    double r_eff, m_eff, i_r;
    double rj;
  };
  for (const Case &c : {Case{false, r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2), 1 / (1 / i1 + 1 / i2), r2},
                        Case{true, r1, m1, i1, 0.0}}) {
    Batch b(1, 3, c.wall, kDt);
    b.set_pair(0, {.gap = -1e-5,
                   .wr = {1.0, 0, 0},
                   .rad_i = r1,
                   .rad_j = c.rj,
                   .r_eff = c.r_eff,
                   .m_eff = c.m_eff,
                   .j = 0});
    const double k_r = 2.25 * k_n * mu_r * mu_r * c.r_eff * c.r_eff;
    const Vec3 tq = step(b, *m, 10.0);
    EXPECT_NEAR(tq[0], -k_r * kDt - 2 * ratio * std::sqrt(c.i_r * k_r), 1e-9 * k_r * kDt)
        << "wall " << c.wall;
  }
}

TEST(RollingEpsd, HistoryRotatesIntoNewPlaneAndClearsOutOfContact) {
  auto m = contact::make("rolling_epsd", {{"friction", 0.1}, {"k_n", 1000.0}});
  Batch b(1, 3, false, kDt);
  const double a = 3e-7, theta = 0.5;
  b.slots(0)[1] = a;  // torque along y with n = z
  const Vec3 n{0.0, std::sin(theta), std::cos(theta)};
  b.set_pair(0, {.gap = -1e-5, .n = n, .r_eff = kReff, .m_eff = kMeff});
  const Vec3 tq = step(b, *m, 1.0);
  const Vec3 turned{0.0, a * std::cos(theta), -a * std::sin(theta)};
  expect_vec_near(b.slot3(0), turned, 1e-21, "rotated");
  expect_vec_near(tq, turned, 1e-21, "torque");
  b.set_pair(0, {.gap = 2e-6, .n = n, .wr = {1, 1, 1}, .r_eff = kReff, .m_eff = kMeff});
  expect_vec_near(step(b, *m, 1.0), {0, 0, 0}, 0.0, "not touching");
  expect_vec_near(b.slot3(0), {0, 0, 0}, 0.0, "history cleared");
}

TEST(RollingEpsd, WallFrictionSetsLimitAndStiffness) {
  const double k_n = 1000.0, fn = 0.01;
  auto m = contact::make("rolling_epsd", {{"friction", 0.1}, {"k_n", k_n}, {"wall_friction", 0.05}});
  Batch b(2, 3, true, kDt);
  b.wall_friction = {kNaN, 0.2};
  for (uint32_t w = 0; w < 2; ++w)
    b.set_pair(w, {.gap = -1e-5, .wr = {0, 0.5, 0}, .rad_j = 0, .r_eff = kR, .m_eff = kMass, .j = w});
  step(b, *m, fn);
  for (int p = 0; p < 2; ++p) {
    const double mu = p == 0 ? 0.05 : 0.2;
    const double k_r = 2.25 * k_n * mu * mu * kR * kR;
    EXPECT_NEAR(b.slots(p)[1], -k_r * 0.5 * kDt, 1e-12 * k_r * kDt) << p;
  }
  for (int s = 0; s < 20000; ++s) step(b, *m, fn);
  EXPECT_NEAR(b.tqy[0], -0.05 * kR * fn, 1e-15);
  EXPECT_NEAR(b.tqy[1], -0.2 * kR * fn, 1e-15);
}

}  // namespace
