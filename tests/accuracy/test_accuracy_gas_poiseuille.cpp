// Accuracy study of the gas solver (gas.hpp): plane Poiseuille flow between no-slip walls
// at y = 0 and h, resolved with 8, 16 and 32 cells across the gap. The error of the
// developed pressure gradient and of the velocity profile against the closed form falls
// with the resolution (second order: the MAC Laplacian is exact for a parabola, the wall
// ghost cells are O(h^2)). Prints the table; label accuracy (ctest -L accuracy).
#include <gtest/gtest.h>

#include <wetbed/kernel/gas.hpp>

#include "gas_cases.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace wetbed::gas;
using namespace wetbed::gas::test;

TEST(GasAccuracy, PoiseuilleConvergesWithResolution) {
  const double h = 0.01, L = 0.06, U = 0.01, eps = 1.0;
  double prev_grad = 0, prev_prof = 0;
  std::printf("%6s %12s %12s %8s %10s\n", "ny", "grad_err", "prof_err", "steps", "time_s");
  for (int ny : {8, 16, 32}) {
    const int nz = 48;
    GasSettings s = column({1, ny, nz}, {0.01, h, L}, U, FaceKind::free_slip, FaceKind::no_slip);
    s.gravity = {0, 0, 0};
    s.tolerance = s.momentum_tolerance = 1e-11;
    GasSolver g(s);
    g.initialise(0, 0, U);
    const auto t0 = std::chrono::steady_clock::now();
    const int steps = run_to_steady(g, 0.05, 6000, 1e-9);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(steps, 6000);
    const double G = poiseuille_gradient(h, U, eps, s.viscosity), dz = L / nz;
    const double umax = poiseuille_velocity(h / 2, h, U, eps);
    double grad_err = 0, prof_err = 0;
    for (int k = nz / 3; k < 2 * nz / 3; ++k) {
      const double dpdz = (g.p()[cell(g, 0, 0, k + 1)] - g.p()[cell(g, 0, 0, k)]) / dz;
      grad_err = std::max(grad_err, std::abs(dpdz - G) / std::abs(G));
      for (int j = 0; j < ny; ++j) {
        const double y = (j + 0.5) * h / ny;
        prof_err =
            std::max(prof_err, std::abs(g.uz()[cell(g, 0, j, k)] - poiseuille_velocity(y, h, U, eps)) / umax);
      }
    }
    std::printf("%6d %12.4e %12.4e %8d %10.2f\n", ny, grad_err, prof_err, steps, secs);
    if (prev_grad > 0) {
      EXPECT_GT(prev_grad / grad_err, 3.0) << "gradient error should fall ~4x per halving, ny " << ny;
      EXPECT_GT(prev_prof / prof_err, 3.0) << "profile error should fall ~4x per halving, ny " << ny;
    }
    prev_grad = grad_err;
    prev_prof = prof_err;
  }
}
