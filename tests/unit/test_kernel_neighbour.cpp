// Kernel: the Verlet half list against a brute-force O(N^2) search.
//
// Contract (neighbour.hpp): every particle pair within r_i + r_j + range + skin appears
// exactly once, under the particle with the smaller id; every particle-wall pair with
// (distance - r_i) < range + skin likewise. Between rebuilds the list must still hold
// every pair that is in contact now (the skin/2 rebuild rule).
#include "run_helpers.hpp"

#include <wetbed/kernel/neighbour.hpp>
#include <wetbed/kernel/particles.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace wetbed;

namespace {

using IdPair = std::pair<std::uint64_t, std::uint64_t>;  // (smaller id, larger id)

// Polydisperse particles at random in [lo - out, hi + out]^3: some outside the box.
ParticleStore random_particles(std::size_t n, double lo, double hi, double out, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(lo - out, hi + out), rad(0.5e-3, 2e-3);
  ParticleStore p;
  for (std::size_t k = 0; k < n; ++k) p.add(pos(rng), pos(rng), pos(rng), rad(rng), 2500, k, 0);
  return p;
}

std::set<IdPair> brute_pairs(const ParticleStore &p, double cut_extra) {
  std::set<IdPair> s;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], dz = p.z[b] - p.z[a];
      const double cut = p.radius[a] + p.radius[b] + cut_extra;
      if (dx * dx + dy * dy + dz * dz < cut * cut)
        s.insert({std::min(p.id[a], p.id[b]), std::max(p.id[a], p.id[b])});
    }
  return s;
}

std::set<IdPair> brute_wall_pairs(const ParticleStore &p, const std::vector<PlaneWall> &walls,
                                  double cut_extra) {
  std::set<IdPair> s;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const PlaneWall &pl = walls[w];
      const double dist = (p.x[a] - pl.px) * pl.nx + (p.y[a] - pl.py) * pl.ny + (p.z[a] - pl.pz) * pl.nz;
      if (dist - p.radius[a] < cut_extra) s.insert({p.id[a], w});
    }
  return s;
}

// The list's particle pairs by id; fails on a duplicate or a pair stored under the
// larger id.
std::set<IdPair> listed_pairs(const ParticleStore &p, const PairRows &rows) {
  std::set<IdPair> s;
  EXPECT_EQ(rows.row.size(), p.size() + 1);
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::uint32_t q = rows.row[a]; q < rows.row[a + 1]; ++q) {
      const std::uint32_t c = rows.col[q];
      EXPECT_LT(c, p.size());
      EXPECT_LT(p.id[a], p.id[c]) << "pair stored under the larger id";
      const bool fresh = s.insert({std::min(p.id[a], p.id[c]), std::max(p.id[a], p.id[c])}).second;
      EXPECT_TRUE(fresh) << "pair " << p.id[a] << "-" << p.id[c] << " listed twice";
    }
  return s;
}

std::set<IdPair> listed_wall_pairs(const ParticleStore &p, const PairRows &rows, std::size_t nwalls) {
  std::set<IdPair> s;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::uint32_t q = rows.row[a]; q < rows.row[a + 1]; ++q) {
      EXPECT_LT(rows.col[q], nwalls);
      EXPECT_TRUE(s.insert({p.id[a], rows.col[q]}).second) << "wall pair listed twice";
    }
  return s;
}

std::vector<PlaneWall> some_walls(double lo, double hi) {
  const double s = 1 / std::sqrt(2.0);
  return {{lo, lo, lo, 0, 0, 1}, {hi, hi, hi, -1, 0, 0}, {lo, lo, 0.5 * (lo + hi), s, s, 0}};
}

void check_list(const ParticleStore &p, const NeighbourList &nl, const std::vector<PlaneWall> &walls,
                double extra, const char *what) {
  const auto want = brute_pairs(p, extra), got = listed_pairs(p, nl.particle_pairs());
  EXPECT_EQ(got.size(), want.size()) << what;
  EXPECT_TRUE(got == want) << what << ": the list differs from the brute-force search";
  const auto wwant = brute_wall_pairs(p, walls, extra);
  const auto wgot = listed_wall_pairs(p, nl.wall_pairs(), walls.size());
  EXPECT_TRUE(wgot == wwant) << what << ": wall pairs differ (" << wgot.size() << " vs " << wwant.size()
                             << ")";
  EXPECT_GT(want.size(), p.size() / 2) << "too few pairs for a meaningful test";
  EXPECT_GT(wwant.size(), 10u) << "too few wall pairs for a meaningful test";
}

// n = 3000 runs the serial build, n = 9000 the threaded one (>= 8192 particles).
class NeighbourBruteForce : public ::testing::TestWithParam<std::size_t> {};

TEST_P(NeighbourBruteForce, EveryPairWithinCutoffExactlyOnce) {
  const std::size_t n = GetParam();
  // box [0, L]^3 with about 3 neighbours within r_i + r_j + skin per particle
  const double L = 0.06 * std::cbrt(static_cast<double>(n) / 3000.0);
  ParticleStore p = random_particles(n, 0, L, 0.1 * L, 11);
  const auto walls = some_walls(0, L);
  NeighbourSettings s;
  s.skin = 0.6e-3;
  s.range = 0.25e-3;  // as if a cohesion stage reached beyond contact
  s.max_radius = 2e-3;
  for (int d = 0; d < 3; ++d) {
    s.lo[d] = 0;
    s.hi[d] = L;
  }
  NeighbourList nl;
  nl.configure(s, 3, 3);
  nl.build(p, walls, nullptr);
  check_list(p, nl, walls, s.range + s.skin, "first build");
  EXPECT_EQ(nl.particle_pairs().hist.size(), nl.particle_pairs().pairs() * 3);
  EXPECT_EQ(nl.wall_pairs().hist.size(), nl.wall_pairs().pairs() * 3);

  // re-sorted by cell: the same pairs by id, history carried to the same pairs
  auto &h = nl.particle_pairs();
  auto key_hist = [&](const ParticleStore &ps, const NeighbourList &l) {
    std::vector<std::pair<IdPair, double>> v;
    const auto &r = l.particle_pairs();
    for (std::size_t a = 0; a < ps.size(); ++a)
      for (std::uint32_t q = r.row[a]; q < r.row[a + 1]; ++q)
        v.push_back({{ps.id[a], ps.id[r.col[q]]}, r.hist[q * 3 + 1]});
    std::sort(v.begin(), v.end());
    return v;
  };
  for (std::size_t q = 0; q < h.pairs(); ++q) h.hist[q * 3 + 1] = static_cast<double>(q) + 0.5;
  const auto before = key_hist(p, nl);
  const std::vector<std::uint32_t> order = nl.cell_order(p);
  ASSERT_EQ(order.size(), n);
  p.reorder(order);
  nl.build(p, walls, &order);
  check_list(p, nl, walls, s.range + s.skin, "after re-sorting");
  EXPECT_EQ(key_hist(p, nl), before) << "history did not follow its pairs through the re-sort";
}

INSTANTIATE_TEST_SUITE_P(SerialAndThreaded, NeighbourBruteForce, ::testing::Values(3000u, 9000u));

// A gas through the real time loop: at every step every pair in contact (or within the
// interaction range) now must be in the list, though the list was built steps ago.
TEST(NeighbourInSimulation, ListAlwaysHoldsTheCurrentContacts) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  nlohmann::json pos = nlohmann::json::array(), vel = nlohmann::json::array(), dia = nlohmann::json::array();
  // 10 x 10 x 10 lattice, spacing 2.2 mm, diameters 1.6 .. 2.0 mm, speeds up to 1 m/s
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) {
        pos.push_back({1.2e-3 + 2.2e-3 * i, 1.2e-3 + 2.2e-3 * j, 1.2e-3 + 2.2e-3 * k});
        vel.push_back({u(rng), u(rng), u(rng)});
        dia.push_back(1.8e-3 + 0.2e-3 * u(rng));
      }
  const nlohmann::json j = {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.0222, 0.0222, 0.0222}}}},
      {"time", {{"dt", 2e-6}, {"end", 1}}},
      {"gravity", {0, 0, -9.81}},
      {"neighbour", {{"skin", 2e-4}, {"sort_every", 7}}},
      {"materials", {{"glass", {{"density", 2500}, {"diameter", 2e-3}}}}},
      {"particles",
       {{{"material", "glass"},
         {"insert", "list"},
         {"positions", pos},
         {"velocities", vel},
         {"diameters", dia}}}},
      {"walls", "box"},
      {"effects",
       {{"contact",
         {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1e4}, {"restitution", 0.8}}},
          {"tangential", {{"model", "coulomb_history"}, {"k", 2857}, {"friction", 0.3}}}}}}}};
  const Scene scene = wbtest::resolve(j);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  std::vector<PlaneWall> walls;
  for (const Wall &w : scene.walls)
    walls.push_back({w.point[0], w.point[1], w.point[2], w.normal[0], w.normal[1], w.normal[2]});
  ASSERT_EQ(walls.size(), 6u);
  std::size_t contacts_seen = 0, wall_contacts_seen = 0;
  for (int s = 0; s < 600; ++s) {
    sim.step();
    const ParticleStore &p = sim.particles();
    const auto listed = listed_pairs(p, sim.neighbours().particle_pairs());
    for (const IdPair &c : brute_pairs(p, 0.0)) {
      ASSERT_TRUE(listed.count(c)) << "contact " << c.first << "-" << c.second
                                   << " missing from the list at step " << sim.steps();
      ++contacts_seen;
    }
    const auto wlisted = listed_wall_pairs(p, sim.neighbours().wall_pairs(), walls.size());
    for (const IdPair &c : brute_wall_pairs(p, walls, 0.0)) {
      ASSERT_TRUE(wlisted.count(c)) << "wall contact " << c.first << "-wall " << c.second
                                    << " missing from the list at step " << sim.steps();
      ++wall_contacts_seen;
    }
  }
  EXPECT_GT(wall_contacts_seen, 100u);
  EXPECT_GT(sim.neighbours().builds(), 5u) << "the list was never rebuilt: the test saw nothing";
  EXPECT_GT(contacts_seen, 100u);
}

}  // namespace
