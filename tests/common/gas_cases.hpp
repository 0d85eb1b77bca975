// Set-ups shared by the gas-solver tests (tests/unit/test_gas_*.cpp, tests/accuracy).
#pragma once

#include <wetbed/kernel/gas.hpp>

#include <cmath>
#include <span>
#include <vector>

namespace wetbed::gas::test {

// A column along z: x and y walls of the given kinds, a uniform inlet of superficial
// velocity u_in at z_min, a pressure outlet at z_max.
inline GasSettings column(std::array<int, 3> cells, std::array<double, 3> size, double u_in,
                          FaceKind x_walls = FaceKind::free_slip, FaceKind y_walls = FaceKind::free_slip) {
  GasSettings s;
  s.cells = cells;
  s.lo = {0, 0, 0};
  s.hi = size;
  auto &f = s.faces;
  f[int(FaceId::x_min)].kind = f[int(FaceId::x_max)].kind = x_walls;
  f[int(FaceId::y_min)].kind = f[int(FaceId::y_max)].kind = y_walls;
  f[int(FaceId::z_min)].kind = FaceKind::velocity_inlet;
  f[int(FaceId::z_min)].patches = {InletPatch{{-1e300, -1e300}, {1e300, 1e300}, u_in}};
  f[int(FaceId::z_max)].kind = FaceKind::pressure_outlet;
  return s;
}

// Index of cell (i, j, k).
inline std::size_t cell(const GasSolver &g, int i, int j, int k) {
  const auto n = g.cells();
  return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
}

// Steps until the largest change per step of the face velocities and of the pressure
// falls below tol times their scale (largest |w|, pressure range), or max_steps; returns
// the number of steps taken.
inline int run_to_steady(GasSolver &g, double dt, int max_steps, double tol = 1e-10) {
  std::vector<double> w, p;
  auto change = [](std::span<const double> now, const std::vector<double> &before, bool range) {
    double d = 0, lo = 1e300, hi = -1e300, big = 0;
    for (std::size_t i = 0; i < before.size(); ++i) {
      d = std::max(d, std::abs(now[i] - before[i]));
      lo = std::min(lo, now[i]);
      hi = std::max(hi, now[i]);
      big = std::max(big, std::abs(now[i]));
    }
    const double scale = range ? hi - lo : big;
    return scale > 0 ? d / scale : d;
  };
  for (int n = 1; n <= max_steps; ++n) {
    w.assign(g.w_face().begin(), g.w_face().end());
    p.assign(g.p().begin(), g.p().end());
    g.advance(dt);
    if (change(g.w_face(), w, false) <= tol && change(g.p(), p, true) <= tol) return n;
  }
  return max_steps;
}

// Plane Poiseuille flow in the slot between the y walls (gap h, mean superficial velocity
// u_mean, gas fraction eps): the interstitial profile and the pressure gradient (model A
// or B alike: -eps dp/dz + eps mu u'' = 0 with uniform eps).
inline double poiseuille_velocity(double y, double h, double u_mean, double eps) {
  return 6.0 * (u_mean / eps) * (y / h) * (1.0 - y / h);
}
inline double poiseuille_gradient(double h, double u_mean, double eps, double mu) {
  return -12.0 * mu * (u_mean / eps) / (h * h);
}

}  // namespace wetbed::gas::test
