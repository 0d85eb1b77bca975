// Kernel: analysis stages run on their schedule, t = start + k every, and the step count
// and simulated time agree with time.end / time.dt (CLI run).
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

using nlohmann::json;

namespace {

// One sphere falling freely: no contact, 15000 steps of dt = 2e-5 s, a sample every
// 0.005 s (every 250 steps), as in configs/verify/settling_bed.json.
json falling_sphere() {
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, -2}}, {"hi", {0.01, 0.01, 0.01}}}},
      {"time", {{"dt", 2e-5}, {"end", 0.3}}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "list"}, {"positions", {{0.005, 0.005, 0.005}}}}}},
      {"effects",
       {{"contact", {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}}}},
        {"analysis", {{{"model", "trajectory"}, {"every", 0.005}, {"ids", {0}}}}}}}};
}

TEST(KernelSchedule, StepCountAndFreeFall) {
  const auto r =
      wbtest::run_scene(wbtest::write_scene("schedule_scene", falling_sphere()).string(), "schedule_run", {});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = wbtest::read_json(r.dir / "summary.json");
  EXPECT_EQ(s.at("steps").get<long long>(), 15000);
  EXPECT_NEAR(s.at("simulated_time").get<double>(), 0.3, 1e-9);
  // velocity Verlet integrates constant gravity exactly: z = z0 - g t^2 / 2, v = -g t, up
  // to the round-off of 15000 additions (n eps ~ 2e-12 relative)
  const auto tr = wbtest::read_trajectory(r.dir / "trajectory.csv").at(0);
  ASSERT_GT(tr.size(), 50u);
  for (const auto &q : tr) {
    ASSERT_NEAR(q.vz, -9.81 * q.t, 1e-11 * (1 + std::abs(q.vz)));
    ASSERT_NEAR(q.z, 0.005 - 0.5 * 9.81 * q.t * q.t, 1e-11 * (1 + std::abs(q.z)));
  }
}

// Samples fall on their grid start + k every: the time is step * dt (not accumulated,
// which drifted by n eps t and once put 8 of 121 samples of settling_bed.json one step
// late), and a sample is taken on the step nearest its scheduled time.
TEST(KernelSchedule, SamplesOnTheirGrid) {
  const auto r = wbtest::run_scene(wbtest::write_scene("schedule_scene2", falling_sphere()).string(),
                                   "schedule_run2", {});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto tr = wbtest::read_trajectory(r.dir / "trajectory.csv").at(0);
  EXPECT_EQ(tr.size(), 61u) << "t = 0, 0.005, ..., 0.3";
  int late = 0;
  for (const auto &q : tr) {
    const double k = std::round(q.t / 0.005);
    if (std::abs(q.t - k * 0.005) > 0.5 * 2e-5) {
      ++late;
      ADD_FAILURE() << "sample at t = " << q.t << " s, not on the grid k * 0.005 s";
    }
  }
  EXPECT_EQ(late, 0);
}

}  // namespace
