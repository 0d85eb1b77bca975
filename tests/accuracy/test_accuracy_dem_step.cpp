// Accuracy of the DEM step: restitution and collision-time errors of a binary linear
// spring-dashpot collision (configs/verify/normal_collision.json, no tensile clip)
// against closed forms (docs/closures.md) for dt = t_c/10 ... t_c/400, with the wall time
// each run took: what accuracy costs in time. Label `accuracy` (not in the default run).
//
// The contact starts half-way through a step in every run (initial gap = (N + 1/2) dt v):
// where the contact falls on the step grid changes the error by up to 2 zeta w0 dt
// (see tests/regression/test_verify_collisions.cpp), and fixing that phase leaves the
// error a smooth function of dt whose order can be measured. Expected: first order
// (the dashpot sees the half-step velocity and switches on and off at whole steps).
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace {

using wbtest::num;
constexpr double kPi = std::numbers::pi;
constexpr double kD = 3e-3, kR = 1.5e-3, kRho = 2505, kK = 1000;
const double kMass = kRho * kPi / 6 * kD * kD * kD;

double zeta_of(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

struct Point {
  double steps_per_tc, wall, e_err, tc_err;
};

// Least-squares slope of log|err| against log(dt).
double order(const std::vector<Point> &pts, double Point::*err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(pts.size());
  for (const auto &p : pts) {
    const double x = std::log(1 / p.steps_per_tc), y = std::log(std::abs(p.*err));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::vector<Point> sweep(double e) {
  const double m_eff = kMass / 2, v = 1.0;  // normal_collision.json: 0.5 m/s each
  const double eta = 2 * zeta_of(e) * std::sqrt(kK * m_eff);
  const double tc = kPi / std::sqrt(kK / m_eff - std::pow(eta / (2 * m_eff), 2));
  std::vector<Point> pts;
  std::printf(
      "\n  e = %.2f, t_c = %.4e s (linear spring-dashpot, k = %.0f N/m, two glass spheres d = 3 mm)\n", e, tc,
      kK);
  // wall: the time loop of the run (one trajectory sample per step included)
  std::printf("  %8s %10s %12s %14s %14s\n", "t_c/dt", "steps", "wall [s]", "e error", "t_c error");
  for (double div : {10.0, 20.0, 50.0, 100.0, 200.0, 400.0}) {
    const double dt = tc / div;
    const double gap0 = (std::round(2e-4 / (v * dt)) + 0.5) * dt * v;
    const double x = kR + 0.5 * gap0;
    const auto r = wbtest::run_scene(
        "configs/verify/normal_collision.json", "accuracy",
        {"effects.contact.normal.restitution=" + num(e), "effects.contact.normal.tensile_clip=false",
         "time.dt=" + num(dt), "time.end=" + num(gap0 / v + 2 * tc),
         // t_c/10 is over the law's limit of t_c/20 on purpose: the sweep shows why
         "time.allow_unstable=true", "effects.analysis[0].every=" + num(dt),
         "particles[0].positions=[[" + num(-x) + ",0,0],[" + num(x) + ",0,0]]"});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (r.exit_code != 0) return pts;
    const auto s = wbtest::read_json(r.dir / "summary.json");
    const auto tr = wbtest::read_trajectory(r.dir / "trajectory.csv");
    const auto &a = tr.at(0), &b = tr.at(1);
    std::vector<double> t, gap;
    for (std::size_t k = 0; k < a.size(); ++k) {
      t.push_back(a[k].t);
      gap.push_back(b[k].x - a[k].x - 2 * kR);
    }
    const auto w = wbtest::contact_window(t, gap);
    EXPECT_TRUE(w.found);
    const double e_meas = (b.back().vx - a.back().vx) / v;
    Point p{div, s.at("wall_seconds").get<double>(), e_meas / e - 1, w.duration() / tc - 1};
    std::printf("  %8.0f %10lld %12.3e %+14.3e %+14.3e\n", div, s.at("steps").get<long long>(), p.wall,
                p.e_err, p.tc_err);
    pts.push_back(p);
  }
  return pts;
}

TEST(AccuracyDemStep, RestitutionAndCollisionTimeConvergeFirstOrderInDt) {
  for (double e : {0.5, 0.9}) {
    const auto pts = sweep(e);
    ASSERT_EQ(pts.size(), 6u);
    const double pe = order(pts, &Point::e_err), pt = order(pts, &Point::tc_err);
    std::printf("  observed order: restitution %.2f, collision time %.2f\n", pe, pt);
    EXPECT_NEAR(pe, 1.0, 0.3) << "e = " << e;
    EXPECT_NEAR(pt, 1.0, 0.3) << "e = " << e;
    // the error falls as dt falls, by about the dt ratio 40 from t_c/10 to t_c/400
    EXPECT_LT(std::abs(pts.back().e_err), std::abs(pts.front().e_err) / 15);
    EXPECT_LT(std::abs(pts.back().tc_err), std::abs(pts.front().tc_err) / 15);
    for (std::size_t k = 1; k < pts.size(); ++k)
      EXPECT_LT(std::abs(pts[k].tc_err), std::abs(pts[k - 1].tc_err)) << "t_c/" << pts[k].steps_per_tc;
  }
}

}  // namespace
