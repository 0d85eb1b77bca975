// Gas solver (gas.hpp) with a prescribed particle phase: a fixed packed bed against the
// Ergun equation, and a 45 m/s distributor jet into a low-eps bed at CFL > 1.
#include <gtest/gtest.h>

#include <wetbed/kernel/gas.hpp>

#include "gas_cases.hpp"

#include <cmath>

using namespace wetbed::gas;
using namespace wetbed::gas::test;

namespace {
// Ergun (1952) pressure gradient of a packed bed, superficial velocity U, particle d.
double ergun(double U, double eps, double d, double mu, double rho) {
  return 150.0 * mu * (1 - eps) * (1 - eps) * U / (eps * eps * eps * d * d) +
         1.75 * rho * (1 - eps) * U * U / (eps * eps * eps * d);
}
}  // namespace

// A bed of gas fraction 0.45 between z = 0.1 and 0.3 m of an empty column, k chosen from the
// Ergun equation: model A balances eps dp/dz = -k u - eps rho g with u = U/eps, so
// k = eps^2 (dP/L) / U; model B dp/dz = -k u - eps rho g, so k = eps (dP/L) / U. The
// steady pressure gradient inside the bed is Ergun's plus the gas weight.
class GasErgun : public ::testing::TestWithParam<char> {};

TEST_P(GasErgun, PressureDropOverVelocities) {
  const char model = GetParam();
  const double eps_bed = 0.45, d = 3e-3;
  for (double U : {0.05, 0.3, 1.0, 2.4}) {
    GasSettings s = column({2, 2, 40}, {0.02, 0.02, 0.4}, U);
    s.model = model;
    s.tolerance = s.momentum_tolerance = 1e-12;
    GasSolver g(s);
    const double mu = s.viscosity, rho = s.density;
    const double dPdL = ergun(U, eps_bed, d, mu, rho);
    const double k_bed = (model == 'A' ? eps_bed * eps_bed : eps_bed) * dPdL / U;
    std::vector<double> eps(g.n_cells(), 1.0), k(g.n_cells(), 0.0), zero(g.n_cells(), 0.0);
    for (int kz = 10; kz < 30; ++kz)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
          eps[cell(g, i, j, kz)] = eps_bed;
          k[cell(g, i, j, kz)] = k_bed;
        }
    g.set_void_fraction(eps);
    g.set_exchange(k, zero, zero, zero);
    g.initialise(0, 0, U);
    const int steps = run_to_steady(g, 1e-3, 4000, 1e-12);
    EXPECT_LT(steps, 4000) << "U " << U;
    const double dz = 0.01;
    const double gradient = (g.p()[cell(g, 0, 0, 13)] - g.p()[cell(g, 0, 0, 26)]) / (13 * dz);
    const double weight = (model == 'A' ? 1.0 : eps_bed) * rho * 9.81;
    EXPECT_NEAR(gradient, dPdL + weight, 1e-8 * dPdL) << "U " << U << " model " << model;
    EXPECT_NEAR(g.uz()[cell(g, 1, 1, 20)], U / eps_bed, 1e-9 * U);
    // the whole bed, entrance and exit included: the solver takes a face's k and eps as
    // the mean of its two cells, so the bed's edges count as the discrete sum below; the
    // gas also accelerates into the bed (a momentum-flux change of order rho U^2/eps^2)
    double expected = 0;
    for (int f = 6; f <= 34; ++f) {
      const double ef = 0.5 * (eps[cell(g, 0, 0, f - 1)] + eps[cell(g, 0, 0, f)]);
      const double kf = 0.5 * (k[cell(g, 0, 0, f - 1)] + k[cell(g, 0, 0, f)]);
      expected += (model == 'A' ? kf * U / (ef * ef) + rho * 9.81 : kf * U / ef + ef * rho * 9.81) * dz;
    }
    const double drop = g.p()[cell(g, 0, 0, 5)] - g.p()[cell(g, 0, 0, 34)];
    EXPECT_NEAR(drop, expected, 3 * rho * U * U / (eps_bed * eps_bed)) << "U " << U;
    EXPECT_NEAR(drop, dPdL * 0.2, 0.05 * dPdL * 0.2 + rho * 9.81 * 0.3) << "U " << U;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, GasErgun, ::testing::Values('A', 'B'));

// The source study's distributor (10 mm spout at 45 m/s between two sections at 2.4 m/s)
// blowing into a bed of gas fraction 0.4 with a Gidaspow-like exchange coefficient, at a
// gas step whose CFL number is well above 1: every step stays finite and bounded, the flow
// leaving equals the flow entering, and the pressure drop stays near the bed's Ergun value.
TEST(GasJet, FortyFiveMetresPerSecondIntoLowEpsStaysStable) {
  GasSettings s;
  s.cells = {15, 2, 30};
  s.hi = {0.15, 0.02, 0.3};
  for (int f = 0; f < 4; ++f) s.faces[std::size_t(f)].kind = FaceKind::no_slip;
  auto &in = s.faces[int(FaceId::z_min)];
  in.kind = FaceKind::velocity_inlet;
  in.patches = {InletPatch{{0.0, -1e300}, {0.07, 1e300}, 2.4},
                InletPatch{{0.07, -1e300}, {0.08, 1e300}, 45.0},
                InletPatch{{0.08, -1e300}, {0.15, 1e300}, 2.4}};
  s.faces[int(FaceId::z_max)].kind = FaceKind::pressure_outlet;
  GasSolver g(s);
  const double eps_bed = 0.4, d = 3e-3, mu = s.viscosity, rho = s.density;
  std::vector<double> eps(g.n_cells(), 1.0), k(g.n_cells(), 0.0), zero(g.n_cells(), 0.0);
  for (int kz = 0; kz < 10; ++kz)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 15; ++i) {
        eps[cell(g, i, j, kz)] = eps_bed;
        // Ergun's coefficient at a 10 m/s slip: beta = 150 (1-e)^2 mu/(e d^2) + 1.75 (1-e) rho |u|/d
        k[cell(g, i, j, kz)] = 150 * (1 - eps_bed) * (1 - eps_bed) * mu / (eps_bed * d * d) +
                               1.75 * (1 - eps_bed) * rho * 10 / d;
      }
  g.set_void_fraction(eps);
  g.set_exchange(k, zero, zero, zero);
  const double dt = 5e-4;  // jet's interstitial 112 m/s: CFL ~ 5.6
  const double inflow = (0.14 * 2.4 + 0.01 * 45.0) * 0.02;
  double cfl_max = 0;
  for (int step = 0; step < 150; ++step) {
    const StepReport rep = g.advance(dt);
    cfl_max = std::max(cfl_max, rep.cfl);
    EXPECT_LE(rep.residual, 10 * s.tolerance);
    double umax = 0;
    for (double v : g.w_face()) umax = std::max(umax, std::abs(v));
    for (double v : g.u_face()) umax = std::max(umax, std::abs(v));
    ASSERT_LT(umax, 300.0) << "step " << step;  // bounded: no faster than 2.7x the jet
  }
  EXPECT_GT(cfl_max, 3.0);
  double outflow = 0;
  const auto n = g.cells();
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 15; ++i)
      outflow += g.w_face()[std::size_t(i) + 15 * (std::size_t(j) + 2 * std::size_t(n[2]))] * 0.01 * 0.01;
  EXPECT_NEAR(outflow, inflow, 1e-5 * inflow);  // to the pressure solve's tolerance
  for (double v : g.p()) EXPECT_TRUE(std::isfinite(v));
  // the bed's pressure drop is bounded by its resistance at the jet's and the sections' flows
  const double drop = g.p()[cell(g, 0, 0, 0)] - g.p()[cell(g, 0, 0, 10)];
  EXPECT_GT(drop, 0.0);
  EXPECT_LT(drop, k[0] / (eps_bed * eps_bed) * (45.0) * 0.1);
}
