// Minimum fluidization of the source study's beads (d = 3 mm, rho = 2505 kg/m^3, air) in a
// small bed: 600 beads poured into a 20 x 20 mm column (frictionless side walls, so the
// walls carry none of the weight), Beetstra drag. One steady run per superficial velocity
// (the gas solver has no time-dependent inlet, so the "ramp" is a sequence of runs, each
// from the same poured bed): the bed pressure drop, averaged over 0.3-0.45 s, must
//   - level at the buoyant bed weight / area above U_mf (within 10 %);
//   - give U_mf (where a U + b U^2 fitted to the packed-bed points reaches the weight)
//     within 10 % of the closure's own prediction for the bed as packed: the U where
//     beta U / eps^2 = phi (rho_p - rho_g) g, beta from the beetstra plugin at the
//     measured bed voidage (particle volume over the bed volume below the 99th
//     percentile of the particle tops);
//   - and within 50 % of the Wen-Yu estimate, Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7
//     (1.42 m/s). The band is wide for two stated reasons: Wen-Yu stands for beds at
//     eps_mf ~ 0.41, while a poured bed in a column under seven diameters wide packs at
//     ~0.46 (looser at the walls); and Beetstra's inertial term is ~55 % of Ergun's at
//     Re ~ 300, so its U_mf is 10-20 % above Ergun's at the same voidage.
// Label long: nine runs, about a minute on one core.
#include "run_helpers.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <numbers>
#include <vector>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr int kN = 600;
constexpr double kD = 3e-3, kRhoP = 2505, kRhoG = 1.2, kMu = 1.8e-5, kG = 9.81, kW = 0.02;

json bed(double u) {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {kW, kW, 0.12}}}},
          {"time", {{"dt", 2e-5}, {"end", 0.45}}},
          {"materials", {{"glass", {{"density", kRhoP}, {"diameter", kD}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "random_pack"},
             {"count", kN},
             {"seed", 5},
             {"region", {{"lo", {0, 0, 0}}, {"hi", {kW, kW, 0.09}}}}}}},
          {"walls", "box"},
          {"fluid",
           {{"cells", {2, 2, 12}},
            {"density", kRhoG},
            {"viscosity", kMu},
            {"every", 5},
            {"boundaries",
             {{"z_min", {{"type", "velocity_inlet"}, {"velocity", u}}},
              {"z_max", "pressure_outlet"},
              {"walls", "free_slip"}}}}},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
              {"tangential",
               {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}, {"wall_friction", 0.0}}}}},
            {"drag", {{"model", "beetstra"}}}}}};
}

// Bed pressure drop (Pa): the distributor pressure (extrapolated from the two lowest cell
// rows) minus the top row, less the gas's own hydrostatic head, averaged over the cells.
// The closure's U_mf at voidage eps (bisection on the steady packed-bed balance).
double closure_u_mf(const char *model, double eps) {
  const LoadedModel *lm = wbtest::registry().find(model);
  if (!lm) throw std::runtime_error(std::string("no drag model ") + model);
  ModelInstance inst(*lm, json::object(), nullptr);
  const double phi = 1 - eps;
  double lo = 0.01, hi = 20;
  for (int it = 0; it < 100; ++it) {
    const double u = 0.5 * (lo + hi), w = u / eps, d = kD;
    const double re = kRhoG * eps * d * w / kMu;
    const std::uint32_t idx = 0;
    double fh = 0;
    wb_particle_batch b{};
    b.n = 1;
    b.gas_density = kRhoG;
    b.gas_viscosity = kMu;
    b.index = &idx;
    b.diameter = &d;
    b.eps = &eps;
    b.slip = &w;
    b.re = &re;
    b.f_hat = &fh;
    wb_error err{};
    if (inst.desc().compute_particles(inst.self(), &b, &err) != 0) throw std::runtime_error(err.message);
    const double beta = 18 * kMu * eps * phi * fh / (d * d);
    (beta * u / (eps * eps) > phi * (kRhoP - kRhoG) * kG ? hi : lo) = u;
  }
  return 0.5 * (lo + hi);
}

double bed_pressure_drop(const gas::GasSolver &g) {
  const auto p = g.p();
  const std::size_t layer = 4, nz = 12;
  double p0 = 0, p1 = 0, pt = 0;
  for (std::size_t c = 0; c < layer; ++c) {
    p0 += p[c] / layer;
    p1 += p[layer + c] / layer;
    pt += p[(nz - 1) * layer + c] / layer;
  }
  const double dz = 0.12 / nz, z_top = (nz - 0.5) * dz;
  return (1.5 * p0 - 0.5 * p1) - pt - kRhoG * kG * z_top;
}

TEST(MinimumFluidization, PressureDropLevelsAtTheBedWeightNearWenYu) {
  const double vp = std::numbers::pi / 6 * kD * kD * kD;
  const double weight = kN * (kRhoP - kRhoG) * vp * kG / (kW * kW);
  const double ar = kRhoG * (kRhoP - kRhoG) * kG * kD * kD * kD / (kMu * kMu);
  const double u_wen_yu = (std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7) * kMu / (kRhoG * kD);
  ASSERT_NEAR(u_wen_yu, 1.42, 0.01);
  const std::vector<double> us = {0.5, 0.8, 1.0, 1.2, 1.35, 1.5, 1.7, 2.0, 2.4};
  std::vector<double> dp;
  double eps_bed = 0;
  for (double u : us) {
    const Scene scene = wbtest::resolve(bed(u));
    RunOptions opt;
    opt.threads = 1;
    Simulation sim(scene, nullptr, opt);
    double sum = 0;
    int n = 0;
    while (sim.time() < scene.end - 1e-9) {
      sim.step();
      if (sim.time() >= 0.3 && sim.steps() % 5 == 1) {  // just after a gas step
        sum += bed_pressure_drop(sim.coupling()->gas());
        ++n;
      }
    }
    dp.push_back(sum / n);
    if (u == us.front()) {  // the packed bed's voidage
      std::vector<double> top;
      for (std::size_t a = 0; a < sim.particles().size(); ++a) top.push_back(sim.particles().z[a] + 0.5 * kD);
      std::sort(top.begin(), top.end());
      const double h = top[static_cast<std::size_t>(0.99 * static_cast<double>(top.size()))];
      eps_bed = 1 - kN * vp / (kW * kW * h);
    }
    std::printf("U = %.2f m/s: bed pressure drop %.1f Pa = %.3f of the bed weight per area\n", u, dp.back(),
                dp.back() / weight);
  }
  // packed branch: dp = a U + b U^2 through the points below 80 % of the weight
  double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
  for (std::size_t k = 0; k < us.size(); ++k) {
    if (dp[k] > 0.8 * weight) continue;
    const double x1 = us[k], x2 = us[k] * us[k];
    s11 += x1 * x1;
    s12 += x1 * x2;
    s22 += x2 * x2;
    r1 += x1 * dp[k];
    r2 += x2 * dp[k];
  }
  const double det = s11 * s22 - s12 * s12;
  ASSERT_GT(std::fabs(det), 0) << "fewer than two packed-bed points";
  const double a = (r1 * s22 - r2 * s12) / det, b = (s11 * r2 - s12 * r1) / det;
  const double u_mf = b > 0 ? (-a + std::sqrt(a * a + 4 * b * weight)) / (2 * b) : weight / a;
  const double u_closure = closure_u_mf("beetstra", eps_bed);
  std::printf("U_mf = %.3f m/s (beetstra at the bed voidage %.3f: %.3f m/s; Wen-Yu %.3f m/s)\n", u_mf,
              eps_bed, u_closure, u_wen_yu);
  EXPECT_NEAR(u_mf, u_closure, 0.1 * u_closure);
  EXPECT_NEAR(u_mf, u_wen_yu, 0.5 * u_wen_yu);
  for (std::size_t k = 0; k < us.size(); ++k) {
    if (us[k] < 1.3 * u_mf) continue;
    EXPECT_NEAR(dp[k] / weight, 1.0, 0.1) << "U = " << us[k];
  }
}

}  // namespace
