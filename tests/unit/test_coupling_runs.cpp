// Whole coupled runs (Simulation with a fluid): a single sphere settling in a viscous gas
// reaches the Stokes slip (the test closure's f_hat = 1/eps is exact Stokes drag), and the
// run reports the gas part of summary.json; a fluid adds its timer rows.
#include "coupling_helpers.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr double kPi = std::numbers::pi;

// One 3 mm glass bead at rest in the middle of a closed 6 x 6 x 12 cm box of a gas with
// mu = 1 Pa s (Re ~ 1e-4), 2 cm cells: V_p / V_cell = 0.2 %.
json settling_scene(double mu, const char *model) {
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.06, 0.06, 0.12}}}},
      {"time", {{"dt", 1e-5}, {"end", 0.012}}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "list"}, {"positions", {{0.031, 0.029, 0.07}}}}}},
      {"walls", "box"},
      {"fluid",
       {{"cells", {3, 3, 6}},
        {"density", 1.2},
        {"viscosity", mu},
        {"every", 2},
        {"model", model},
        {"void_fraction", "pcm"},
        {"boundaries", {{"z_max", "pressure_outlet"}}}}},
      {"effects",
       {{"contact", {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}}}},
        {"drag", {{"model", "test_drag"}, {"mode", "stokes"}}}}}};
}

TEST(CouplingRuns, SingleSphereReachesTheStokesSlip) {
  for (const char *model : {"A", "B"}) {
    const double mu = 1.0, d = 3e-3, rp = 2505, rg = 1.2, g = 9.81;
    const Scene scene = wbtest::resolve_coupled(settling_scene(mu, model));
    RunOptions opt;
    opt.threads = 1;
    Simulation sim(scene, nullptr, opt);
    const json summary = sim.run();
    const double vt = (rp - rg) * g * d * d / (18 * mu);  // Stokes terminal velocity
    const double tau = rp * d * d / (18 * mu);            // relaxation time, the run is ~10 tau
    ASSERT_GT(scene.end, 9 * tau);
    const auto &ex = sim.coupling()->exchange();
    // the local slip from the kept drag: model A F = 3 pi mu d (u_g - v_p); model B
    // F = 3 pi mu d (u_g - v_p) / eps_p - V_p rho_g g (Zhou et al. 2010)
    const double vp = kPi / 6 * d * d * d, weight = rp * vp * g;
    const bool b = std::string(model) == "B";
    const double eps_p = ex.particle_eps()[0];
    const double slip =
        b ? (ex.drag_z()[0] - rg * g * vp) * eps_p / (3 * kPi * mu * d) : ex.drag_z()[0] / (3 * kPi * mu * d);
    EXPECT_NEAR(slip, vt, 0.01 * vt) << "model " << model;
    // buoyancy: model A through -V_p grad p (the hydrostatic gas rho_g g V_p plus the
    // pressure the particle's own push raises in its cell, of order V_p/V_cell of its
    // weight), model B as rho_g g V_p directly
    if (!b)
      EXPECT_NEAR(ex.pgrad_z()[0], rg * g * vp, 2 * vp / 8e-6 * weight);
    else
      EXPECT_EQ(ex.pgrad_z()[0], 0.0);
    // the particle falls at the terminal velocity (the gas it drags along moves with it)
    EXPECT_LT(sim.particles().vz[0], 0);
    EXPECT_GT(sim.particles().vz[0], -1.2 * vt);
    const json &fl = summary["fluid"];
    EXPECT_EQ(fl["gas_steps"], 1 + std::llround(scene.end / 1e-5) / 2);  // steps 0, 2, 4, ...
    EXPECT_EQ(fl["guards"]["min_eps"]["cells_raised"], 0);
    EXPECT_EQ(fl["guards"]["max_drag_relaxation"]["particles_clipped"], 0);
    for (const char *row :
         {"void_fraction", "gas.solve", "drag", "coupling.distribute", "coupling.interpolate"})
      EXPECT_TRUE(summary["stages"].contains(row)) << row;
  }
}

}  // namespace
