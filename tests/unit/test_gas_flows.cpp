// Gas solver (gas.hpp) against closed forms: uniform plug flow through an empty column,
// plane Poiseuille flow between the front/back walls of a slot, per-cell mass conservation
// with a changing void fraction.
#include <gtest/gtest.h>

#include <wetbed/kernel/gas.hpp>

#include "gas_cases.hpp"

#include <cmath>
#include <algorithm>
#include <random>

using namespace wetbed::gas;
using namespace wetbed::gas::test;

// Empty column, free-slip walls: u = U everywhere and the hydrostatic pressure
// p = p_out + rho g (H - z) meeting p_out at the outlet face, exactly.
TEST(GasPlugFlow, UniformVelocityAndHydrostaticPressure) {
  const double U = 2.4, H = 0.5, p_out = 1000;
  GasSettings s = column({3, 2, 25}, {0.06, 0.04, H}, U);
  s.faces[int(FaceId::z_max)].pressure = p_out;
  s.tolerance = s.momentum_tolerance = 1e-12;  // exact to solver tolerance
  GasSolver g(s);
  const int steps = run_to_steady(g, 2e-3, 400, 1e-12);
  EXPECT_LT(steps, 400);
  const double dz = H / 25, rho = s.density, grav = 9.81;
  for (int k = 0; k < 25; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) {
        const std::size_t c = cell(g, i, j, k);
        EXPECT_NEAR(g.uz()[c], U, 1e-9 * U);
        EXPECT_NEAR(g.ux()[c], 0, 1e-9 * U);
        EXPECT_NEAR(g.uy()[c], 0, 1e-9 * U);
        const double z = (k + 0.5) * dz;
        EXPECT_NEAR(g.p()[c], p_out + rho * grav * (H - z), 1e-6 * rho * grav * H) << "cell " << k;
        EXPECT_NEAR(g.dpdz()[c], -rho * grav, 1e-6 * rho * grav);
      }
}

// Fully developed flow between no-slip walls at y = 0 and y = h (free-slip x walls),
// developed from a uniform inlet: parabolic profile and -12 mu U / h^2, at eps = 1 and at
// a uniform eps < 1 (the interstitial velocity U / eps then carries the profile).
class GasPoiseuille : public ::testing::TestWithParam<double> {};

TEST_P(GasPoiseuille, ProfileAndPressureGradient) {
  const double eps = GetParam();
  const double h = 0.01, L = 0.06, U = 0.01;
  const int ny = 16, nz = 96;
  GasSettings s = column({1, ny, nz}, {0.01, h, L}, U, FaceKind::free_slip, FaceKind::no_slip);
  s.gravity = {0, 0, 0};
  GasSolver g(s);
  g.set_void_fraction(std::vector<double>(g.n_cells(), eps));
  g.initialise(0, 0, U / eps);
  const double dt = 0.05;
  const int steps = run_to_steady(g, dt, 3000, 1e-11);
  EXPECT_LT(steps, 3000);
  const double mu = s.viscosity, dz = L / nz;
  const double G = poiseuille_gradient(h, U, eps, mu);
  const double umax = poiseuille_velocity(h / 2, h, U, eps);
  // developed region: the middle third of the slot. At 16 cells across the gap the
  // wall ghost cells' O(h^2) error is 0.8 % in the gradient (the accuracy study sweeps it).
  for (int k = nz / 3; k < 2 * nz / 3; ++k) {
    for (int j = 0; j < ny; ++j) {
      const double y = (j + 0.5) * h / ny;
      EXPECT_NEAR(g.uz()[cell(g, 0, j, k)], poiseuille_velocity(y, h, U, eps), 5e-3 * umax) << j << " " << k;
    }
    const double dpdz = (g.p()[cell(g, 0, 0, k + 1)] - g.p()[cell(g, 0, 0, k)]) / dz;
    EXPECT_NEAR(dpdz, G, 1.5e-2 * std::abs(G)) << "k " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Eps, GasPoiseuille, ::testing::Values(1.0, 0.6));

// Per-cell continuity with a void fraction that changes every step (a moving, randomly
// perturbed packed layer), convection on and a two-section inlet: the discrete
// d(eps)/dt + div(eps u) vanishes in every cell to the pressure solver's tolerance.
class GasMassConservation : public ::testing::TestWithParam<const char *> {};

TEST_P(GasMassConservation, PerCellWithChangingVoidFraction) {
  GasSettings s = column({8, 3, 30}, {0.08, 0.03, 0.3}, 0.0, FaceKind::no_slip, FaceKind::no_slip);
  auto &inlet = s.faces[int(FaceId::z_min)];
  inlet.patches = {InletPatch{{0.0, -1e300}, {0.035, 1e300}, 1.5},
                   InletPatch{{0.035, -1e300}, {0.045, 1e300}, 20.0},
                   InletPatch{{0.045, -1e300}, {0.08, 1e300}, 1.5}};
  s.tolerance = 1e-10;
  s.linear_solver = GetParam();
  GasSolver g(s);
  int factorizations = 0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  const double dt = 2e-4, dx = 0.01, dz = 0.01;
  std::vector<double> eps(g.n_cells()), eps_prev;
  for (int step = 0; step < 30; ++step) {
    for (int k = 0; k < 30; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 8; ++i) {
          const double layer = 0.5 + 0.5 * std::tanh((k - 8.0 - 0.1 * step) / 2.0);  // rises slowly
          eps[cell(g, i, j, k)] = std::clamp(0.4 + 0.6 * layer + noise(rng), 0.35, 1.0);
        }
    g.set_void_fraction(eps);
    eps_prev = step == 0 ? eps : eps_prev;
    const StepReport rep = g.advance(dt);
    EXPECT_LE(rep.residual, s.tolerance * 10);
    factorizations += rep.factorizations;
    // recompute the continuity residual from the face velocities, independently
    const auto n = g.cells();
    const auto fx = [&](int i, int j, int k) {
      return std::size_t(i) + std::size_t(n[0] + 1) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
    };
    const auto fy = [&](int i, int j, int k) {
      return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1] + 1) * std::size_t(k));
    };
    const auto fz = [&](int i, int j, int k) {
      return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
    };
    auto e = [&](int i, int j, int k) { return eps[cell(g, i, j, k)]; };
    auto ef = [&](int axis, int i, int j, int k) {  // gas fraction on the low face of cell (i, j, k)
      std::array<int, 3> q{i, j, k};
      std::array<int, 3> l = q;
      l[std::size_t(axis)] -= 1;
      if (q[std::size_t(axis)] == 0) return e(i, j, k);
      if (q[std::size_t(axis)] == n[std::size_t(axis)]) return e(l[0], l[1], l[2]);
      return 0.5 * (e(i, j, k) + e(l[0], l[1], l[2]));
    };
    double worst = 0, inflow = 0, outflow = 0, accumulation = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const double div =
              (ef(0, i + 1, j, k) * g.u_face()[fx(i + 1, j, k)] - ef(0, i, j, k) * g.u_face()[fx(i, j, k)]) /
                  dx +
              (ef(1, i, j + 1, k) * g.v_face()[fy(i, j + 1, k)] - ef(1, i, j, k) * g.v_face()[fy(i, j, k)]) /
                  dx +
              (ef(2, i, j, k + 1) * g.w_face()[fz(i, j, k + 1)] - ef(2, i, j, k) * g.w_face()[fz(i, j, k)]) /
                  dz;
          const double ddt = (e(i, j, k) - eps_prev[cell(g, i, j, k)]) / dt;
          worst = std::max(worst, std::abs(div + ddt));
          accumulation += ddt * dx * dx * dz;
          if (k == 0) inflow += ef(2, i, j, 0) * g.w_face()[fz(i, j, 0)] * dx * dx;
          if (k == n[2] - 1) outflow += ef(2, i, j, n[2]) * g.w_face()[fz(i, j, n[2])] * dx * dx;
        }
    // the flux scale of the pressure equation's tolerance: |u|max / dx (|u|max ~ 20/0.4)
    EXPECT_LT(worst, 1e-8 * (20.0 / 0.35) / dx) << "step " << step;
    // the distributor's volume flow enters exactly (superficial velocities x areas)
    EXPECT_NEAR(inflow, (0.035 * 1.5 + 0.01 * 20.0 + 0.035 * 1.5) * 0.03, 1e-12);
    EXPECT_NEAR(inflow - outflow, accumulation, 1e-8 * inflow);
    EXPECT_LT(rep.max_divergence, 1e-7);
    eps_prev = eps;
  }
  // "cg" reuses its Cholesky preconditioner across steps, refreshing it when the
  // iterations grow (the noise in eps changes the matrix every step)
  if (s.linear_solver == "cg") {
    EXPECT_GE(factorizations, 1);
    EXPECT_LT(factorizations, 30);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, GasMassConservation, ::testing::Values("cg", "bicgstab"));
