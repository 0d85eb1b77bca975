// Hard contacts that must stay finite and bounded: a deep initial overlap at high speed,
// restitution near 1 and near 0, and stiff Hertz glass (E = 70 GPa) at a step below its
// limit. Binary collisions through the kernel (Simulation), no gravity.
#include "run_helpers.hpp"

#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = 3e-3, kR = 1.5e-3, kRho = 2505;
const double kMass = kRho * kPi / 6 * kD * kD * kD;

double zeta_of(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

// Two spheres on the x axis, centres `sep` apart, approaching at relative speed v.
json binary(double sep, double v, double dt, double end, const json &normal) {
  return {{"schema_version", 1},
          {"domain", {{"lo", {-0.05, -0.01, -0.01}}, {"hi", {0.05, 0.01, 0.01}}}},
          {"time", {{"dt", dt}, {"end", end}}},
          {"gravity", {0, 0, 0}},
          {"materials", {{"glass", {{"density", kRho}, {"diameter", kD}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "list"},
             {"positions", {{-0.5 * sep, 0, 0}, {0.5 * sep, 0, 0}}},
             {"velocities", {{0.5 * v, 0, 0}, {-0.5 * v, 0, 0}}}}}},
          {"effects", {{"contact", {{"normal", normal}}}}}};
}

struct Outcome {
  double max_speed = 0, final_rel_speed = 0, final_gap = 0, min_gap = 1, final_energy = 0;
  bool finite = true;
};

// Runs to the end; the kinetic energy at the end and the largest speed on the way.
Outcome run(const json &j) {
  const Scene scene = wbtest::resolve(j);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  Outcome o;
  const auto n = static_cast<long long>(std::llround(scene.end / scene.dt));
  for (long long s = 0; s < n; ++s) {
    sim.step();  // throws NonFiniteError if anything turns non-finite
    const ParticleStore &p = sim.particles();
    for (std::size_t a = 0; a < 2; ++a) {
      o.finite &= std::isfinite(p.x[a]) && std::isfinite(p.vx[a]);
      o.max_speed = std::max(o.max_speed, std::abs(p.vx[a]));
    }
    o.min_gap = std::min(o.min_gap, p.x[1] - p.x[0] - p.radius[0] - p.radius[1]);
  }
  const ParticleStore &p = sim.particles();
  o.final_rel_speed = p.vx[1] - p.vx[0];
  o.final_gap = p.x[1] - p.x[0] - p.radius[0] - p.radius[1];
  o.final_energy = 0.5 * (p.mass[0] * p.vx[0] * p.vx[0] + p.mass[1] * p.vx[1] * p.vx[1]);
  EXPECT_NEAR(p.vx[0] + p.vx[1], 0.0, 1e-12) << "momentum";
  EXPECT_NEAR(p.vy[0], 0.0, 1e-15);
  return o;
}

// Placed overlapping by 20 % of d and approaching at 5 m/s with k = 1000 N/m (the spout
// case of docs/closures.md): the pair must separate, and no speed may exceed what the initial
// energy (kinetic + k delta0^2 / 2) allows: m v^2 / 2 <= E0 for each particle.
TEST(HardContacts, DeepOverlapAtFiveMetresPerSecondSeparatesWithBoundedSpeeds) {
  const double k = 1000, v = 5, delta0 = 0.2 * kD, m_eff = kMass / 2;
  for (double e : {0.9, 1.0}) {
    const double tc = kPi / std::sqrt(k / m_eff);
    const json normal = {{"model", "linear_spring_dashpot"}, {"k", k}, {"restitution", e}};
    const Outcome o = run(binary(kD - delta0, v, tc / 100, 3 * tc, normal));
    const double e0 = 2 * 0.5 * kMass * (0.5 * v) * (0.5 * v) + 0.5 * k * delta0 * delta0;
    EXPECT_TRUE(o.finite);
    EXPECT_GT(o.final_gap, 0.0) << "still overlapping, e = " << e;
    EXPECT_GT(o.final_rel_speed, 0.0) << "not separating, e = " << e;
    EXPECT_LE(o.max_speed, std::sqrt(2 * e0 / kMass)) << e;
    // energy: never more than it started with (within the step's (w0 dt)^2 error)
    EXPECT_LE(o.final_energy, e0 * (1 + std::pow(kPi / 100, 2))) << e;
    // the deepest overlap follows from energy conservation: k delta^2 / 2 <= E0
    EXPECT_GE(o.min_gap, -std::sqrt(2 * e0 / k) * (1 + std::pow(kPi / 100, 2))) << e;
  }
}

// Restitution at the ends of its range: e -> 1 (no dashpot at all at e = 1, a tiny one
// just below) and e = 0.01 (zeta = 0.83). Rebound against the input with the dashpot
// error bound of tests/regression (3 zeta w0 dt + (w0 dt)^2) plus the systematic
// first-order error of the half-step velocity in the dashpot, which grows as e falls:
// it is an absolute error of about 0.08 zeta w0 dt of the impact speed (measured:
// -0.84 zeta w0 dt relative at e = 0.1, -7.9 zeta w0 dt at e = 0.01, first order from
// t_c/200 to t_c/3200), hence (3 + 0.08/e) zeta w0 dt + (w0 dt)^2 relative.
TEST(HardContacts, RestitutionNearOneAndNearZeroStayFiniteAndAccurate) {
  const double k = 1000, v = 1, m_eff = kMass / 2;
  for (double e : {1.0, 1.0 - 1e-9, 0.999, 0.01}) {
    const double z = zeta_of(e);
    const double tc = kPi / (std::sqrt(k / m_eff) * std::sqrt(1 - z * z)), dt = tc / 200;
    const json normal = {
        {"model", "linear_spring_dashpot"}, {"k", k}, {"restitution", e}, {"tensile_clip", false}};
    const Outcome o = run(binary(kD + 1e-5, v, dt, 1e-5 / v + 3 * tc, normal));
    ASSERT_TRUE(o.finite);
    const double w0dt = std::sqrt(k / m_eff) * dt;
    EXPECT_NEAR(o.final_rel_speed / v, e, ((3 + 0.08 / e) * z * w0dt + w0dt * w0dt) * e) << "e = " << e;
    EXPECT_GT(o.final_rel_speed, 0.0) << "the pair must separate, e = " << e;
    EXPECT_LE(o.max_speed, 0.5 * v * (1 + w0dt * w0dt)) << e;
  }
}

// Glass: E = 70 GPa, nu = 0.25, Hertz with Tsuji damping (e = 0.9), at 1 and 5 m/s with
// dt = 0.5 of the limit the kernel reports (the Hertz time at 1 m/s over 20). Peak
// overlap against the elastic Hertz value (damping only lowers it), rebound close to e.
TEST(HardContacts, StiffHertzGlassBelowItsStepLimit) {
  const double E = 7e10, nu = 0.25, es = E / (2 * (1 - nu * nu)), r_eff = kR / 2, m_eff = kMass / 2;
  const json normal = {
      {"model", "hertz"}, {"youngs_modulus", E}, {"poisson_ratio", nu}, {"restitution", 0.9}};
  // the kernel's own limit for this scene
  double dt_limit = 0;
  {
    const Scene s = wbtest::resolve(binary(kD + 1e-6, 1, 1e-9, 1e-8, normal));
    Simulation sim(s, nullptr, RunOptions{});
    dt_limit = sim.time_step_report().at("dt_limit").get<double>();
  }
  ASSERT_GT(dt_limit, 0);
  ASSERT_LT(dt_limit, 1e-6) << "glass should need a sub-microsecond step";
  for (double v : {1.0, 5.0}) {
    const double dmax = std::pow(15 * m_eff * v * v / (16 * es * std::sqrt(r_eff)), 0.4);
    const double tc = 2.943 * dmax / v;
    const Outcome o = run(binary(kD + v * 1e-6, v, 0.5 * dt_limit, 1e-6 + 2 * tc, normal));
    ASSERT_TRUE(o.finite);
    EXPECT_GT(o.final_gap, 0.0) << v;
    EXPECT_LT(-o.min_gap, dmax) << "damping can only reduce the peak overlap, v = " << v;
    EXPECT_GT(-o.min_gap, 0.8 * dmax) << v;
    EXPECT_NEAR(o.final_rel_speed / v, 0.9, 0.03) << "Tsuji damping: close to the input e, v = " << v;
    EXPECT_LE(o.max_speed, 0.5 * v * (1 + 1e-6)) << v;
  }
}

}  // namespace
