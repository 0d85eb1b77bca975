// Hard cases of the gas coupling: a 45 m/s jet into a packed bed, a cell filled far above
// random close packing, particles blown out through the outlet. Each run must stay finite
// and report what its guards did.
#include "run_helpers.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace wetbed;
using nlohmann::json;

namespace {

json contact() {
  return {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
          {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.1}}}};
}

void expect_finite(const Simulation &sim, const std::string &what) {
  const ParticleStore &p = sim.particles();
  for (std::size_t a = 0; a < p.size(); ++a)
    for (double v : {p.x[a], p.y[a], p.z[a], p.vx[a], p.vy[a], p.vz[a]})
      ASSERT_TRUE(std::isfinite(v)) << what << " particle " << a;
  const auto &g = sim.coupling()->gas();
  for (auto f : {g.ux(), g.uy(), g.uz(), g.p(), g.eps()})
    for (double v : f) ASSERT_TRUE(std::isfinite(v)) << what;
}

TEST(CouplingHard, JetAt45MetresPerSecondIntoAPackedBed) {
  const json s = {{"schema_version", 1},
                  {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.0099, 0.12}}}},
                  {"time", {{"dt", 2e-5}, {"end", 0.04}}},
                  {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
                  {"particles",
                   {{{"material", "glass"},
                     {"insert", "lattice"},
                     {"spacing", 3.05e-3},
                     {"jitter", 2e-5},
                     {"region", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.0099, 0.04}}}}}}},
                  {"walls", "box"},
                  {"fluid",
                   {{"cells", {4, 1, 12}},
                    {"density", 1.2},
                    {"viscosity", 1.8e-5},
                    {"every", 5},
                    {"boundaries",
                     {{"z_min", json::array({{{"x", {0, 0.015}}, {"velocity", 0.5}},
                                             {{"x", {0.015, 0.025}}, {"velocity", 45.0}},
                                             {{"x", {0.025, 0.04}}, {"velocity", 0.5}}})},
                      {"z_max", "pressure_outlet"}}}}},
                  {"effects", {{"contact", contact()}, {"drag", {{"model", "beetstra"}}}}}};
  const Scene scene = wbtest::resolve(s);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  ASSERT_GT(sim.particles().size(), 400u);
  const json summary = sim.run();
  expect_finite(sim, "jet");
  const json &fl = summary["fluid"];
  EXPECT_GT(fl["cfl_max"].get<double>(), 0.1);
  double umax = 0;
  for (double w : sim.coupling()->gas().uz()) umax = std::max(umax, w);
  EXPECT_GT(umax, 20.0);  // the jet is there
  // the guards are reported, whatever they did
  EXPECT_TRUE(fl["guards"]["min_eps"].contains("cells_raised"));
  EXPECT_TRUE(fl["guards"]["max_drag_relaxation"].contains("particles_clipped"));
  for (std::size_t a = 0; a < sim.particles().size(); ++a) {
    EXPECT_GE(sim.particles().z[a], 0.0);
    EXPECT_LE(sim.particles().z[a], 0.12);
  }
}

// 125 beads of 3 mm on a 1.6 mm grid inside one 1 cm cell: solids fraction 1.8. The
// min_eps guard raises the cell and counts the volume; the contacts push the beads apart.
TEST(CouplingHard, CellAboveRandomClosePacking) {
  json pos = json::array();
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k)
        pos.push_back({0.0118 + 1.6e-3 * i, 0.0118 + 1.6e-3 * j, 0.0118 + 1.6e-3 * k});
  const json s = {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.04, 0.04}}}},
      {"time", {{"dt", 1e-5}, {"end", 0.005}}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "list"}, {"positions", pos}}}},
      {"walls", "box"},
      {"fluid",
       {{"cells", {4, 4, 4}},
        {"density", 1.2},
        {"viscosity", 1.8e-5},
        {"every", 2},
        {"void_fraction", "pcm"},
        {"boundaries",
         {{"z_min", {{"type", "velocity_inlet"}, {"velocity", 1.0}}}, {"z_max", "pressure_outlet"}}}}},
      {"effects", {{"contact", contact()}, {"drag", {{"model", "beetstra"}}}}}};
  const Scene scene = wbtest::resolve(s);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  const json summary = sim.run();
  expect_finite(sim, "over-packed cell");
  const json &g = summary["fluid"]["guards"]["min_eps"];
  EXPECT_GE(g["cells_raised"].get<int>(), 1);
  const double vp = std::acos(-1.0) / 6 * 27e-9;
  // the first gas step alone removes (0.3 - (1 - 125 vp / V_c)) V_c
  EXPECT_GE(g["solid_volume_removed_m3"].get<double>(), (0.3 - (1 - 125 * vp / 1e-6)) * 1e-6 * (1 - 1e-12));
  EXPECT_GT(g["max_share_of_solid_volume"].get<double>(), 0.5);
  for (double e : sim.coupling()->gas().eps()) EXPECT_GE(e, 0.3);
}

// A 20 m/s updraft (above the beads' terminal velocity, ~13.6 m/s) carries the beads out
// through the outlet: the coupling's per-particle arrays follow the removals.
TEST(CouplingHard, ParticlesCrossingTheOutlet) {
  const json s = {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.03, 0.03, 0.06}}}},
      {"time", {{"dt", 2e-5}, {"end", 0.12}}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
      {"particles",
       {{{"material", "glass"},
         {"insert", "random_pack"},
         {"count", 150},
         {"seed", 2},
         {"region", {{"lo", {0, 0, 0}}, {"hi", {0.03, 0.03, 0.03}}}}}}},
      {"walls", json::array({{{"name", "floor"}, {"plane", "z_min"}},
                             {{"name", "left"}, {"plane", "x_min"}},
                             {{"name", "right"}, {"plane", "x_max"}},
                             {{"name", "front"}, {"plane", "y_min"}},
                             {{"name", "back"}, {"plane", "y_max"}},
                             {{"name", "top"}, {"plane", "z_max"}, {"outlet", true}}})},
      {"fluid",
       {{"cells", {3, 3, 6}},
        {"density", 1.2},
        {"viscosity", 1.8e-5},
        {"every", 5},
        {"initial_velocity", {0, 0, 20}},
        {"boundaries",
         {{"z_min", {{"type", "velocity_inlet"}, {"velocity", 20.0}}}, {"z_max", "pressure_outlet"}}}}},
      {"effects", {{"contact", contact()}, {"drag", {{"model", "beetstra"}}}}}};
  const Scene scene = wbtest::resolve(s);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  const json summary = sim.run();
  expect_finite(sim, "outlet");
  EXPECT_GT(summary["particles_removed"].get<int>(), 75);
  EXPECT_EQ(sim.coupling()->exchange().drag_z().size(), sim.particles().size());
  EXPECT_EQ(summary["fluid"]["guards"]["min_eps"]["cells_raised"], 0);
}

}  // namespace
