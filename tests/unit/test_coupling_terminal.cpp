// A single sphere falling through still gas in a full coupled run (gas solver, void
// fraction, drag stage, -V_p grad p) reaches the terminal velocity of the real
// schiller_naumann closure, at a Reynolds number (~20) where its inertia correction
// (1 + 0.15 Re^0.687 ~ 2.2) is far from Stokes: the balance
//   (rho_p - rho_g) V_p g = 3 pi mu d (1 + 0.15 Re^0.687) w,   Re = rho_g d w / mu
// is solved in the test. The fluid is dense and viscous (rho_g = 100 kg/m^3, mu = 6e-3
// Pa s) so that the sphere's relaxation time (~0.045 s) and fall (~10 cm) fit a small box
// and a few thousand steps.
#include "coupling_helpers.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = 3e-3, kRhoP = 1200, kRhoG = 100, kMu = 6e-3, kG = 9.81;

// Terminal slip of the Schiller-Naumann balance (fixed point; the map contracts).
double schiller_naumann_terminal() {
  const double stokes = (kRhoP - kRhoG) * kG * kD * kD / (18 * kMu);
  double w = stokes;
  for (int it = 0; it < 200; ++it) w = stokes / (1 + 0.15 * std::pow(kRhoG * kD * w / kMu, 0.687));
  return w;
}

// 6 x 6 x 24 cm box of 2 cm cells (V_p / V_cell = 0.18 %), closed but for an outlet on
// top; the sphere starts at rest 4 cm below the top. Soft contact (no contact happens)
// so that dt = 1e-4 s passes the start-up check; the gas steps with every DEM step.
json falling_scene(const char *drag) {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.06, 0.06, 0.24}}}},
          {"time", {{"dt", 1e-4}, {"end", 0.35}}},
          {"materials", {{"bead", {{"density", kRhoP}, {"diameter", kD}}}}},
          {"particles", {{{"material", "bead"}, {"insert", "list"}, {"positions", {{0.031, 0.029, 0.20}}}}}},
          {"walls", "box"},
          {"fluid",
           {{"cells", {3, 3, 12}},
            {"density", kRhoG},
            {"viscosity", kMu},
            {"every", 1},
            {"void_fraction", "divided"},
            {"boundaries", {{"z_max", "pressure_outlet"}}}}},
          {"effects",
           {{"contact", {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 10}, {"restitution", 0.9}}}}},
            {"drag", {{"model", drag}}}}}};
}

TEST(CouplingTerminal, FallingSphereReachesTheSchillerNaumannTerminalVelocity) {
  const double wt = schiller_naumann_terminal();
  const double re = kRhoG * kD * wt / kMu;
  ASSERT_GT(re, 15);  // well outside Stokes: the correction is > 2
  ASSERT_LT(re, 30);
  const Scene scene = wbtest::resolve_coupled(falling_scene("schiller_naumann"));
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  const json summary = sim.run();
  // after ~7.8 relaxation times (tau = m / K at the terminal state) the approach is done
  const double vp = kPi / 6 * kD * kD * kD, m = kRhoP * vp;
  const double k_term = 3 * kPi * kMu * kD * (1 + 0.15 * std::pow(re, 0.687));
  ASSERT_GT(scene.end, 7 * m / k_term);
  const auto &ex = sim.coupling()->exchange();
  // the slip the closure sees, from the kept drag (model A: F = K (u_g - v_p), K as at
  // the terminal slip): within 0.5 % of the balance (measured: 0.05 %, 0.40958 against
  // 0.40981 m/s)
  const double slip = ex.drag_z()[0] / k_term;
  EXPECT_NEAR(slip, wt, 0.005 * wt);
  // the buoyancy -V_p grad p is the hydrostatic rho_g g V_p within the disturbance of
  // the sphere's own push on its cell (V_p/V_cell of its weight)
  EXPECT_NEAR(ex.pgrad_z()[0], kRhoG * kG * vp, 2 * vp / 8e-6 * m * kG);
  // the sphere itself falls at the terminal velocity plus the downward velocity of the gas
  // it drags along (measured: 0.4135 m/s, 0.9 % above)
  const double vz = sim.particles().vz[0];
  EXPECT_LT(vz, -wt);
  EXPECT_GT(vz, -1.05 * wt);
  EXPECT_EQ(summary["fluid"]["guards"]["max_drag_relaxation"]["particles_clipped"], 0);
}

}  // namespace
