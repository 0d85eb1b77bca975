// Kernel: determinism of the threaded pair pass. A 5000-particle bed (about 10^4 pairs,
// above the kernel's 4096-pair threshold for using a thread team): the same run twice
// with threads = 2 is bitwise identical (static ranges, per-range force buffers reduced
// in a fixed order); threads = 1 and threads = 2 add the same forces in another order, so
// they agree to round-off. Through the CLI: the same scene, seed and thread count give
// identical summary.json observables; 1 and 2 threads agree to 1e-9 relative.
#include "run_helpers.hpp"

#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr int kSteps = 300;

// 17^3 = 4913 spheres (d = 2 mm) on a 2.1 mm lattice with random velocities up to
// 0.5 m/s and spins: neighbours are 0.1 mm apart, so most collide within the 300 steps.
json bed() {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  json pos = json::array(), vel = json::array(), spin = json::array();
  for (int i = 0; i < 17; ++i)
    for (int j = 0; j < 17; ++j)
      for (int k = 0; k < 17; ++k) {
        pos.push_back({1.1e-3 + 2.1e-3 * i, 1.1e-3 + 2.1e-3 * j, 1.1e-3 + 2.1e-3 * k});
        vel.push_back({0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)});
        spin.push_back({100 * u(rng), 100 * u(rng), 100 * u(rng)});
      }
  const double L = 2.2e-3 + 2.1e-3 * 16;
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {L, L, L}}}},
          {"time", {{"dt", 2e-6}, {"end", 1}}},
          {"neighbour", {{"sort_every", 50}}},
          {"materials", {{"glass", {{"density", 2500}, {"diameter", 2e-3}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "list"},
             {"positions", pos},
             {"velocities", vel},
             {"angular_velocities", spin}}}},
          {"walls", "box"},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1e4}, {"restitution", 0.6}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 2857}, {"friction", 0.4}}},
              {"rolling",
               {{"model", "rolling_epsd"}, {"friction", 0.1}, {"k_n", 1e4}, {"damping_ratio", 0.3}}}}}}}};
}

struct Snapshot {
  std::vector<std::uint64_t> id;
  std::vector<std::vector<double>> cols;  // x y z vx vy vz wx wy wz
};

Snapshot run(const Scene &scene, int threads, std::size_t *pairs = nullptr) {
  RunOptions opt;
  opt.threads = threads;
  Simulation sim(scene, nullptr, opt);
  if (pairs) *pairs = sim.neighbours().particle_pairs().pairs();
  for (int s = 0; s < kSteps; ++s) sim.step();
  const ParticleStore &p = sim.particles();
  // by id: both runs sort by cell, but compare by identity all the same
  std::vector<std::size_t> k(p.size());
  for (std::size_t a = 0; a < k.size(); ++a) k[a] = a;
  std::sort(k.begin(), k.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  Snapshot s;
  s.cols.resize(9);
  for (std::size_t a : k) {
    s.id.push_back(p.id[a]);
    const double v[9] = {p.x[a], p.y[a], p.z[a], p.vx[a], p.vy[a], p.vz[a], p.wx[a], p.wy[a], p.wz[a]};
    for (int c = 0; c < 9; ++c) s.cols[static_cast<std::size_t>(c)].push_back(v[c]);
  }
  return s;
}

const Scene &scene() {
  static const auto s = std::make_unique<Scene>(wbtest::resolve(bed()));
  return *s;
}

TEST(KernelDeterminism, TwoThreadsTwiceBitwiseIdentical) {
  std::size_t pairs = 0;
  const Snapshot a = run(scene(), 2, &pairs), b = run(scene(), 2);
  EXPECT_GT(pairs, 4096u * 2) << "too few pairs: the pair pass would run on one thread";
  ASSERT_EQ(a.id, b.id);
  for (std::size_t c = 0; c < 9; ++c)
    for (std::size_t k = 0; k < a.id.size(); ++k)
      ASSERT_EQ(a.cols[c][k], b.cols[c][k]) << "column " << c << ", particle id " << a.id[k];
}

TEST(KernelDeterminism, OneAndTwoThreadsAgreeToRoundOff) {
  const Snapshot a = run(scene(), 1), b = run(scene(), 2);
  ASSERT_EQ(a.id, b.id);
  std::size_t differ = 0;
  for (std::size_t c = 0; c < 9; ++c) {
    double scale = 0, worst = 0;
    for (std::size_t k = 0; k < a.id.size(); ++k) {
      scale = std::max(scale, std::abs(a.cols[c][k]));
      worst = std::max(worst, std::abs(a.cols[c][k] - b.cols[c][k]));
      differ += a.cols[c][k] != b.cols[c][k];
    }
    // 300 steps of colliding particles amplify the 1e-16 reordering differences; 1e-9
    // of the column's largest value is the agreement asked of the kernel
    EXPECT_LE(worst, 1e-9 * scale) << "column " << c;
    std::printf("  column %zu: max |1 thread - 2 threads| = %.2e (scale %.2e)\n", c, worst, scale);
  }
  std::printf("  %zu of %zu values differ in the last bits\n", differ, 9 * a.id.size());
  // the two runs did sum in different orders; identical results would mean the threaded
  // path never ran (or the test saw no collisions)
  EXPECT_GT(differ, 0u);
}

// A random pack (seeded) poured into a box for 4000 steps, energy and trajectory
// diagnostics: their observables in summary.json.
json pour(int seed) {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.02, 0.02, 0.04}}}},
          {"time", {{"dt", 5e-6}, {"end", 0.02}}},
          {"neighbour", {{"sort_every", 400}}},
          {"materials", {{"glass", {{"density", 2500}, {"diameter", 2e-3}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "random_pack"},
             {"count", 400},
             {"seed", seed},
             {"velocity", {0.1, 0, -0.3}}}}},
          {"walls", "box"},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 4000}, {"restitution", 0.6}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 1143}, {"friction", 0.4}}}}},
            {"analysis", {{{"model", "energy"}, {"every", 1e-3}}}}}}};
}

json observables(int seed, int threads, const std::string &tag) {
  const auto dir = wbtest::fresh_dir(tag);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.json") << pour(seed).dump();
  const auto r = wbtest::run_wetbed({"run", (dir / "scene.json").string(), "--out", (dir / "out").string(),
                                     "--quiet", "--threads", std::to_string(threads)});
  if (r.exit_code != 0) throw std::runtime_error(r.output);
  return wbtest::read_json(dir / "out" / "summary.json").at("observables");
}

TEST(KernelDeterminism, SameSceneSeedAndThreadsGiveIdenticalObservables) {
  const json a = observables(3, 2, "det_a"), b = observables(3, 2, "det_b");
  ASSERT_TRUE(a.contains("energy")) << a.dump();
  EXPECT_EQ(a, b) << a.dump() << "\n" << b.dump();
  // the seed places the particles: another seed, other numbers (the test can fail)
  EXPECT_NE(observables(4, 2, "det_c"), a);
}

TEST(KernelDeterminism, OneAndTwoThreadObservablesAgreeToRoundOff) {
  const json a = observables(3, 1, "det_1").at("energy"), b = observables(3, 2, "det_2").at("energy");
  for (const char *k : {"initial_total", "final_total", "final_dissipated"}) {
    const double x = a.at(k).get<double>(), y = b.at(k).get<double>();
    // 4000 steps of a colliding bed amplify the 1e-16 reordering differences; 1e-9 of the
    // initial energy is the agreement asked of the kernel
    EXPECT_NEAR(x, y, 1e-9 * std::abs(a.at("initial_total").get<double>())) << k;
    std::printf("  %s: 1 thread %.17g, 2 threads %.17g\n", k, x, y);
  }
}

}  // namespace
