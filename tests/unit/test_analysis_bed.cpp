// lacey_mixing, bed_height, circulation_rate and collisions on constructed beds with a
// known answer, and the checkpoint state of every particle diagnostic: a run restored
// from the state half-way gives the same outputs as one without the break.
#include "test_particle_diag_support.hpp"

#include <algorithm>
#include <numeric>
#include <random>

using namespace diag_test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// `per_cell` particles in every cell of a 10 x 1 x 10 grid over the unit box, placed at
// pseudo-random points inside their cell; particle order is cell by cell.
State cell_filled(size_t per_cell, uint32_t seed) {
  State s(100 * per_cell);
  uniform_spheres(s, 1e-3, 2500);
  set_domain(s, {0, 0, 0}, {1, 1, 1});
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (size_t c = 0, k = 0; c < 100; ++c)
    for (size_t q = 0; q < per_cell; ++q, ++k) {
      s.x[k] = (static_cast<double>(c % 10) + u(gen)) * 0.1;
      s.y[k] = u(gen);
      s.z[k] = (static_cast<double>(c / 10) + u(gen)) * 0.1;
    }
  s.sync();
  return s;
}

// M from the documented estimator, computed here from the particles' cells and types.
double lacey_expected(const State &s, const std::vector<int> &type) {
  std::vector<double> n(100, 0), n1(100, 0);
  for (size_t k = 0; k < s.id.size(); ++k) {
    const size_t c = static_cast<size_t>(s.x[k] * 10) + 10 * static_cast<size_t>(s.z[k] * 10);
    n[c] += 1, n1[c] += type[k];
  }
  const double c = std::accumulate(n1.begin(), n1.end(), 0.0) / std::accumulate(n.begin(), n.end(), 0.0);
  double s2 = 0;
  for (size_t i = 0; i < 100; ++i) s2 += (n1[i] / n[i] - c) * (n1[i] / n[i] - c);
  s2 /= 99;
  const double s0 = c * (1 - c), sr = s0 / (static_cast<double>(s.id.size()) / 100);
  return (s0 - s2) / (s0 - sr);
}

}  // namespace

TEST(AnalysisLacey, SegregatedReadsTheEstimatorsFloorAndRandomReadsOne) {
  const size_t per = 20;
  State s = cell_filled(per, 3);
  Diag d("lacey_mixing", {{"cells", {10, 1, 10}}, {"min_particles", 5}, {"settle_time", 0.01}});
  // labelling by z: the lower 5 rows of cells hold exactly half the particles -> type 0
  auto obs = d.analyze(s.sync());
  const double n_cells = 100, n_bar = static_cast<double>(per);
  const double floor_m = -1.0 / ((n_cells - 1) * (1 - 1 / n_bar));
  EXPECT_NEAR(obs.at("final_M").get<double>(), floor_m, 1e-12);
  EXPECT_EQ(obs.at("labelled").get<int>(), 2000);
  EXPECT_DOUBLE_EQ(obs.at("label_time").get<double>(), 0.0);

  // random arrangement: the same particles (and labels) scattered over the cells
  std::vector<int> type(s.id.size());
  for (size_t k = 0; k < s.id.size(); ++k) type[k] = s.z[k] < 0.5 ? 0 : 1;
  std::vector<size_t> perm(s.id.size());
  std::iota(perm.begin(), perm.end(), size_t{0});
  std::vector<double> ms;
  for (int call = 1; call <= 3; ++call) {
    std::shuffle(perm.begin(), perm.end(), std::mt19937(static_cast<uint32_t>(100 + call)));
    const State ref = cell_filled(per, static_cast<uint32_t>(call));  // fresh positions
    for (size_t k = 0; k < s.id.size(); ++k)  // particle perm[k] takes slot k's position
      s.x[perm[k]] = ref.x[k], s.y[perm[k]] = ref.y[k], s.z[perm[k]] = ref.z[k];
    s.v.step = static_cast<uint64_t>(1000 * call), s.v.time = 0.01 * call;
    obs = d.analyze(s.sync());
    const double m = obs.at("final_M").get<double>();
    EXPECT_NEAR(m, lacey_expected(s, type), 1e-12);  // the estimator exactly
    // hypergeometric cells: E[M] = 1 + O(1/N_total); sampling noise ~ 0.008 here
    EXPECT_NEAR(m, 1.0, 0.04);
    ms.push_back(m);
  }
  s.v.step = 9000, s.v.time = 0.09;
  obs = d.finish(s.sync());
  EXPECT_NEAR(obs.at("equilibrium_M").get<double>(), (ms[0] + ms[1] + ms[2]) / 3, 1e-12);
  EXPECT_EQ(obs.at("equilibrium_samples").get<int>(), 3);
  const Csv c(d.dir() / "lacey_mixing.csv");
  ASSERT_EQ(c.rows, 4u);
  EXPECT_NEAR(c["M [1]"][0], floor_m, 1e-12);
  EXPECT_EQ(c["cells [1]"][1], 100.0);
  EXPECT_EQ(c["particles [1]"][1], 2000.0);
  EXPECT_NEAR(c["c [1]"][1], 0.5, 1e-15);
  EXPECT_NEAR(c["s0_2 [1]"][1], 0.25, 1e-15);
  EXPECT_NEAR(c["sR_2 [1]"][1], 0.25 / 20, 1e-15);
}

TEST(AnalysisLacey, BinomialSetsAndUnlabelledNewcomers) {
  // rule "set": a Bernoulli(1/2) set per particle is a binomial arrangement: M ~ 1
  State s = cell_filled(40, 9);
  std::mt19937 gen(5);
  for (auto &set : s.set) set = static_cast<int32_t>(gen() & 1u);
  Diag d("lacey_mixing", {{"cells", {10, 1, 10}}, {"rule", "set"}, {"label_time", 0.5}});
  auto obs = d.analyze(s.sync());  // before label_time: nothing
  EXPECT_TRUE(obs.at("final_M").is_null());
  EXPECT_EQ(obs.at("labelled").get<int>(), 0);
  s.v.step = 50000, s.v.time = 0.5;
  obs = d.analyze(s.sync());
  std::vector<int> type(s.set.begin(), s.set.end());
  EXPECT_NEAR(obs.at("final_M").get<double>(), lacey_expected(s, type), 1e-12);
  EXPECT_NEAR(obs.at("final_M").get<double>(), 1.0, 0.03);
  EXPECT_DOUBLE_EQ(obs.at("label_time").get<double>(), 0.5);
  EXPECT_NE(create_error("lacey_mixing", {{"min_particles", 1}}), "");
}

namespace {

// A simple-cubic packing of touching spheres (d = a = 0.01) filling `layers` layers of a
// 0.1 x 0.02 m cross-section, layer k centred at z = (k + 1/2) a: phi = pi/6 below K a.
State lattice(size_t layers) {
  const double a = 0.01;
  State s(10 * 2 * layers);
  uniform_spheres(s, a / 2, 2500);
  set_domain(s, {0, 0, 0}, {0.1, 0.02, 0.2});
  size_t k = 0;
  for (size_t iz = 0; iz < layers; ++iz)
    for (size_t iy = 0; iy < 2; ++iy)
      for (size_t ix = 0; ix < 10; ++ix, ++k) {
        s.x[k] = (static_cast<double>(ix) + 0.5) * a;
        s.y[k] = (static_cast<double>(iy) + 0.5) * a;
        s.z[k] = (static_cast<double>(iz) + 0.5) * a;
        s.vx[k] = s.vy[k] = s.vz[k] = 0;
      }
  s.sync();
  return s;
}

}  // namespace

TEST(AnalysisBedHeight, LayeredPackingGivesItsTop) {
  const double phi = kPi / 6;
  // threshold 0.4 phi: the crossing lies 0.6 a above the top layer's centre, 0.1 a above
  // the top of a K-layer packing: H = (K + 0.1) a
  Diag d("bed_height", {{"dz", 0.01}, {"threshold", 0.4 * phi}, {"average_start", 0.01}});
  State s7 = lattice(7);
  d.analyze(s7.sync());  // t = 0: in the time series, not in the averages
  State s9 = lattice(9), s6 = lattice(6);
  s9.v.step = 1000, s9.v.time = 0.01;
  d.analyze(s9.sync());
  s6.v.step = 2000, s6.v.time = 0.02;
  d.analyze(s6.sync());
  s6.v.step = 3000, s6.v.time = 0.03;
  const auto obs = d.finish(s6.sync());
  const Csv c(d.dir() / "bed_height.csv");
  ASSERT_EQ(c.rows, 3u);
  EXPECT_NEAR(c["height [m]"][0], 0.071, 1e-14);
  EXPECT_NEAR(c["height [m]"][1], 0.091, 1e-14);
  EXPECT_NEAR(c["height [m]"][2], 0.061, 1e-14);
  EXPECT_EQ(obs.at("samples").get<int>(), 2);
  EXPECT_NEAR(obs.at("mean").get<double>(), 0.076, 1e-14);
  EXPECT_NEAR(obs.at("std").get<double>(), 0.015, 1e-9);
  EXPECT_NEAR(obs.at("min").get<double>(), 0.061, 1e-14);
  EXPECT_NEAR(obs.at("max").get<double>(), 0.091, 1e-14);
  const Csv p(d.dir() / "bed_height_profile.csv");
  ASSERT_EQ(p.rows, 20u);
  for (size_t k = 0; k < 20; ++k) {
    const double want = k < 6 ? phi : k < 9 ? phi / 2 : 0.0;  // mean of the 9- and 6-layer beds
    EXPECT_NEAR(p["eps_s [1]"][k], want, 1e-14) << k;
  }
  // the averaged profile: slab 8 (phi/2) is the highest above 0.4 phi
  EXPECT_NEAR(obs.at("profile_height").get<double>(), 0.085 + 0.01 * 0.1 / 0.5, 1e-14);

  // the default threshold 0.3, computed from the stated interpolation
  Diag d2("bed_height", {{"dz", 0.01}});
  const auto o2 = d2.finish(lattice(7).sync());
  EXPECT_EQ(o2.at("samples").get<int>(), 0);  // the final call takes no sample
  Diag d3("bed_height", {{"dz", 0.01}});
  State s3 = lattice(7);
  d3.analyze(s3.sync());
  d3.finish(s3.sync());
  EXPECT_NEAR(Csv(d3.dir() / "bed_height.csv")["height [m]"][0], 0.065 + 0.01 * (phi - 0.3) / phi, 1e-14);
}

TEST(AnalysisCirculationRate, CounterCurrentPartsOfAKnownCirculation) {
  // 8 layers (H = 0.08 at threshold phi/2); up in the middle, down at the walls:
  // vz = U sin(2 pi x / Lx): columns 5..9 move down
  const double U = 0.7, a = 0.01, phi = kPi / 6;
  State s = lattice(8);
  for (size_t k = 0; k < s.id.size(); ++k) s.vz[k] = U * std::sin(2 * kPi * s.x[k] / 0.1), s.vx[k] = 0.1;
  // one fast fountain particle above the bed: not part of it
  s.id.push_back(9999), s.x.push_back(0.05), s.y.push_back(0.01), s.z.push_back(0.15);
  for (auto *col : {&s.vx, &s.vy, &s.wx, &s.wy, &s.wz, &s.fx, &s.fy, &s.fz}) col->push_back(0);
  s.vz.push_back(-5.0), s.radius.push_back(a / 2), s.mass.push_back(s.mass[0]);
  s.inertia.push_back(s.inertia[0]), s.set.push_back(0);
  Diag d("circulation_rate", {{"dz", 0.01}, {"threshold", phi / 2}});
  d.analyze(s.sync());
  const auto obs = d.finish(s.sync());

  // the parts from their definitions
  const double area = 0.1 * 0.02, h = 0.08, vp = kPi / 6 * a * a * a;
  double nb = 0, nneg = 0, speed = 0, mom = 0;
  for (size_t k = 0; k + 1 < s.id.size(); ++k) {
    nb += 1;
    if (s.vz[k] < 0) nneg += 1, speed -= s.vz[k], mom -= s.mass[k] * s.vz[k];
  }
  const double eps = nb * vp / (area * h), f_neg = nneg / nb, v_neg = speed / nneg;
  const double rho = s.mass[0] / vp;
  const double rate = rho * eps * f_neg * v_neg * area;
  EXPECT_NEAR(f_neg, 0.5, 1e-15);  // the construction: half the columns go down
  EXPECT_NEAR(eps, phi, 1e-14);
  EXPECT_NEAR(rate, mom / h, 1e-12 * rate);  // equal densities: downward momentum / H
  const Csv c(d.dir() / "circulation_rate.csv");
  ASSERT_EQ(c.rows, 1u);
  EXPECT_NEAR(c["bed_height [m]"][0], h, 1e-14);
  EXPECT_NEAR(c["eps_s_bulk [1]"][0], eps, 1e-12);
  EXPECT_NEAR(c["f_neg [1]"][0], f_neg, 1e-14);
  EXPECT_NEAR(c["v_neg [m/s]"][0], v_neg, 1e-12);
  EXPECT_NEAR(c["rate [kg/s]"][0], rate, 1e-12 * rate);
  EXPECT_NEAR(obs.at("rate").get<double>(), rate, 1e-12 * rate);
  EXPECT_EQ(obs.at("samples").get<int>(), 1);
}

TEST(AnalysisCollisions, SharesAndCountsFromThePairList) {
  State s(5);
  std::vector<uint32_t> pi = {0, 1, 2, 4, 0, 3}, pj = {1, 2, 3, 0, 1, 2};
  std::vector<uint8_t> wall = {0, 0, 0, 1, 1, 0};
  std::vector<double> gap = {-1e-5, 1e-5, -1e-6, -1e-6, 1e-4, 0.0}, fn(6, 0.0);
  s.v.n_pairs = pi.size();
  s.v.pair_i = pi.data(), s.v.pair_j = pj.data(), s.v.pair_is_wall = wall.data();
  s.v.pair_gap = gap.data(), s.v.pair_fn = fn.data();
  Diag d("collisions", {});
  d.analyze(s.sync());
  const auto obs = d.finish(s.sync());
  const Csv c(d.dir() / "collisions.csv");
  ASSERT_EQ(c.rows, 1u);
  EXPECT_EQ(c["particles [1]"][0], 5.0);
  EXPECT_EQ(c["contacts_particle [1]"][0], 2.0);  // (0,1) and (2,3); (1,2) apart, (3,2) at 0
  EXPECT_EQ(c["contacts_wall [1]"][0], 1.0);      // particle 4
  EXPECT_DOUBLE_EQ(c["share_particle [1]"][0], 4.0 / 5);
  EXPECT_DOUBLE_EQ(c["share_wall [1]"][0], 1.0 / 5);
  EXPECT_DOUBLE_EQ(c["share_any [1]"][0], 1.0);
  EXPECT_DOUBLE_EQ(c["coordination [1]"][0], 4.0 / 5);
  EXPECT_DOUBLE_EQ(obs.at("share_any").get<double>(), 1.0);
  // a wider contact gap takes in the pairs within it
  Diag d2("collisions", {{"contact_gap", 2e-5}});
  d2.analyze(s.sync());
  const auto o2 = d2.finish(s.sync());
  EXPECT_DOUBLE_EQ(o2.at("coordination").get<double>(), 2.0 * 4 / 5);
  // a pair naming a particle that does not exist is a clear error
  pi[0] = 7;
  Diag d3("collisions", {});
  EXPECT_NE(d3.analyze_error(s.sync()).find("names particle 7"), std::string::npos);
}

namespace {

// A moving bed for the checkpoint test: state at sample `call`.
State moving(int call) {
  State s = cell_filled(6, 17);
  set_domain(s, {0, 0, 0}, {1, 1, 1});
  for (size_t k = 0; k < s.id.size(); ++k) {
    const double ph = static_cast<double>(k) * 0.37 + call;
    s.vx[k] = std::sin(ph), s.vy[k] = 0.3 * std::cos(2 * ph), s.vz[k] = std::cos(ph);
    s.z[k] = std::fmod(s.z[k] + 0.13 * call, 1.0);
  }
  s.v.step = static_cast<uint64_t>(100 * call), s.v.time = 1e-3 * call;
  s.sync();
  return s;
}

}  // namespace

TEST(AnalysisParticleDiagnostics, CheckpointStateRestoresTheAccumulators) {
  const std::vector<std::pair<std::string, nlohmann::json>> models = {
      {"velocity_profiles", {{"heights", {0.3, 0.6}}, {"band", 0.2}, {"bins", 4}}},
      {"mass_flux", {{"cells", {4, 1, 4}}, {"heights", {0.5}}}},
      {"granular_temperature", {{"cells", {4, 1, 4}}}},
      {"lacey_mixing", {{"cells", {4, 1, 4}}}},
      {"bed_height", {{"dz", 0.1}, {"threshold", 1e-6}}},
      {"circulation_rate", {{"dz", 0.1}, {"threshold", 1e-6}}},
      {"collisions", {}}};
  for (const auto &[name, params] : models) {
    SCOPED_TRACE(name);
    Diag whole(name, params, "whole");
    for (int call = 0; call < 4; ++call) {
      const State st = moving(call);
      whole.analyze(st.v);
    }
    const State last = moving(5);
    const auto obs_whole = whole.finish(last.v);

    Diag first(name, params, "first");
    for (int call = 0; call < 2; ++call) {
      const State st = moving(call);
      first.analyze(st.v);
    }
    const std::string state = first.state();
    first.out().flush();
    Diag second(name, params, "second");
    ASSERT_EQ(second.restore(state), "");
    for (int call = 2; call < 4; ++call) {
      const State st = moving(call);
      second.analyze(st.v);
    }
    const auto obs_restored = second.finish(last.v);
    EXPECT_EQ(obs_restored, obs_whole);
    // every file: the restored run's file equals the uninterrupted one, or (time
    // series) continues the first part without a second header
    for (const auto &e : fs::directory_iterator(whole.dir())) {
      const std::string file = e.path().filename().string();
      const std::string want = slurp(e.path());
      const std::string got = slurp(second.dir() / file);
      const std::string part = fs::exists(first.dir() / file) ? slurp(first.dir() / file) : "";
      if (got != want) {
        EXPECT_EQ(part + got, want) << file;
      }
    }
    // a state of another model is refused with a clear message
    Diag other(name == "collisions" ? "bed_height" : "collisions", {}, "other");
    EXPECT_NE(other.restore(state).find("expected"), std::string::npos);
  }
}
