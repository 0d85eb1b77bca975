// Momentum exchange between particles and gas (coupling.hpp, Exchange), driven with given
// gas fields: the total force on the particles is minus what the gas receives, to
// round-off, for every scheme, explicit and semi-implicit coupling, models A and B; the
// force on one particle is the closure's K (u - v) as computed here from the formula; the
// guards change what they say and count it.
#include "coupling_helpers.hpp"

#include <wetbed/kernel/coupling.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace wetbed;
using nlohmann::json;
using wetbed::coupling::Exchange;
using wetbed::coupling::GasFields;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMu = 1.8e-5, kRho = 1.2;

struct Fields {
  std::vector<double> ux, uy, uz, gx, gy, gz;
  GasFields view() const { return {ux, uy, uz, gx, gy, gz}; }
};

Fields random_fields(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Fields f;
  for (auto *v : {&f.ux, &f.uy, &f.uz, &f.gx, &f.gy, &f.gz}) v->resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    f.ux[c] = 0.5 * u(rng);
    f.uy[c] = 0.2 * u(rng);
    f.uz[c] = 1.0 + u(rng);
    f.gx[c] = 50 * u(rng);
    f.gy[c] = 20 * u(rng);
    f.gz[c] = -100 + 50 * u(rng);
  }
  return f;
}

Fields uniform_fields(std::size_t n, double ux, double uy, double uz, double gx, double gy, double gz) {
  Fields f;
  f.ux.assign(n, ux);
  f.uy.assign(n, uy);
  f.uz.assign(n, uz);
  f.gx.assign(n, gx);
  f.gy.assign(n, gy);
  f.gz.assign(n, gz);
  return f;
}

ParticleStore random_particles(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  ParticleStore p;
  for (int k = 0; k < n; ++k) {
    p.add(0.02 * u(rng), 0.01 * u(rng), 0.04 * u(rng), 1e-3, 2500, static_cast<std::uint64_t>(k), 0);
    p.vx[static_cast<std::size_t>(k)] = 0.3 * s(rng);
    p.vy[static_cast<std::size_t>(k)] = 0.1 * s(rng);
    p.vz[static_cast<std::size_t>(k)] = 0.5 * s(rng);
  }
  return p;
}

json scene_with(const json &fluid_patch, const json &drag = json()) {
  json s = wbtest::coupled_scene();
  s["fluid"].merge_patch(fluid_patch);
  if (!drag.is_null()) s["effects"]["drag"] = drag;
  return s;
}

TEST(CouplingExchange, TotalDragIsMinusWhatTheGasReceives) {
  const json schemes[] = {"pcm",
                          "divided",
                          {{"scheme", "smoothed"}, {"smoothing", "gaussian"}, {"width", 4e-3}},
                          {{"scheme", "smoothed"}, {"smoothing", "diffusion"}, {"width", 4e-3}}};
  for (const json &vf : schemes)
    for (const char *mode : {"explicit", "semi_implicit"})
      for (const char *model : {"A", "B"}) {
        const Scene scene = wbtest::resolve_coupled(
            scene_with({{"void_fraction", vf}, {"coupling", mode}, {"model", model}}));
        Timers timers;
        Exchange ex(*scene.fluid, *scene.drag, nullptr, timers);
        const ParticleStore p = random_particles(150, 3);
        const std::size_t nc = 4 * 2 * 8;
        const Fields before = random_fields(nc, 1), after = random_fields(nc, 2);
        ex.void_fraction(p);
        ex.exchange(p, before.view(), 1e-4);
        ex.forces(p, after.view());
        const double vc = 0.005 * 0.005 * 0.005;
        const std::vector<double> *u[3] = {&after.ux, &after.uy, &after.uz};
        const std::vector<double> *fp[3] = {&ex.drag_x(), &ex.drag_y(), &ex.drag_z()};
        const std::span<const double> s[3] = {ex.sx(), ex.sy(), ex.sz()};
        for (std::size_t d = 0; d < 3; ++d) {
          double on_particles = 0, on_gas = 0, scale = 0;
          for (double f : *fp[d]) {
            on_particles += f;
            scale += std::fabs(f);
          }
          for (std::size_t c = 0; c < nc; ++c) on_gas += vc * (s[d][c] - ex.k()[c] * (*u[d])[c]);
          EXPECT_GT(scale, 0);
          EXPECT_NEAR(on_particles + on_gas, 0.0, 1e-13 * scale)
              << vf.dump() << " " << mode << " model " << model << " axis " << d;
        }
      }
}

// One particle alone in its cell (pcm), uniform gas: the force from the formula.
TEST(CouplingExchange, ForceOnOneParticleIsTheClosureTimesTheSlip) {
  for (const char *mode : {"explicit", "semi_implicit"})
    for (const char *model : {"A", "B"}) {
      const Scene scene = wbtest::resolve_coupled(
          scene_with({{"void_fraction", "pcm"}, {"coupling", mode}, {"model", model}}));
      Timers timers;
      Exchange ex(*scene.fluid, *scene.drag, nullptr, timers);
      ParticleStore p;
      const double r = 1e-3, d = 2 * r;
      p.add(0.0075, 0.0025, 0.0125, r, 2500, 0, 0);
      p.vx[0] = 0.1;
      p.vz[0] = -0.2;
      const std::size_t nc = 64;
      const Fields before = uniform_fields(nc, 0.3, 0.0, 1.5, 0, 0, 0);
      const Fields after = uniform_fields(nc, 0.2, 0.05, 1.1, 3.0, -2.0, -40.0);
      ex.void_fraction(p);
      ex.exchange(p, before.view(), 1e-4);
      ex.forces(p, after.view());
      const double vp = 4.0 / 3.0 * kPi * r * r * r, eps = 1 - vp / (0.005 * 0.005 * 0.005);
      EXPECT_NEAR(ex.particle_eps()[0], eps, 1e-15);
      // the closure sees the slip before the advance: re_linear f_hat = 2 (1 + Re/24)
      const double w = std::hypot(0.3 - 0.1, 0.0, 1.5 + 0.2);
      const double re = kRho * eps * d * w / kMu;
      double K = 3 * kPi * kMu * d * eps * 2.0 * (1 + re / 24);
      if (std::string(model) == "B") K /= eps;
      const bool semi = std::string(mode) == "semi_implicit";
      const Fields &u = semi ? after : before;
      const double buoy = std::string(model) == "B" ? -vp * kRho * -9.81 : 0.0;
      EXPECT_NEAR(ex.drag_x()[0], K * (u.ux[0] - 0.1), 1e-12 * K);
      EXPECT_NEAR(ex.drag_y()[0], K * (u.uy[0] - 0.0), 1e-12 * K);
      EXPECT_NEAR(ex.drag_z()[0], K * (u.uz[0] + 0.2) + buoy, 1e-12 * K);
      if (std::string(model) == "A") {
        EXPECT_NEAR(ex.pgrad_x()[0], -vp * 3.0, 1e-20);
        EXPECT_NEAR(ex.pgrad_z()[0], vp * 40.0, 1e-18);
      } else {
        EXPECT_EQ(ex.pgrad_z()[0], 0.0);
      }
    }
}

// A cell packed far above random close packing: raised to min_eps, the volume counted.
TEST(CouplingExchange, MinEpsGuardRaisesAndCounts) {
  const Scene scene =
      wbtest::resolve_coupled(scene_with({{"void_fraction", "pcm"}, {"guards", {{"min_eps", 0.35}}}}));
  Timers timers;
  Exchange ex(*scene.fluid, *scene.drag, nullptr, timers);
  ParticleStore p;
  const double r = 1e-3, vp = 4.0 / 3.0 * kPi * r * r * r, vc = 1.25e-7;
  for (int k = 0; k < 25; ++k)
    p.add(0.0026 + 1e-5 * k, 0.0025, 0.0025, r, 2500, static_cast<std::uint64_t>(k), 0);
  const auto eps = ex.void_fraction(p);
  const double raw = 1 - 25 * vp / vc;
  ASSERT_LT(raw, 0.35);
  EXPECT_DOUBLE_EQ(eps[0], 0.35);
  for (std::size_t c = 1; c < eps.size(); ++c) EXPECT_EQ(eps[c], 1.0);
  EXPECT_EQ(ex.guards().eps_cells_raised, 1u);
  EXPECT_NEAR(ex.guards().eps_volume_removed, (0.35 - raw) * vc, 1e-20);
  EXPECT_NEAR(ex.guards().eps_volume_max_fraction, (0.35 - raw) * vc / (25 * vp), 1e-12);
  // a second gas step adds to the counts
  ex.void_fraction(p);
  EXPECT_EQ(ex.guards().eps_cells_raised, 2u);
}

// A closure far too stiff for the gas step: K is clipped to relax m / dt_gas.
TEST(CouplingExchange, DragRelaxationGuardClipsAndCounts) {
  const Scene scene =
      wbtest::resolve_coupled(scene_with({{"guards", {{"max_drag_relaxation", 0.5}}}},
                                         {{"model", "test_drag"}, {"mode", "constant"}, {"value", 1e9}}));
  Timers timers;
  Exchange ex(*scene.fluid, *scene.drag, nullptr, timers);
  const ParticleStore p = random_particles(20, 9);
  const std::size_t nc = 64;
  const Fields f = uniform_fields(nc, 0, 0, 1.0, 0, 0, 0);
  const double dtg = 1e-4;
  ex.void_fraction(p);
  ex.exchange(p, f.view(), dtg);
  ex.forces(p, f.view());
  EXPECT_EQ(ex.guards().drag_clipped, 20u);
  double removed = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    const double kmax = 0.5 * p.mass[a] / dtg;
    EXPECT_NEAR(ex.drag_z()[a], kmax * (1.0 - p.vz[a]), 1e-12 * kmax);
    const double d = 2 * p.radius[a], eps = ex.particle_eps()[a];
    const double w = std::hypot(p.vx[a], p.vy[a], 1.0 - p.vz[a]);
    removed += (3 * kPi * kMu * d * eps * 1e9 - kmax) * w;
  }
  EXPECT_NEAR(ex.guards().drag_force_removed, removed, 1e-9 * removed);
  EXPECT_GT(ex.guards().drag_max_fraction, 0.99);
}

// The kept forces follow a reorder of the particles (neighbour-list sort, outlet removal).
TEST(CouplingExchange, ForcesFollowAReorder) {
  const Scene scene = wbtest::resolve_coupled(scene_with(json::object()));
  Timers timers;
  Exchange ex(*scene.fluid, *scene.drag, nullptr, timers);
  ParticleStore p = random_particles(10, 4);
  const Fields f = random_fields(64, 8);
  ex.void_fraction(p);
  ex.exchange(p, f.view(), 1e-4);
  ex.forces(p, f.view());
  const std::vector<double> fz = ex.drag_z();
  const std::vector<std::uint32_t> order = {9, 3, 5, 0};  // four stay, in a new order
  p.reorder(order);
  ex.reorder(order);
  ASSERT_EQ(ex.drag_z().size(), 4u);
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(ex.drag_z()[k], fz[order[k]]);
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.fx[a] = p.fy[a] = p.fz[a] = 0;
  }
  ex.add_forces(p);
  for (std::size_t a = 0; a < p.size(); ++a) EXPECT_EQ(p.fz[a], ex.drag_z()[a] + ex.pgrad_z()[a]);
}

}  // namespace
