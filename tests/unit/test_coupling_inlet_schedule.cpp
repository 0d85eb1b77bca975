// Inlet velocity schedules (fluid.boundaries.<face>[i].velocity = {"ramp": [[t, v], ...]}):
// the piecewise-linear value, a gas-only column whose outlet flux follows the ramp to
// solver tolerance (area-weighted on a partly covered cell face, next to a constant
// patch), the time a coupled run evaluates it at, the start-up checks at the schedule's
// maximum, and every scene error with its JSON path.
#include "coupling_helpers.hpp"
#include "gas_cases.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/gas.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace wetbed;
using nlohmann::json;

namespace {

// The schedule of the tests: up from 0.5 to 2 m/s in 10 ms, down to 1 m/s by 20 ms.
std::vector<std::array<double, 2>> test_ramp() { return {{0.0, 0.5}, {0.01, 2.0}, {0.02, 1.0}}; }

// Its value from the closed form of each piece.
double ramp_value(double t) {
  if (t <= 0) return 0.5;
  if (t <= 0.01) return 0.5 + 1.5 * t / 0.01;
  if (t <= 0.02) return 2.0 - 1.0 * (t - 0.01) / 0.01;
  return 1.0;
}

TEST(InletSchedule, PiecewiseLinearAndConstantOutside) {
  gas::InletPatch p;
  p.ramp = test_ramp();
  for (double t : {-1.0, 0.0, 0.0025, 0.01, 0.013, 0.02, 5.0})
    EXPECT_NEAR(p.velocity_at(t), ramp_value(t), 1e-14) << t;
  gas::InletPatch one;
  one.ramp = {{0.3, 4.0}};
  EXPECT_EQ(one.velocity_at(0.0), 4.0);
  EXPECT_EQ(one.velocity_at(9.0), 4.0);
  gas::InletPatch fixed;
  fixed.velocity = 3.0;
  EXPECT_EQ(fixed.velocity_at(7.0), 3.0);
}

// A 6 x 2 x 10 cm column, 4 x 2 x 10 cells, free-slip walls: a constant 1 m/s patch on
// x in [0, 2.5 cm] and the schedule on x in [2.5, 6 cm], so the second cell face
// ([1.5, 3] cm) is two thirds ramp. The gas is incompressible at eps = 1: the outlet flux
// equals the inflow at the time the step ends, whatever the inside does.
TEST(InletSchedule, GasColumnOutletFluxFollowsTheRamp) {
  gas::GasSettings s = gas::test::column({4, 2, 10}, {0.06, 0.02, 0.1}, 1.0);
  auto &inlet = s.faces[int(gas::FaceId::z_min)];
  inlet.patches = {gas::InletPatch{{0.0, -1e300}, {0.025, 1e300}, 1.0},
                   gas::InletPatch{{0.025, -1e300}, {0.06, 1e300}, 2.0, test_ramp()}};
  s.tolerance = s.momentum_tolerance = 1e-12;
  EXPECT_EQ(gas::max_inlet_speed(s), 2.0);
  gas::GasSolver g(s);
  const double dt = 5e-4, area_const = 0.025 * 0.02, area_ramp = 0.035 * 0.02, cell_area = 0.015 * 0.01;
  const auto n = g.cells();
  double worst = 0, scale = 0;
  for (int step = 1; step <= 50; ++step) {  // to 25 ms: up, down and past the last point
    const double t = step * dt;
    g.set_inlet_time(t);
    g.advance(dt);
    double out = 0;
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        out += g.w_face()[std::size_t(i) +
                          std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(n[2]))] *
               cell_area;
    const double in = 1.0 * area_const + ramp_value(t) * area_ramp;
    worst = std::max(worst, std::abs(out - in));
    scale = std::max(scale, in);
    // the inlet faces themselves: cell 0 constant, cell 1 area-weighted, cells 2-3 the ramp
    EXPECT_NEAR(g.w_face()[0], 1.0, 1e-12);
    EXPECT_NEAR(g.w_face()[1], (0.01 * 1.0 + 0.005 * ramp_value(t)) / 0.015, 1e-12) << t;
    EXPECT_NEAR(g.w_face()[3], ramp_value(t), 1e-12) << t;
  }
  EXPECT_LT(worst, 1e-9 * scale);
}

std::vector<std::string> issues_of(const json &scene) { return wbtest::coupled_issues(scene); }

::testing::AssertionResult has_issue(const std::vector<std::string> &issues, const std::string &path,
                                     const std::string &fragment) {
  for (const auto &i : issues)
    if (i.rfind(path + ":", 0) == 0 && i.find(fragment) != std::string::npos)
      return ::testing::AssertionSuccess();
  std::string got;
  for (const auto &i : issues) got += "\n  " + i;
  return ::testing::AssertionFailure()
         << "no issue at " << path << " containing '" << fragment << "'; issues:" << got;
}

json with_velocity(const json &velocity) {
  json s = wbtest::coupled_scene();
  s["fluid"]["boundaries"]["z_min"]["velocity"] = velocity;
  return s;
}

json ramp_json(const std::vector<std::array<double, 2>> &r) {
  json a = json::array();
  for (const auto &q : r) a.push_back({q[0], q[1]});
  return {{"ramp", a}};
}

TEST(InletSchedule, SceneErrorsNameThePath) {
  const std::string v = "fluid.boundaries.z_min.velocity";
  EXPECT_TRUE(has_issue(issues_of(with_velocity({{"ramp", {{0, 0.5}, {0, 1.0}}}})), v + ".ramp[1][0]",
                        "increase strictly"));
  EXPECT_TRUE(
      has_issue(issues_of(with_velocity({{"ramp", {{0, 0.5}, {0.1, -1.0}}}})), v + ".ramp[1][1]", ">= 0"));
  EXPECT_TRUE(has_issue(issues_of(with_velocity({{"ramp", {{0, 0.5}, {0.1, 1.0, 2.0}}}})), v + ".ramp[1]",
                        "[t (s), v (m/s)]"));
  EXPECT_TRUE(has_issue(issues_of(with_velocity({{"ramp", {{0, 0.0}, {0.1, 0.0}}}})), v + ".ramp",
                        "every velocity of the schedule is 0"));
  EXPECT_TRUE(
      has_issue(issues_of(with_velocity({{"ramp", json::array()}})), v + ".ramp", "at least one point"));
  EXPECT_TRUE(has_issue(issues_of(with_velocity({{"ramp", 3}})), v + ".ramp", "array"));
  EXPECT_TRUE(has_issue(issues_of(with_velocity({{"rmap", {{0, 1}}}})), v + ".rmap", "ramp"));
  EXPECT_TRUE(has_issue(issues_of(with_velocity("fast")), v, "a schedule {\"ramp\""));
  EXPECT_TRUE(has_issue(issues_of(with_velocity(-2.0)), v, "> 0"));
  // every bad point is reported, not just the first
  const auto many = issues_of(with_velocity({{"ramp", {{0, -1}, {-1, 1}, {"a", 1}}}}));
  EXPECT_TRUE(has_issue(many, v + ".ramp[0][1]", ">= 0"));
  EXPECT_TRUE(has_issue(many, v + ".ramp[2][0]", "number"));
  // the patch form
  json s = wbtest::coupled_scene();
  s["fluid"]["boundaries"]["z_min"] =
      json::array({{{"x", {0.0, 0.01}}, {"velocity", 0.5}},
                   {{"x", {0.01, 0.02}}, {"velocity", {{"ramp", {{0.2, 1}, {0.1, 2}}}}}}});
  EXPECT_TRUE(
      has_issue(issues_of(s), "fluid.boundaries.z_min[1].velocity.ramp[1][0]", "previous point is at 0.2 s"));
}

TEST(InletSchedule, ResolvedFormAndChecksAtTheMaximum) {
  const Scene s = wbtest::resolve_coupled(with_velocity(ramp_json(test_ramp())));
  const auto &patch = s.fluid->gas.faces[int(gas::FaceId::z_min)].patches.at(0);
  EXPECT_EQ(patch.ramp, test_ramp());
  EXPECT_EQ(patch.velocity, 2.0);  // the maximum, for the start-up checks
  EXPECT_EQ(s.resolved["fluid"]["boundaries"]["z_min"]["patches"][0]["velocity"], ramp_json(test_ramp()));
  json input = s.resolved;
  input.erase("models");
  EXPECT_EQ(wbtest::resolve_coupled(input).resolved, s.resolved);
  // CFL: every * dt * umax / dx with dx = 5 mm, dt = 2e-5, every = 5: 5 m/s is CFL 0.1;
  // a schedule starting at 1 m/s that reaches 300 m/s (CFL 6 > 5) is refused at start-up
  EXPECT_TRUE(issues_of(with_velocity({{"ramp", {{0, 1.0}, {1.0, 5.0}}}})).empty());
  EXPECT_TRUE(
      has_issue(issues_of(with_velocity({{"ramp", {{0, 1.0}, {1.0, 300.0}}}})), "fluid.every", "300 m/s"));
}

// In a coupled run the inlet is evaluated at the time each gas step ends: with
// v(t) = 0.5 + 100 t the inflow the gas holds reads back a time that is a whole number of
// gas steps and within one gas step of the clock.
TEST(InletSchedule, CoupledRunEvaluatesAtTheGasStepEnd) {
  json scene = with_velocity(ramp_json({{0.0, 0.5}, {1.0, 100.5}}));
  scene["particles"][0]["count"] = 20;
  scene["time"]["dt"] = 1e-5;  // inside the 2 mm beads' contact limit
  const Scene s = wbtest::resolve_coupled(scene);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(s, nullptr, opt);
  const double dt = s.dt, dt_gas = s.fluid->every * dt;
  for (int k = 0; k < 23; ++k) sim.step();
  const auto &g = sim.coupling()->gas();
  const double inflow = g.w_face()[0] * g.eps()[0];  // superficial: w * eps of the cell above
  const double t_read = (inflow - 0.5) / 100;
  const double steps = t_read / dt_gas;
  EXPECT_NEAR(steps, std::round(steps), 1e-6);
  EXPECT_GT(t_read, sim.time() - 1e-12);
  EXPECT_LE(t_read, sim.time() + dt_gas + 1e-12);
}

}  // namespace
