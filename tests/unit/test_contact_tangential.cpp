// Tangential contact laws (coulomb_history, mindlin) against closed forms: sticking
// spring, Coulomb saturation and the history it leaves, rotation of the history into a
// new tangent plane, wall friction and its per-wall override, no force out of contact.
#include "contact_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using contact::Batch;
using contact::kNaN;
using contact::Pair;
using contact::Vec3;

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.5e-3, kRho = 2505.0, kReff = 0.5 * kR;
const double kMass = contact::sphere_mass(kR, kRho);
const double kMeff = 0.5 * kMass;
constexpr double kDt = 1e-5;

void expect_vec_near(const Vec3 &a, const Vec3 &b, double tol, const char *what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << what << " component " << c;
}

// One step of a tangential stage on pair 0 with a preset normal force (the earlier
// stages' sum), keeping history in `b`.
Vec3 step(Batch &b, const wetbed::ModelInstance &m, double fn) {
  b.clear_outputs();
  b.fn[0] = fn;
  b.add(m);
  return b.ft(0);
}

// ---- coulomb_history -------------------------------------------------------------------

TEST(CoulombHistory, StickingSpringAndDashpot) {
  const double k = 286.0, ratio = 0.4;
  auto m = contact::make("coulomb_history", {{"k", k}, {"friction", 0.5}, {"damping_ratio", ratio}});
  Batch b(1, 3, false, kDt);
  const Vec3 vt{0.01, -0.02, 0.0};
  b.set_pair(0, {.gap = -1e-5, .n = {0, 0, 1}, .vt = vt, .r_eff = kReff, .m_eff = kMeff});
  const double eta = 2 * ratio * std::sqrt(k * kMeff);
  for (int s = 1; s <= 50; ++s) {
    const Vec3 f = step(b, *m, 1.0);  // 1 N normal force: far from sliding
    const Vec3 xi = contact::scaled(vt, s * kDt);
    expect_vec_near(b.slot3(0), xi, 1e-15, "xi");
    expect_vec_near(f, {-k * xi[0] - eta * vt[0], -k * xi[1] - eta * vt[1], 0.0}, 1e-13, "ft");
    EXPECT_NEAR(b.e_elastic[0], 0.5 * k * contact::dot(xi, xi), 1e-20);
  }
}

TEST(CoulombHistory, SlidingSaturatesAtMuFnAndKeepsConsistentHistory) {
  const double k = 286.0, mu = 0.3, fn = 2e-3, ratio = 0.2;
  auto m = contact::make("coulomb_history", {{"k", k}, {"friction", mu}, {"damping_ratio", ratio}});
  Batch b(1, 3, false, kDt);
  // slow enough that the dashpot alone stays inside the cone (eta vt < mu fn)
  const Vec3 vt{0.005, 0.0, 0.0};
  b.set_pair(0, {.gap = -1e-5, .vt = vt, .r_eff = kReff, .m_eff = kMeff});
  const double eta = 2 * ratio * std::sqrt(k * kMeff);
  ASSERT_LT(eta * vt[0], 0.5 * mu * fn);
  Vec3 f{};
  for (int s = 0; s < 200; ++s) f = step(b, *m, fn);  // k * 200 vt dt = 5 mu fn: sliding
  expect_vec_near(f, {-mu * fn, 0.0, 0.0}, 1e-15, "sliding force");
  // the stored spring reproduces the limited force: -k xi - eta vt = F_t
  EXPECT_NEAR(b.slot3(0)[0], (mu * fn - eta * vt[0]) / k, 1e-15);
  // reversing the slip unloads elastically from the cone, not from the unlimited spring
  const Vec3 back{-0.005, 0.0, 0.0};
  b.set_pair(0, {.gap = -1e-5, .vt = back, .r_eff = kReff, .m_eff = kMeff});
  const double xi0 = b.slot3(0)[0];
  f = step(b, *m, fn);
  EXPECT_NEAR(f[0], -k * (xi0 + back[0] * kDt) - eta * back[0], 1e-15);
  EXPECT_LT(std::abs(f[0]), mu * fn + 1e-15);
}

TEST(CoulombHistory, NoFrictionUnderTension) {
  // cohesion made the accumulated normal force attractive: no Coulomb capacity
  auto m = contact::make("coulomb_history", {{"k", 286.0}, {"friction", 0.5}});
  Batch b(1, 3, false, kDt);
  b.set_pair(0, {.gap = -1e-6, .vt = {0.1, 0, 0}, .r_eff = kReff, .m_eff = kMeff});
  const Vec3 f = step(b, *m, -1e-3);
  expect_vec_near(f, {0, 0, 0}, 0.0, "ft");
  expect_vec_near(b.slot3(0), {0, 0, 0}, 0.0, "xi");
}

TEST(CoulombHistory, HistoryRotatesIntoNewTangentPlaneKeepingMagnitude) {
  const double k = 286.0, a = 2e-6;
  auto m = contact::make("coulomb_history", {{"k", k}, {"friction", 0.5}});
  for (double theta : {0.1, 0.7, 1.3}) {
    Batch b(1, 3, false, kDt);
    b.slots(0)[0] = a;  // spring along x with n = z
    const Vec3 n{std::sin(theta), 0.0, std::cos(theta)};
    b.set_pair(0, {.gap = -1e-5, .n = n, .r_eff = kReff, .m_eff = kMeff});
    const Vec3 f = step(b, *m, 1.0);
    const Vec3 xi{a * std::cos(theta), 0.0, -a * std::sin(theta)};
    expect_vec_near(b.slot3(0), xi, 1e-18, "rotated xi");
    EXPECT_NEAR(contact::dot(b.slot3(0), n), 0.0, 1e-20);
    expect_vec_near(f, contact::scaled(xi, -k), 1e-15, "ft");
  }
}

TEST(CoulombHistory, NotTouchingClearsHistory) {
  auto m = contact::make("coulomb_history", {{"k", 286.0}, {"friction", 0.5}});
  Batch b(1, 3, false, kDt);
  b.slots(0)[0] = 1e-6;
  b.slots(0)[1] = -2e-6;
  b.set_pair(0, {.gap = 1e-5, .vt = {0.1, 0, 0}, .r_eff = kReff, .m_eff = kMeff});
  const Vec3 f = step(b, *m, 1e-3);  // a liquid bridge can push fn at positive gap
  expect_vec_near(f, {0, 0, 0}, 0.0, "ft");
  expect_vec_near(b.slot3(0), {0, 0, 0}, 0.0, "xi");
}

// Sliding force magnitude on walls j = 0 (override NaN) and j = 1 (override 0.1).
void check_wall_friction(const nlohmann::json &params, double mu_expected_wall0) {
  auto m = contact::make(params["model"].get<std::string>(), params["p"]);
  Batch b(2, 3, true, kDt);
  b.wall_friction = {kNaN, 0.1};
  const double fn = 1e-3;
  for (uint32_t w = 0; w < 2; ++w)
    b.set_pair(
        w, {.gap = -1e-5, .vt = {0.0, 0.2, 0.0}, .rad_j = 0.0, .r_eff = kR, .m_eff = kMass, .i = 5, .j = w});
  for (int s = 0; s < 300; ++s) {
    b.clear_outputs();
    b.fn[0] = b.fn[1] = fn;
    b.add(*m);
  }
  EXPECT_NEAR(b.fty[0], -mu_expected_wall0 * fn, 1e-15) << params.dump();
  EXPECT_NEAR(b.fty[1], -0.1 * fn, 1e-15) << params.dump();
  // without an override array every wall uses the model's wall value
  b.wall_friction.clear();
  b.clear_outputs();
  b.fn[0] = b.fn[1] = fn;
  b.add(*m);
  EXPECT_NEAR(b.fty[1], -mu_expected_wall0 * fn, 1e-15) << params.dump();
}

TEST(TangentialLaws, WallFrictionAndPerWallOverride) {
  const nlohmann::json hertz = {{"youngs_modulus", 1e8}, {"poisson_ratio", 0.3}, {"restitution", 0.5}};
  nlohmann::json mind = hertz;
  mind["friction"] = 0.5;
  check_wall_friction(
      {{"model", "coulomb_history"}, {"p", {{"k", 286.0}, {"friction", 0.5}, {"wall_friction", 0.3}}}}, 0.3);
  check_wall_friction({{"model", "coulomb_history"}, {"p", {{"k", 286.0}, {"friction", 0.5}}}},
                      0.5);  // null wall_friction: same as friction
  check_wall_friction({{"model", "mindlin"}, {"p", mind}}, 0.5);
  mind["wall_friction"] = 0.3;
  check_wall_friction({{"model", "mindlin"}, {"p", mind}}, 0.3);
}

TEST(CoulombHistory, TimeScale) {
  auto m = contact::make("coulomb_history", {{"k", 286.0}, {"friction", 0.5}});
  ASSERT_NE(m->desc().time_scale, nullptr);
  double steps = 0;
  EXPECT_NEAR(m->desc().time_scale(m->self(), kMass, kR, &steps), kPi * std::sqrt(2.0 / 7.0 * kMeff / 286.0),
              1e-15);
  EXPECT_EQ(steps, 20.0);
}

// ---- mindlin ---------------------------------------------------------------------------

constexpr double kE = 1e8, kNu = 0.3;
const double kGstar = kE / (4 * (2 - kNu) * (1 + kNu));

double tsuji_eta(double e, double k_t, double m_eff) {
  const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi);
  return -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(k_t * m_eff);
}

TEST(Mindlin, StickingIncrementalStiffnessAndDamping) {
  const double e = 0.5, delta = 2e-5, mu = 0.4;
  auto m = contact::make(
      "mindlin", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"friction", mu}, {"restitution", e}});
  for (bool wall : {false, true}) {
    const double gs = wall ? kE / (2 * (1 + kNu)) / (2 - kNu) : kGstar;
    const double r = wall ? kR : kReff, meff = wall ? kMass : kMeff;
    const double k_t = 8 * gs * std::sqrt(r * delta);
    const double eta = tsuji_eta(e, k_t, meff);
    Batch b(1, 3, wall, kDt);
    const Vec3 vt{0.0, 0.003, -0.001};
    b.set_pair(0, {.gap = -delta,
                   .n = {1, 0, 0},
                   .vt = vt,
                   .rad_j = wall ? 0.0 : kR,
                   .r_eff = r,
                   .m_eff = meff,
                   .j = 0});
    for (int s = 1; s <= 20; ++s) {
      const Vec3 f = step(b, *m, 10.0);
      const Vec3 fe = contact::scaled(vt, -k_t * s * kDt);
      expect_vec_near(b.slot3(0), fe, 1e-12 * k_t * kDt, "F_e");
      expect_vec_near(f, {0.0, fe[1] - eta * vt[1], fe[2] - eta * vt[2]}, 1e-12 * k_t * kDt, "ft");
      EXPECT_NEAR(b.e_elastic[0], contact::dot(fe, fe) / (2 * k_t), 1e-12 * contact::dot(fe, fe) / k_t);
    }
  }
}

TEST(Mindlin, SlidingAndRotation) {
  const double e = 0.5, delta = 2e-5, mu = 0.4, fn = 1e-3;
  auto m = contact::make(
      "mindlin", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"friction", mu}, {"restitution", e}});
  Batch b(1, 3, false, kDt);
  const Vec3 vt{0.2, 0.0, 0.0};
  b.set_pair(0, {.gap = -delta, .vt = vt, .r_eff = kReff, .m_eff = kMeff});
  Vec3 f{};
  for (int s = 0; s < 100; ++s) f = step(b, *m, fn);
  expect_vec_near(f, {-mu * fn, 0, 0}, 1e-15, "sliding");
  const double eta = tsuji_eta(e, 8 * kGstar * std::sqrt(kReff * delta), kMeff);
  EXPECT_NEAR(b.slot3(0)[0], -mu * fn + eta * vt[0], 1e-15);  // F_e = F_t - F_d
  // now stop sliding and tilt the normal: the stored force turns with the plane
  const double fe = b.slot3(0)[0], theta = 0.4;
  const Vec3 n{std::sin(theta), 0.0, std::cos(theta)};
  b.set_pair(0, {.gap = -delta, .n = n, .r_eff = kReff, .m_eff = kMeff});
  f = step(b, *m, 1.0);
  const Vec3 turned{fe * std::cos(theta), 0.0, -fe * std::sin(theta)};
  expect_vec_near(b.slot3(0), turned, 1e-15, "rotated F_e");
  expect_vec_near(f, turned, 1e-15, "ft");
}

TEST(Mindlin, TimeScale) {
  auto m = contact::make(
      "mindlin", {{"youngs_modulus", kE}, {"poisson_ratio", kNu}, {"friction", 0.3}, {"restitution", 0.9}});
  ASSERT_NE(m->desc().time_scale, nullptr);
  const double es = kE / (2 * (1 - kNu * kNu));
  const double dmax = std::pow(15 * kMeff / (16 * es * std::sqrt(kReff)), 0.4);
  const double k_t = 8 * kGstar * std::sqrt(kReff * dmax);
  double steps = 0;
  EXPECT_NEAR(m->desc().time_scale(m->self(), kMass, kR, &steps), kPi * std::sqrt(2.0 / 7.0 * kMeff / k_t),
              1e-15);
  EXPECT_EQ(steps, 20.0);
}

}  // namespace
