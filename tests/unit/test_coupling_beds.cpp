// A fixed packed bed: 1,200 spheres frozen on a simple cubic lattice (no gravity, a density
// of 1e12 kg/m^3 so the drag cannot move them), gas blown through at U. With the ergun
// closure the pressure gradient inside the bed must be the Ergun equation
//   -dp/dz = 150 mu U phi^2 / (eps^3 d^2) + 1.75 rho U^2 phi / (eps^3 d)
// (eps from the lattice; the cells of two lattice spacings hold 8 whole spheres each, so
// the divided void fraction is exact there), for models A and B, over U = 0.05 .. 2 m/s.
#include "coupling_helpers.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr double kD = 3e-3, kS = kD * 1.0001;  // diameter, lattice spacing (the default)

json packed_bed(double u, const char *model) {
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {10 * kS, 10 * kS, 20 * kS}}}},
      {"time", {{"dt", 1e-4}, {"end", 0.02}}},
      {"gravity", {0, 0, 0}},
      {"materials", {{"frozen", {{"density", 1e12}, {"diameter", kD}}}}},
      {"particles",
       {{{"material", "frozen"},
         {"insert", "lattice"},
         {"region", {{"lo", {0, 0, 4 * kS}}, {"hi", {10 * kS, 10 * kS, 16 * kS}}}}}}},
      {"fluid",
       {{"cells", {5, 5, 10}},
        {"density", 1.2},
        {"viscosity", 1.8e-5},
        {"every", 1},
        {"model", model},
        {"initial_velocity", {0, 0, u}},
        {"boundaries",
         {{"z_min", {{"type", "velocity_inlet"}, {"velocity", u}}},
          {"z_max", "pressure_outlet"},
          {"walls", "free_slip"}}}}},
      {"effects",
       {{"contact", {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}}}},
        {"drag", {{"model", "ergun"}}}}}};
}

TEST(CouplingBeds, FixedPackedBedFollowsErgun) {
  const double mu = 1.8e-5, rho = 1.2;
  const double phi = std::numbers::pi / 6 * std::pow(kD / kS, 3), eps = 1 - phi;
  for (const char *model : {"A", "B"})
    for (double u : {0.05, 0.3, 1.0, 2.0}) {
      const Scene scene = wbtest::resolve_coupled(packed_bed(u, model));
      RunOptions opt;
      opt.threads = 1;
      Simulation sim(scene, nullptr, opt);
      ASSERT_EQ(sim.particles().size(), 1200u);
      sim.run();
      const auto &g = sim.coupling()->gas();
      const auto p = g.p();
      const auto eps_c = g.eps();
      // cells (2, 2, 3) and (2, 2, 6): inside the bed, three cells (6 spacings) apart
      const std::size_t c3 = 2 + 5 * (2 + 5 * 3), c6 = 2 + 5 * (2 + 5 * 6);
      EXPECT_NEAR(eps_c[c3], eps, 1e-12);
      EXPECT_NEAR(eps_c[c6], eps, 1e-12);
      const double grad = (p[c3] - p[c6]) / (6 * kS);
      const double ergun = 150 * mu * u * phi * phi / (eps * eps * eps * kD * kD) +
                           1.75 * rho * u * u * phi / (eps * eps * eps * kD);
      EXPECT_NEAR(grad, ergun, 0.01 * ergun) << "model " << model << ", U = " << u;
      // frozen: the particles did not move
      EXPECT_LT(std::fabs(sim.particles().vz[0]), 1e-9);
    }
}

}  // namespace
