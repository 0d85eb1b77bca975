// Shadow closures (effects.shadow, framework/src/engine/shadow.hpp): a closure shadowing the
// driving one gives ratio 1 in every bin; Schiller-Naumann over Stokes on a dilute state
// gives 1 + 0.15 Re_p^0.687 per bin; a bridge law over itself gives 1, and over itself
// with twice the surface tension 2 (the capillary force is linear in gamma, the
// lubrication does not depend on it); the dynamics are bitwise the same with and without
// shadows; bad input names its path.
#include "coupling_helpers.hpp"
#include "run_helpers.hpp"
#include "engine/shadow.hpp"

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/output.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace wetbed;
using nlohmann::json;

namespace {

// coupling_helpers.hpp's column of 2 mm glass beads, fluidised by a 1.5 m/s inlet
// (beetstra), 4 ms.
json coupled_scene(const json &shadow, int count = 150) {
  json s = wbtest::coupled_scene(count);
  s["time"] = {{"dt", 1e-5}, {"end", 4e-3}};
  s["fluid"]["boundaries"]["z_min"]["velocity"] = 1.5;
  s["effects"]["drag"] = {{"model", "beetstra"}};
  if (!shadow.is_null()) s["effects"]["shadow"] = shadow;
  return s;
}

struct RunResult {
  json summary;
  ParticleStore particles;
  wbtest::fs::path dir;
};

RunResult run_scene(const json &scene_json, const std::string &tag) {
  const Scene scene = wbtest::resolve(scene_json);
  RunResult r;
  r.dir = wbtest::fresh_dir(tag);
  OutputDir out(r.dir.string(), false);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, &out, opt);
  r.summary = sim.run();
  out.finalize();
  r.particles = sim.particles();
  return r;
}

void expect_same_state(const ParticleStore &a, const ParticleStore &b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    // bitwise: the shadows never write into the dynamics
    ASSERT_EQ(a.x[k], b.x[k]) << k;
    ASSERT_EQ(a.z[k], b.z[k]) << k;
    ASSERT_EQ(a.vz[k], b.vz[k]) << k;
    ASSERT_EQ(a.wx[k], b.wx[k]) << k;
  }
}

TEST(ShadowClosures, DragShadowingItselfIsOneInEveryBinAndLeavesTheDynamicsAlone) {
  const json shadow = {{"drag", {{{"model", "beetstra"}}, {{"model", "gidaspow"}}}}, {"every", 5e-4}};
  const RunResult with = run_scene(coupled_scene(shadow), "shadow_drag_self");
  const RunResult without = run_scene(coupled_scene(nullptr), "shadow_drag_none");
  expect_same_state(with.particles, without.particles);
  EXPECT_EQ(with.summary["fluid"].dump(), without.summary["fluid"].dump());

  const wbtest::Csv c = wbtest::read_csv(with.dir / "shadow_drag_beetstra.csv");
  ASSERT_FALSE(c.rows.empty());
  double samples = 0;
  for (const auto &row : c.rows) {
    EXPECT_EQ(row[c.col("mean_ratio [1]")], 1.0);
    EXPECT_EQ(row[c.col("force_ratio [1]")], 1.0);
    samples += row[c.col("samples [1]")];
  }
  const json &o = with.summary["observables"]["shadow"];
  // 4 ms with samples every 0.5 ms on gas steps (every 0.05 ms): t = 0, 0.5, ..., 4 ms
  EXPECT_EQ(o["drag_sample_times"], 9);
  const json &self = o["drag"]["beetstra"];
  EXPECT_EQ(self["samples"].get<double>(), 9.0 * 150);
  EXPECT_EQ(self["mean_ratio"].get<double>(), 1.0);
  EXPECT_EQ(samples + self["outside_bins"].get<double>(), self["samples"].get<double>());
  EXPECT_TRUE(o["drag"].contains("gidaspow"));
  EXPECT_TRUE(with.summary["stages"].contains("shadow"));
  EXPECT_TRUE(wbtest::fs::exists(with.dir / "shadow_drag_gidaspow.csv"));
}

// Stokes drives, Schiller-Naumann shadows, on a state the test sets: particles of a
// dilute column (eps ~ 0.95) moving at different speeds through a uniform gas. Both take
// Re_p = Re/eps = rho_g d W / mu, so the ratio is 1 + 0.15 Re_p^0.687 (Re_p < 1000).
TEST(ShadowClosures, SchillerNaumannOverStokesIsTheClosedFormPerBin) {
  json sj = coupled_scene({{"drag", {{{"model", "schiller_naumann"}}}},
                           {"eps_bins", {{"n", 4}, {"lo", 0.9}, {"hi", 1.0}}},
                           {"re_bins", {{"n", 6}, {"lo", 0.1}, {"hi", 1000}, {"spacing", "log"}}}},
                          40);
  sj["effects"]["drag"] = {{"model", "stokes"}};
  const Scene scene = wbtest::resolve(sj);
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  ParticleStore p = sim.particles();
  const std::size_t n = p.size();
  for (std::size_t a = 0; a < n; ++a)
    p.vz[a] = -0.02 * std::pow(1.12, static_cast<double>(a));  // W to ~2 m/s
  Timers timers;
  coupling::Exchange ex(*scene.fluid, *scene.drag, nullptr, timers);
  shadow::Shadow sh(*scene.shadow, nullptr, null_host(), timers);
  ex.void_fraction(p);
  const std::size_t nc = coupling::Grid::of(scene.fluid->gas).cells();
  const std::vector<double> ux(nc, 0.0), uz(nc, 0.3), zero(nc, 0.0);
  const coupling::GasFields gas{ux, ux, uz, zero, zero, zero};
  ex.exchange(p, gas, 5e-5);
  ex.observe_batches(p, 5e-5, sh);

  const ShadowScene &ss = *scene.shadow;
  const std::size_t ne = ss.eps.edges.size() - 1, nr = ss.re.edges.size() - 1;
  std::vector<double> count(ne * nr, 0.0), sum(ne * nr, 0.0);
  const double rho = 1.2, mu = 1.8e-5, d = 2e-3;
  for (std::size_t a = 0; a < n; ++a) {
    const double eps = ex.particle_eps()[a], w = std::abs(0.3 - p.vz[a]);
    const double re = rho * eps * d * w / mu, re_p = rho * d * w / mu;
    ASSERT_LT(re_p, 1000);
    const long e = shadow::bin_of(ss.eps.edges, eps), r = shadow::bin_of(ss.re.edges, re);
    if (e < 0 || r < 0) continue;
    const std::size_t k = static_cast<std::size_t>(e) + ne * static_cast<std::size_t>(r);
    count[k] += 1;
    sum[k] += 1 + 0.15 * std::pow(re_p, 0.687);
  }
  const auto &bins = sh.drag_bins(0);
  std::size_t filled = 0;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    ASSERT_EQ(bins[k].samples, count[k]) << "bin " << k;
    if (count[k] == 0) continue;
    ++filled;
    EXPECT_NEAR(bins[k].sum_ratio / bins[k].rated, sum[k] / count[k], 1e-12 * sum[k] / count[k])
        << "bin " << k;
  }
  EXPECT_GE(filled, 3u);  // the state spans several Re bins
  EXPECT_EQ(sh.drag_total(0).samples, static_cast<double>(n));
}

// Bridged pairs: three touching pairs approaching and separating along x, one particle
// on the floor, water-like liquid with viscosity (lubrication on).
json wet_scene(const json &shadow) {
  const double d = 3e-3, r = 0.5 * d, g = -1e-6;
  json pos = json::array(), vel = json::array();
  for (int k = 0; k < 3; ++k) {
    const double y = -0.006 + 0.005 * k, z = 0.01;
    pos.push_back({-r - 0.5 * g, y, z});
    pos.push_back({r + 0.5 * g, y, z});
    const double v = 0.01 * (k - 1);  // approaching, resting, separating
    vel.push_back({v, 0, 0});
    vel.push_back({-v, 0, 0});
  }
  pos.push_back({0.005, 0.005, r + g});
  vel.push_back({0.002, 0, -0.001});
  json s = {
      {"schema_version", 1},
      {"domain", {{"lo", {-0.01, -0.01, 0}}, {"hi", {0.01, 0.01, 0.02}}}},
      {"time", {{"dt", 1e-6}, {"end", 3e-4}}},
      {"gravity", {0, 0, 0}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", d}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "list"}, {"positions", pos}, {"velocities", vel}}}},
      {"walls", "box"},
      {"effects",
       {{"contact",
         {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
          {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}},
        {"cohesion",
         {{"model", "rabinovich"},
          {"surface_tension", 0.0721},
          {"contact_angle_deg", 30},
          {"viscosity", 1e-3},
          {"liquid", {{"fraction", 0.01}}}}}}}};
  if (!shadow.is_null()) s["effects"]["shadow"] = shadow;
  return s;
}

TEST(ShadowClosures, BridgeLawShadowingItselfIsOneAndTwiceTheSurfaceTensionTwo) {
  const json same = {
      {"model", "rabinovich"}, {"surface_tension", 0.0721}, {"contact_angle_deg", 30}, {"viscosity", 1e-3}};
  const json shadow = {{"cohesion", {same}}};
  const RunResult with = run_scene(wet_scene(shadow), "shadow_wet_self");
  const RunResult without = run_scene(wet_scene(nullptr), "shadow_wet_none");
  expect_same_state(with.particles, without.particles);
  EXPECT_EQ(with.summary["liquid"].dump(), without.summary["liquid"].dump());

  const json &o = with.summary["observables"]["shadow"]["cohesion"]["rabinovich"];
  // 4 bridges (3 pairs, 1 wall) from the second evaluation on, every step
  EXPECT_GE(o["samples"].get<double>(), 4.0 * 250);
  EXPECT_EQ(o["mean_ratio"].get<double>(), 1.0);
  EXPECT_EQ(o["force_ratio"].get<double>(), 1.0);
  EXPECT_EQ(o["lubrication_normal_ratio"].get<double>(), 1.0);
  EXPECT_EQ(o["lubrication_tangential_ratio"].get<double>(), 1.0);
  EXPECT_EQ(o["beyond_rupture"].get<double>(), 0.0);
  const wbtest::Csv c = wbtest::read_csv(with.dir / "shadow_cohesion_rabinovich.csv");
  ASSERT_FALSE(c.rows.empty());
  for (const auto &row : c.rows) EXPECT_EQ(row[c.col("mean_ratio [1]")], 1.0);

  // the capillary force is linear in the surface tension; the lubrication does not see it
  json twice = same;
  twice["surface_tension"] = 2 * 0.0721;
  const RunResult t = run_scene(wet_scene({{"cohesion", {twice}}, {"every", 1e-5}}), "shadow_wet_twice");
  const json &o2 = t.summary["observables"]["shadow"]["cohesion"]["rabinovich"];
  EXPECT_NEAR(o2["mean_ratio"].get<double>(), 2.0, 1e-14);
  EXPECT_NEAR(o2["force_ratio"].get<double>(), 2.0, 1e-14);
  EXPECT_NEAR(o2["lubrication_normal_ratio"].get<double>(), 1.0, 1e-9);  // |fn + F_cap|: round-off
  EXPECT_NEAR(o2["lubrication_tangential_ratio"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(t.summary["observables"]["shadow"]["cohesion_sample_times"], 31);  // t = 0, 10 us, ..., 300 us
}

TEST(ShadowClosures, AccumulatorsSurviveSaveAndLoad) {
  const Scene scene =
      wbtest::resolve(wet_scene({{"cohesion", {{{"model", "willett"}, {"surface_tension", 0.07}}}}}));
  Timers timers;
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  for (int k = 0; k < 20; ++k) sim.step();
  const ckpt::Sections s = sim.save_state();
  Simulation again(scene, nullptr, opt);
  again.load_state(s);
  EXPECT_EQ(*again.save_state().find("shadow"), *s.find("shadow"));
  ShadowScene drag_only = *scene.shadow;  // (a bridge shadow needs its driving law)
  drag_only.cohesion.clear();
  shadow::Shadow other(drag_only, nullptr, null_host(), timers);
  EXPECT_THROW(other.load_state("short"), ckpt::CheckpointError);
}

std::vector<Issue> issues_of(const json &scene) {
  try {
    wbtest::resolve(scene);
  } catch (const InputError &e) {
    return e.issues();
  }
  return {};
}

bool has_issue(const std::vector<Issue> &issues, const std::string &path, const std::string &words) {
  for (const Issue &i : issues)
    if (i.path == path && i.message.find(words) != std::string::npos) return true;
  std::string all;
  for (const Issue &i : issues) all += "  " + i.str() + "\n";
  ADD_FAILURE() << "no issue at " << path << " containing '" << words << "'; issues:\n" << all;
  return false;
}

TEST(ShadowClosures, BadInputNamesItsPath) {
  auto is = issues_of(coupled_scene({{"drag", {{{"model", "koch_hil"}}}}, {"evry", 1}}));
  has_issue(is, "effects.shadow.drag[0].model", "koch_hill");
  has_issue(is, "effects.shadow.evry", "every");
  is = issues_of(coupled_scene({{"drag", {{{"model", "gidaspow"}}, {{"model", "gidaspow"}}}},
                                {"eps_bins", {0.4, 0.6, 0.5}},
                                {"re_bins", {{"n", 4}, {"lo", 0}, {"hi", 100}, {"spacing", "log"}}},
                                {"gap_bins", {{"n", 4}, {"lo", 1}, {"hi", 0}}}}));
  has_issue(is, "effects.shadow.drag[1].model", "twice");
  has_issue(is, "effects.shadow.eps_bins[2]", "ascending");
  has_issue(is, "effects.shadow.re_bins.lo", "log");
  has_issue(is, "effects.shadow.gap_bins.hi", "> lo");
  is = issues_of(coupled_scene({{"cohesion", {{{"model", "willett"}, {"surface_tension", 0.07}}}},
                                {"drag", {{{"model", "rabinovich"}}}}}));
  has_issue(is, "effects.shadow.cohesion", "effects.cohesion");
  has_issue(is, "effects.shadow.drag[0].model", "");
  is = issues_of(coupled_scene({{"drag", {{{"model", "gidaspow"}, {"switch_eps", 2}}}}}));
  EXPECT_FALSE(is.empty());  // a shadow model's parameters go through its plugin's schema
  is = issues_of(coupled_scene(json::object()));
  has_issue(is, "effects.shadow", "names no closure");
}

}  // namespace
