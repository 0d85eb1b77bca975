// Kernel: pair history (tangential springs, rolling springs) survives neighbour-list
// rebuilds and re-sorting. The same sticking scene is run with a huge skin (one build,
// never re-sorted) and with a tiny skin and sort_every = 1 (a rebuild and a re-sort at
// nearly every step): the trajectories must agree to round-off.
#include "run_helpers.hpp"

#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr double kD = 2e-3, kR = 1e-3;

// A 4 x 4 layer on the floor and a 3 x 3 layer in its hollows, pushed sideways by a body
// force of 2 m/s^2 (below mu g = 4.9 m/s^2 with mu = 0.5: the contacts stick, their
// springs carry the push). Listed top layer first and in reverse, so that sorting by cell
// reorders the particles.
json pile(double skin, int sort_every) {
  const double s = kD * 1.0001;
  json pos = json::array(), vel = json::array();
  for (int i = 2; i >= 0; --i)
    for (int j = 2; j >= 0; --j) {
      pos.push_back({kR + (i + 0.5) * s, kR + (j + 0.5) * s, kR + 0.7072 * s + 1e-6});
      vel.push_back({0.02, -0.01, 0});
    }
  for (int i = 3; i >= 0; --i)
    for (int j = 3; j >= 0; --j) {
      pos.push_back({kR + i * s, kR + j * s, kR * 1.0001});
      vel.push_back({0, 0, 0});
    }
  const double L = 2 * kR + 3 * s + 1e-5;
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {L, L, 0.01}}}},
      {"time", {{"dt", 2e-6}, {"end", 1}}},
      {"neighbour", {{"skin", skin}, {"sort_every", sort_every}}},
      {"materials", {{"glass", {{"density", 2500}, {"diameter", kD}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "list"}, {"positions", pos}, {"velocities", vel}}}},
      {"walls", "box"},
      {"body_forces",
       {{{"region", {{"lo", {0, 0, 2.2 * kR}}, {"hi", {L, L, 0.01}}}}, {"acceleration", {2.0, 0, 0}}}}},
      {"effects",
       {{"contact",
         {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1e4}, {"restitution", 0.5}}},
          {"tangential", {{"model", "coulomb_history"}, {"k", 2857}, {"friction", 0.5}}},
          {"rolling",
           {{"model", "rolling_epsd"}, {"friction", 0.1}, {"k_n", 1e4}, {"damping_ratio", 0.3}}}}}}}};
}

struct State {
  double x, y, z, vx, vy, vz, wx, wy, wz;
};

std::map<std::uint64_t, State> by_id(const ParticleStore &p) {
  std::map<std::uint64_t, State> m;
  for (std::size_t a = 0; a < p.size(); ++a)
    m[p.id[a]] = {p.x[a], p.y[a], p.z[a], p.vx[a], p.vy[a], p.vz[a], p.wx[a], p.wy[a], p.wz[a]};
  return m;
}

// Largest |tangential spring| over the particle pairs (coulomb_history's first 3 slots).
double max_spring(const NeighbourList &nl) {
  const auto &r = nl.particle_pairs();
  const std::size_t st = nl.hist_stride_pairs();
  double m = 0;
  for (std::size_t q = 0; q < r.pairs(); ++q)
    m = std::max(m, std::hypot(r.hist[q * st], r.hist[q * st + 1], r.hist[q * st + 2]));
  return m;
}

TEST(KernelHistory, SurvivesRebuildsAndResorting) {
  constexpr int kSteps = 3000;
  const Scene a_scene = wbtest::resolve(pile(0.02, 0));   // skin 10 d: never rebuilt
  const Scene b_scene = wbtest::resolve(pile(1e-12, 1));  // rebuilt on any motion, re-sorted
  RunOptions opt;
  opt.threads = 1;
  Simulation a(a_scene, nullptr, opt), b(b_scene, nullptr, opt);
  // the cell sort really reorders: b's first particle is not id 0's lattice position
  bool reordered = false;
  for (std::size_t k = 0; k < b.particles().size(); ++k) reordered |= b.particles().id[k] != k;
  EXPECT_TRUE(reordered) << "sorting by cell kept the insertion order: nothing is tested";
  double worst_x = 0, worst_v = 0, worst_w = 0, vmax = 0, wmax = 0, spring = 0;
  for (int s = 1; s <= kSteps; ++s) {
    a.step();
    b.step();
    if (s % 100 != 0) continue;
    const auto A = by_id(a.particles()), B = by_id(b.particles());
    ASSERT_EQ(A.size(), B.size());
    for (const auto &[id, p] : A) {
      const State &q = B.at(id);
      worst_x = std::max({worst_x, std::abs(p.x - q.x), std::abs(p.y - q.y), std::abs(p.z - q.z)});
      worst_v = std::max({worst_v, std::abs(p.vx - q.vx), std::abs(p.vy - q.vy), std::abs(p.vz - q.vz)});
      worst_w = std::max({worst_w, std::abs(p.wx - q.wx), std::abs(p.wy - q.wy), std::abs(p.wz - q.wz)});
      vmax = std::max({vmax, std::abs(p.vx), std::abs(p.vy), std::abs(p.vz)});
      wmax = std::max({wmax, std::abs(p.wx), std::abs(p.wy), std::abs(p.wz)});
    }
    spring = std::max(spring, max_spring(a.neighbours()));
  }
  EXPECT_EQ(a.neighbours().builds(), 1u);
  EXPECT_GT(b.neighbours().builds(), kSteps / 2) << "the tiny skin should rebuild at most steps";
  // springs were loaded (the push and the settling): losing them at a rebuild would let
  // the top layer slide under the push, a difference of order vmax, not round-off
  EXPECT_GT(spring, 1e-9);
  EXPECT_GT(max_spring(b.neighbours()), 0.5 * max_spring(a.neighbours()));
  // Round-off only. The two runs add the same pair forces in another order (1e-16
  // relative); stiff resting contacts amplify that over 3000 steps (seen: positions
  // 1.1e-12 d, velocities 1e-10 and spins 4e-10 of their largest values). A spring lost
  // at a rebuild would change velocities by the order of vmax itself.
  EXPECT_LT(worst_x, 1e-11 * kD);
  EXPECT_LT(worst_v, 1e-8 * vmax);
  EXPECT_LT(worst_w, 1e-8 * wmax);
  std::printf(
      "  builds %llu vs %llu; max differences: x %.2e m, v %.2e (of %.2e) m/s, w %.2e (of %.2e) rad/s\n",
      static_cast<unsigned long long>(a.neighbours().builds()),
      static_cast<unsigned long long>(b.neighbours().builds()), worst_x, worst_v, vmax, worst_w, wmax);
}

}  // namespace
