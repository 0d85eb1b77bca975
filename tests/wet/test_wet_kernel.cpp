// Kernel side of liquid bridges with the test law test_bridge (tests/wet/plugins): a
// bridge forms only after the surfaces touched, persists after separation and ruptures
// at the model's rupture distance; split rules; particle-wall bridges; liquid
// conservation to round-off with many bridges forming and rupturing, with 1 and 2
// threads and through outlets; a dry scene runs exactly as before.
#include "wet_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using nlohmann::json;
using wbwet::kD;

namespace {

wetbed::RunOptions threads(int n) {
  wetbed::RunOptions o;
  o.threads = n;
  return o;
}

// Two particles on the x axis at z = 1 cm, surfaces `gap` apart, velocities +-v.
json pair_scene(double gap, double v, double density = wbwet::kRho) {
  const double h = 0.5 * (kD + gap);
  json s =
      wbwet::list_scene(json::array({{-h, 0, 0.01}, {h, 0, 0.01}}), json::array({{v, 0, 0}, {-v, 0, 0}}));
  s["materials"]["glass"]["density"] = density;
  s["effects"]["cohesion"] = wbwet::cohesion(0.01);
  return s;
}

TEST(WetKernel, BridgeFormsOnlyAfterTouchPersistsAndRupturesAtTheModelDistance) {
  const wetbed::Scene scene = wbwet::resolve(pair_scene(2e-4, 0.5));
  wetbed::Simulation sim(scene, nullptr, threads(1));
  ASSERT_TRUE(sim.wet());
  const auto &p = sim.particles();
  const double l0 = wbwet::film(0.01), v_expected = 2 * 0.1 * l0;  // equal split, share 0.1
  // the neighbour range reaches the largest bridge's rupture distance
  EXPECT_NEAR(sim.neighbours().settings().range, wbwet::lian(v_expected), 1e-15);
  bool touched = false, formed = false, ruptured = false;
  double last_gap_with_bridge = -1;
  for (int s = 0; s < 4000 && !ruptured; ++s) {
    const std::uint32_t a = wbwet::index_of(p, 0), b = wbwet::index_of(p, 1);
    const double gap_before = wbwet::pair_gap(p, a, b);
    const double vb = sim.bridge_volume(a, b);
    if (!touched) {
      EXPECT_EQ(vb, 0.0) << "a bridge before the surfaces touched (step " << s << ", gap " << gap_before
                         << ")";
    }
    sim.step();
    const std::uint32_t a2 = wbwet::index_of(p, 0), b2 = wbwet::index_of(p, 1);
    const double gap = wbwet::pair_gap(p, a2, b2);  // the gap this step's forces saw
    const double v = sim.bridge_volume(a2, b2);
    if (gap <= 0) touched = true;
    if (v > 0) {
      ASSERT_TRUE(touched);
      formed = true;
      EXPECT_NEAR(v, v_expected, 1e-24);
      EXPECT_LE(gap, wbwet::lian(v)) << "bridge alive beyond the rupture distance";
      last_gap_with_bridge = gap;
    } else if (formed) {
      ruptured = true;
      EXPECT_GT(gap, wbwet::lian(v_expected));
    }
    ASSERT_LT(wbwet::conservation_error(sim), 1e-14);
  }
  ASSERT_TRUE(formed);
  ASSERT_TRUE(ruptured);
  EXPECT_GT(last_gap_with_bridge, 0.0) << "the bridge should persist after separation";
  // equal split: each got back what it gave
  for (std::uint32_t a = 0; a < 2; ++a) EXPECT_NEAR(p.liquid[a], l0, 1e-15 * l0);
  EXPECT_EQ(sim.bridges_formed(), 1u);
  EXPECT_EQ(sim.bridges_ruptured(), 1u);
}

// Heavy particles pulled apart from contact at constant speed: the bridge ruptures on
// the step whose gap first exceeds S_c = (1 + theta/2) V^(1/3).
TEST(WetKernel, PairPulledApartAtConstantSpeedRupturesAtTheRuptureDistance) {
  const double v = 0.02, gap0 = -1e-7, dt = 1e-6;
  json sj = pair_scene(gap0, -v, 2.505e9);
  // a skin far below the rupture distance: the list is rebuilt many times while the
  // stretched bridge is beyond the near cutoff, and must keep it
  sj["neighbour"] = {{"skin", 2e-5}};
  const wetbed::Scene scene = wbwet::resolve(sj);
  wetbed::Simulation sim(scene, nullptr, threads(1));
  const auto &p = sim.particles();
  ASSERT_GT(sim.bridge_volume(0, 1), 0.0) << "touching at t = 0: a bridge forms in the first evaluation";
  const double sc = wbwet::lian(sim.bridge_volume(0, 1));
  const double t_rupture = (sc - gap0) / (2 * v);
  std::uint64_t rupture_step = 0;
  for (int s = 0; s < 20000 && rupture_step == 0; ++s) {
    sim.step();
    if (sim.bridge_volume(wbwet::index_of(p, 0), wbwet::index_of(p, 1)) == 0) rupture_step = sim.steps();
  }
  ASSERT_GT(rupture_step, 0u);
  EXPECT_GT(sim.neighbours().builds(), 10u);
  // 35 kg spheres: the capillary pull changes the gap by < 1e-9 m over the run
  EXPECT_NEAR(static_cast<double>(rupture_step) * dt, t_rupture, 1.5 * dt);
}

TEST(WetKernel, WallBridgeDrawsFromTheParticleOnly) {
  // resting on the floor with a small overlap, gravity on
  json s = wbwet::list_scene(json::array({{0, 0, 0.5 * kD - 1e-6}}), json::array({{0, 0, 0}}), 1e-5, 1e-3,
                             {0, 0, -9.81});
  s["effects"]["cohesion"] = wbwet::cohesion(0.02);
  const wetbed::Scene sim_scene = wbwet::resolve(s);
  wetbed::Simulation sim(sim_scene, nullptr, threads(1));
  for (int k = 0; k < 20; ++k) sim.step();
  const auto t = sim.liquid_totals();
  const double l0 = wbwet::film(0.02);
  EXPECT_EQ(t.bridges_pw, 1u);
  EXPECT_EQ(t.bridges_pp, 0u);
  EXPECT_NEAR(t.bridges, 0.1 * l0, 1e-15 * l0);
  EXPECT_NEAR(sim.particles().liquid[0], 0.9 * l0, 1e-15 * l0);
  EXPECT_NEAR(sim.bridge_volume(0, -1 - 4), 0.1 * l0, 1e-15 * l0);  // z_min is wall 4 of "box"
}

TEST(WetKernel, SplitRulesR3WeightedAndFixed) {
  const double d1 = 3e-3, d2 = 2e-3, gap = -1e-7;
  const double x2 = 0.5 * (d1 + d2) + gap;
  auto scene = [&](json extra) {
    json s =
        wbwet::list_scene(json::array({{0, 0, 0.01}, {x2, 0, 0.01}}), json::array({{0, 0, 0}, {0, 0, 0}}));
    s["particles"][0]["diameters"] = {d1, d2};
    s["effects"]["cohesion"] = wbwet::cohesion(0.01, 0, extra);
    return s;
  };
  const double l1 = wbwet::film(0.01, d1), l2 = wbwet::film(0.01, d2);
  {
    const wetbed::Scene sim_scene = wbwet::resolve(scene({{"split", "r3_weighted"}, {"share", 0.2}}));
    wetbed::Simulation sim(sim_scene, nullptr, threads(1));
    const auto &p = sim.particles();
    const std::uint32_t a = wbwet::index_of(p, 0), b = wbwet::index_of(p, 1);
    const double v = 0.2 * (l1 + l2), w1 = d1 * d1 * d1 / (d1 * d1 * d1 + d2 * d2 * d2);
    EXPECT_NEAR(sim.bridge_volume(a, b), v, 1e-15 * v);
    EXPECT_NEAR(p.liquid[a], l1 - v * w1, 1e-15 * l1);
    EXPECT_NEAR(p.liquid[b], l2 - v * (1 - w1), 1e-15 * l2);
  }
  {
    const double vb = 0.5 * l2;  // more than the small particle can give as a half? no: 0.25 l2 each
    const wetbed::Scene sim_scene = wbwet::resolve(scene({{"split", "fixed"}, {"bridge_volume", vb}}));
    wetbed::Simulation sim(sim_scene, nullptr, threads(1));
    const auto &p = sim.particles();
    const std::uint32_t a = wbwet::index_of(p, 0), b = wbwet::index_of(p, 1);
    EXPECT_NEAR(sim.bridge_volume(a, b), vb, 1e-15 * vb);
    EXPECT_NEAR(p.liquid[a], l1 - 0.5 * vb, 1e-15 * l1);
    EXPECT_NEAR(p.liquid[b], l2 - 0.5 * vb, 1e-15 * l2);
  }
  {
    // a fixed volume larger than the films: the bridge takes what there is
    const double vb = 4 * l1;
    const wetbed::Scene sim_scene = wbwet::resolve(scene({{"split", "fixed"}, {"bridge_volume", vb}}));
    wetbed::Simulation sim(sim_scene, nullptr, threads(1));
    const auto &p = sim.particles();
    const std::uint32_t a = wbwet::index_of(p, 0), b = wbwet::index_of(p, 1);
    EXPECT_NEAR(sim.bridge_volume(a, b), l1 + l2, 1e-15 * l1);
    EXPECT_EQ(p.liquid[a], 0.0);
    EXPECT_EQ(p.liquid[b], 0.0);
  }
}

// A wet pile poured into a box: hundreds of bridges form and rupture; the liquid is
// conserved to round-off at every check, and a run is reproducible for a thread count.
json pile_scene(double end = 0.12) {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.02, 0.02, 0.04}}}},
          {"time", {{"dt", 2e-5}, {"end", end}}},
          {"materials", {{"glass", {{"density", 2505}, {"diameter", kD}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "random_pack"},
             {"count", 250},
             {"seed", 3},
             {"velocity", {0.1, -0.2, -0.3}}}}},
          {"walls", "box"},
          {"neighbour", {{"sort_every", 200}}},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}},
            {"cohesion", wbwet::cohesion(0.01, 1e-3)}}}};
}

struct PileRun {
  std::vector<double> x, liquid;
  std::uint64_t formed = 0, ruptured = 0;
  double max_error = 0;
};

PileRun run_pile(int nthreads, const json &scene_json) {
  const wetbed::Scene scene = wbwet::resolve(scene_json);
  wetbed::Simulation sim(scene, nullptr, threads(nthreads));
  PileRun r;
  const auto nsteps = static_cast<int>(std::llround(scene.end / scene.dt));
  for (int s = 0; s < nsteps; ++s) {
    sim.step();
    if (s % 50 == 0) r.max_error = std::max(r.max_error, wbwet::conservation_error(sim));
  }
  r.max_error = std::max(r.max_error, wbwet::conservation_error(sim));
  r.x = sim.particles().x;
  r.liquid = sim.particles().liquid;
  r.formed = sim.bridges_formed();
  r.ruptured = sim.bridges_ruptured();
  return r;
}

TEST(WetKernel, LiquidConservedWithManyBridgesOneAndTwoThreads) {
  const json scene = pile_scene();
  const PileRun one = run_pile(1, scene), two = run_pile(2, scene), two_again = run_pile(2, scene);
  for (const PileRun *r : {&one, &two}) {
    EXPECT_LT(r->max_error, 1e-13);
    EXPECT_GT(r->formed, 300u);
    EXPECT_GT(r->ruptured, 30u);
  }
  EXPECT_EQ(two.x, two_again.x) << "not reproducible with 2 threads";
  EXPECT_EQ(two.liquid, two_again.liquid);
}

// A touching pair falls through an outlet floor: when the lower one leaves, the bridge
// ruptures (half back to the upper particle) and the leaver's film goes out with it.
TEST(WetKernel, OutletRemovalAccountsForFilmsAndBridges) {
  json s = wbwet::list_scene(json::array({{0, 0, 0.004}, {0, 0, 0.004 + kD - 1e-7}}),
                             json::array({{0, 0, -0.5}, {0, 0, -0.5}}), 2e-6, 0.012);
  s["walls"] = json::array({{{"name", "bottom"}, {"plane", "z_min"}, {"outlet", true}}});
  s["effects"]["cohesion"] = wbwet::cohesion(0.01);
  const wetbed::Scene sim_scene = wbwet::resolve(s);
  wetbed::Simulation sim(sim_scene, nullptr, threads(1));
  const double l0 = wbwet::film(0.01), v = 0.2 * l0;
  ASSERT_NEAR(sim.liquid_totals().bridges, v, 1e-15 * v);
  bool left = false;
  while (sim.particles().size() == 2 && sim.time() < 0.012) sim.step();
  left = sim.particles().size() == 1;
  ASSERT_TRUE(left);
  const auto t = sim.liquid_totals();
  EXPECT_EQ(t.bridges_pp, 0u);
  EXPECT_NEAR(t.removed, l0 - 0.1 * l0 + 0.5 * v, 1e-15 * l0);
  EXPECT_NEAR(sim.particles().liquid[0], l0 - 0.1 * l0 + 0.5 * v, 1e-15 * l0);
  EXPECT_LT(wbwet::conservation_error(sim), 1e-15);
}

// The build's plugin folder without the cohesion library (links to the others).
const wetbed::PluginRegistry &registry_without_cohesion() {
  static wetbed::PluginRegistry *r = [] {
    const auto dir = wbtest::fresh_dir("plugins_without_cohesion");
    std::filesystem::create_directories(dir);
    for (const auto &e : std::filesystem::directory_iterator(WETBED_TEST_PLUGIN_DIR))
      if (e.path().filename().string().find("cohesion") == std::string::npos)
        std::filesystem::create_symlink(e.path(), dir / e.path().filename());
    auto *reg = new wetbed::PluginRegistry();
    reg->load_directories({dir.string()});
    return reg;
  }();
  return *r;
}

// A dry scene: no liquid column, the old neighbour range, and the same trajectory bit
// for bit whether the cohesion libraries (plugins/cohesion and the test law) are loaded
// or not.
TEST(WetKernel, DrySceneUnchangedWithCohesionLibraryPresent) {
  json dry = pile_scene(0.04);
  dry["effects"].erase("cohesion");
  ASSERT_EQ(registry_without_cohesion().find("rabinovich"), nullptr);
  ASSERT_NE(wbwet::registry().find("rabinovich"), nullptr);
  const wetbed::Scene with_lib = wbwet::resolve(dry),
                      without_lib = wetbed::resolve_scene(dry, registry_without_cohesion());
  wetbed::Simulation a(with_lib, nullptr, threads(2)), b(without_lib, nullptr, threads(2));
  EXPECT_FALSE(a.wet());
  EXPECT_FALSE(a.particles().has_liquid);
  EXPECT_TRUE(a.particles().liquid.empty());
  EXPECT_EQ(a.neighbours().settings().range, 0.0);
  EXPECT_EQ(a.neighbours().hist_stride_pairs(), b.neighbours().hist_stride_pairs());
  for (int s = 0; s < 2000; ++s) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.particles().x, b.particles().x);
  EXPECT_EQ(a.particles().vz, b.particles().vz);
  EXPECT_EQ(a.liquid_totals().initial, 0.0);
}

// Films and bridge volumes of an unequal pair (d1 = 3 mm, d2 = 2 mm) through approach,
// touch (the bridge takes from the films by the split rule), separation to rupture (the
// volume goes back by on_rupture), the trip to the box walls and back (wall bridges
// give back all they took) and a second touch (the new bridge takes from the new
// films), each stage checked against the values computed here by hand, to round-off.
struct Films {
  double a = 0, b = 0;
};
struct Stages {
  double v1 = 0;  // first bridge
  Films touch1, rupture1;
  double v2 = 0;  // second bridge
  Films touch2;
};

void run_bookkeeping_sequence(const json &liquid_extra, const Stages &want, const std::string &what) {
  SCOPED_TRACE(what);
  const double d1 = 3e-3, d2 = 2e-3, gap = 2e-4, v = 0.5;
  const double xa = -0.5 * d1 - 0.5 * gap, xb = 0.5 * d2 + 0.5 * gap;
  json s = wbwet::list_scene(json::array({{xa, 0, 0.01}, {xb, 0, 0.01}}),
                             json::array({{v, 0, 0}, {-v, 0, 0}}), 1e-6, 1.0);
  s["particles"][0]["diameters"] = {d1, d2};
  s["effects"]["cohesion"] = wbwet::cohesion(0.01, 0, liquid_extra);
  const wetbed::Scene scene = wbwet::resolve(s);
  wetbed::Simulation sim(scene, nullptr, threads(1));
  const auto &p = sim.particles();
  const double tol = 1e-15 * (wbwet::film(0.01, d1) + wbwet::film(0.01, d2));
  auto films = [&] { return Films{p.liquid[wbwet::index_of(p, 0)], p.liquid[wbwet::index_of(p, 1)]}; };
  auto expect_films = [&](const Films &f, const Films &w, const char *stage) {
    EXPECT_NEAR(f.a, w.a, tol) << stage << ": film of the large particle";
    EXPECT_NEAR(f.b, w.b, tol) << stage << ": film of the small particle";
  };
  int stage = 0;  // 0 approach, 1 first bridge, 2 ruptured (walls and back), 3 second bridge
  double last_v = 0;
  for (int k = 0; k < 200000 && stage < 3; ++k) {
    const Films before = films();
    const bool wall_bridges_before = sim.liquid_totals().bridges_pw > 0;
    sim.step();
    const double vb = sim.bridge_volume(wbwet::index_of(p, 0), wbwet::index_of(p, 1));
    ASSERT_LT(wbwet::conservation_error(sim), 1e-14) << "step " << k;
    if (stage == 0 && vb > 0) {
      stage = 1;
      EXPECT_NEAR(vb, want.v1, tol) << "first bridge";
      expect_films(films(), want.touch1, "first touch");
    } else if (stage == 1) {
      if (vb > 0) {
        EXPECT_EQ(vb, last_v) << "the bridge volume changed while it lived";
      } else {
        stage = 2;
        ASSERT_EQ(sim.liquid_totals().bridges_pw, 0u) << "a wall bridge at the pair's rupture";
        expect_films(films(), want.rupture1, "rupture");
      }
    } else if (stage == 2 && vb > 0) {
      stage = 3;
      // the walls gave back what they took: the films before the second touch are the
      // films after the rupture
      ASSERT_FALSE(wall_bridges_before) << "a wall bridge at the second touch";
      expect_films(before, want.rupture1, "before the second touch");
      EXPECT_NEAR(vb, want.v2, tol) << "second bridge";
      expect_films(films(), want.touch2, "second touch");
    }
    last_v = vb;
  }
  ASSERT_EQ(stage, 3) << "the pair did not touch, rupture and touch again";
  EXPECT_EQ(sim.bridges_formed() - sim.liquid_totals().bridges_pw - sim.liquid_totals().bridges_pp,
            sim.bridges_ruptured());
}

TEST(WetKernel, RuptureRulesHandComputedBookkeepingApproachRuptureReversal) {
  const double d1 = 3e-3, d2 = 2e-3;
  const double l1 = wbwet::film(0.01, d1), l2 = wbwet::film(0.01, d2);
  const double w1 = d1 * d1 * d1 / (d1 * d1 * d1 + d2 * d2 * d2);  // R1^3 / (R1^3 + R2^3)
  {
    // equal split, share 0.1: each gives 0.1 L0; split_rule returns halves
    Stages w;
    w.v1 = 0.1 * l1 + 0.1 * l2;
    w.touch1 = {l1 - 0.1 * l1, l2 - 0.1 * l2};
    w.rupture1 = {w.touch1.a + 0.5 * w.v1, w.touch1.b + 0.5 * w.v1};
    w.v2 = w.v1;  // 0.1 L0 each, both films hold it
    w.touch2 = {w.rupture1.a - 0.1 * l1, w.rupture1.b - 0.1 * l2};
    run_bookkeeping_sequence({{"split", "equal"}}, w, "equal + split_rule (the default)");
    run_bookkeeping_sequence({{"split", "equal"}, {"on_rupture", "halves"}}, w, "equal + halves");
  }
  {
    // r3_weighted, share 0.9: the bridge takes 0.9 (L1 + L2), R^3 : R^3 from the two
    const double share = 0.9, v = share * (l1 + l2), ca = v * w1, cb = v - ca;
    Stages w;
    w.v1 = v;
    w.touch1 = {l1 - ca, l2 - cb};
    // split_rule: back in proportion R^3, i.e. what each gave
    w.rupture1 = {w.touch1.a + v * w1, w.touch1.b + v * (1 - w1)};
    w.v2 = v;
    w.touch2 = w.touch1;
    run_bookkeeping_sequence({{"split", "r3_weighted"}, {"share", share}}, w, "r3_weighted + split_rule");
    // halves: V/2 back to each, so liquid migrates from the large particle to the small
    // one; at the second touch the large film (l1 - ca + V/2 < ca) is short, and the
    // bridge is scaled down to what it holds, proportions kept (scale = film / ca)
    Stages h;
    h.v1 = v;
    h.touch1 = {l1 - ca, l2 - cb};
    h.rupture1 = {h.touch1.a + 0.5 * v, h.touch1.b + 0.5 * v};
    ASSERT_LT(h.rupture1.a, ca) << "the test wants the short-film branch at the second touch";
    const double scale = h.rupture1.a / ca;
    h.v2 = scale * ca + scale * cb;
    h.touch2 = {0.0, h.rupture1.b - scale * cb};
    run_bookkeeping_sequence({{"split", "r3_weighted"}, {"share", share}, {"on_rupture", "halves"}}, h,
                             "r3_weighted + halves");
  }
  {
    // fixed: half of bridge_volume from each film, halves back under both rules
    const double vb = 0.05 * (l1 + l2);
    Stages w;
    w.v1 = vb;
    w.touch1 = {l1 - 0.5 * vb, l2 - 0.5 * vb};
    w.rupture1 = {l1, l2};
    w.v2 = vb;
    w.touch2 = w.touch1;
    run_bookkeeping_sequence({{"split", "fixed"}, {"bridge_volume", vb}, {"on_rupture", "halves"}}, w,
                             "fixed + halves");
  }
}

// A wall bridge gives all of its liquid back to the particle under halves too (walls are
// dry): a particle dropped onto the floor, bouncing off it, has its whole film again.
TEST(WetKernel, HalvesReturnsAWallBridgeToTheParticle) {
  json s = wbwet::list_scene(json::array({{0, 0, 0.5 * kD + 1e-4}}), json::array({{0, 0, -0.5}}), 1e-6, 1.0);
  s["effects"]["cohesion"] = wbwet::cohesion(0.02, 0, {{"split", "r3_weighted"}, {"on_rupture", "halves"}});
  const wetbed::Scene scene = wbwet::resolve(s);
  wetbed::Simulation sim(scene, nullptr, threads(1));
  const double l0 = wbwet::film(0.02);
  bool formed = false, ruptured = false;
  for (int k = 0; k < 20000 && !ruptured; ++k) {
    sim.step();
    const auto t = sim.liquid_totals();
    if (t.bridges_pw > 0) {
      formed = true;
      EXPECT_NEAR(t.bridges, 0.1 * l0, 1e-15 * l0);
      EXPECT_NEAR(sim.particles().liquid[0], 0.9 * l0, 1e-15 * l0);
    } else if (formed) {
      ruptured = true;
    }
  }
  ASSERT_TRUE(ruptured);
  EXPECT_NEAR(sim.particles().liquid[0], l0, 1e-15 * l0);
}

std::string issues_of(const json &s) {
  try {
    wbwet::resolve(s);
  } catch (const wetbed::InputError &e) {
    return e.what();
  }
  return "";
}

TEST(WetKernel, LiquidKeysValidatedWithPathValueAndAllowed) {
  json s = pair_scene(1e-4, 0);
  s["effects"]["cohesion"]["liquid"] = {{"fraction", -1},        {"split", "equl"},    {"reading", "vr3"},
                                        {"bridge_volume", 1e-9}, {"sets", {0.1, 0.2}}, {"shares", 1}};
  const std::string m = issues_of(s);
  EXPECT_NE(m.find("effects.cohesion.liquid.fraction"), std::string::npos) << m;
  EXPECT_NE(m.find("effects.cohesion.liquid.split"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'equal'"), std::string::npos) << m;
  EXPECT_NE(m.find("volume_fraction, v_over_r3"), std::string::npos) << m;
  EXPECT_NE(m.find("effects.cohesion.liquid.bridge_volume"), std::string::npos) << m;
  EXPECT_NE(m.find("one liquid content per particle set"), std::string::npos) << m;
  EXPECT_NE(m.find("shares"), std::string::npos) << m;
  json no_liquid = pair_scene(1e-4, 0);
  no_liquid["effects"]["cohesion"].erase("liquid");
  EXPECT_NE(issues_of(no_liquid).find("effects.cohesion.liquid"), std::string::npos);
  json fixed = pair_scene(1e-4, 0);
  fixed["effects"]["cohesion"]["liquid"] = {{"fraction", 0.01}, {"split", "fixed"}};
  EXPECT_NE(issues_of(fixed).find("needs the per-bridge volume"), std::string::npos);
  json rupture = pair_scene(1e-4, 0);
  rupture["effects"]["cohesion"]["liquid"]["on_rupture"] = "halfs";
  const std::string mr = issues_of(rupture);
  EXPECT_NE(mr.find("effects.cohesion.liquid.on_rupture"), std::string::npos) << mr;
  EXPECT_NE(mr.find("'halfs'"), std::string::npos) << mr;
  EXPECT_NE(mr.find("did you mean 'halves'"), std::string::npos) << mr;
  EXPECT_NE(mr.find("split_rule, halves"), std::string::npos) << mr;
  rupture["effects"]["cohesion"]["liquid"]["on_rupture"] = 2;
  EXPECT_NE(issues_of(rupture).find("effects.cohesion.liquid.on_rupture"), std::string::npos);
  // the resolved scene records the rule, the default included
  rupture["effects"]["cohesion"]["liquid"]["on_rupture"] = "halves";
  EXPECT_EQ(wbwet::resolve(rupture).resolved.at("effects").at("cohesion").at("liquid").at("on_rupture"),
            "halves");
  EXPECT_EQ(
      wbwet::resolve(pair_scene(1e-4, 0)).resolved.at("effects").at("cohesion").at("liquid").at("on_rupture"),
      "split_rule");
}

TEST(WetKernel, VOverR3ReadingDiffersByFourPiOverThree) {
  json s = pair_scene(1e-3, 0);
  s["effects"]["cohesion"]["liquid"]["reading"] = "v_over_r3";
  const wetbed::Scene sim_scene = wbwet::resolve(s);
  wetbed::Simulation sim(sim_scene, nullptr, threads(1));
  const double r = 0.5 * kD;
  EXPECT_NEAR(sim.liquid_totals().initial, 2 * 0.01 * r * r * r, 1e-25);
  EXPECT_NEAR(sim.liquid_totals().initial * 4 * std::numbers::pi / 3, 2 * wbwet::film(0.01), 1e-22);
}

}  // namespace

// The free-film columns a cohesion law gets (WB_FIELD_LIQUID): every pair's films, or,
// where the law declares WB_FIELD_LIQUID_UNBRIDGED, the films of the pairs without a
// bridge and 0 for the others (tests/wet/plugins/film_probe.cpp stops the run with what
// it saw). Particles 0-1 touch (a bridge forms at the first step), 1-2 sit 4 um apart
// inside their films (h = L / (4 pi R^2) = 5 um each).
TEST(WetKernel, FreeFilmColumnsForEveryPairOrOnlyThePairsWithoutABridge) {
  for (const bool unbridged : {false, true}) {
    SCOPED_TRACE(unbridged ? "film_probe_unbridged" : "film_probe_every_pair");
    const double r = 0.5 * kD;
    json s = wbwet::list_scene(json::array({{-2 * r + 1e-7, 0, 0.01}, {0, 0, 0.01}, {2 * r + 4e-6, 0, 0.01}}),
                               json::array({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}));
    s["effects"]["cohesion"] = wbwet::cohesion(0.01, 0, json::object(),
                                               unbridged ? "film_probe_unbridged" : "film_probe_every_pair");
    const wetbed::Scene scene = wbwet::resolve(s);
    wetbed::Simulation sim(scene, nullptr, threads(1));
    std::string seen;
    for (int step = 0; step < 3 && seen.empty(); ++step) {
      try {
        sim.step();
      } catch (const std::exception &e) {
        seen = e.what();
      }
    }
    ASSERT_NE(seen.find("films seen: "), std::string::npos) << "the probe saw no bridged and unbridged pair";
    unsigned bi = 0, bj = 0, ui = 0, uj = 0;
    double bli = -1, blj = -1, uli = -1, ulj = -1;
    ASSERT_EQ(std::sscanf(seen.c_str() + seen.find("films seen: "),
                          "films seen: bridged (%u, %u) liquid_i %lg liquid_j %lg; unbridged (%u, %u) "
                          "liquid_i %lg liquid_j %lg",
                          &bi, &bj, &bli, &blj, &ui, &uj, &uli, &ulj),
              8)
        << seen;
    const auto &film = sim.particles().liquid;
    ASSERT_TRUE(bi < film.size() && bj < film.size() && ui < film.size() && uj < film.size()) << seen;
    EXPECT_GT(film[ui], 0.0);
    EXPECT_EQ(uli, film[ui]) << "a pair without a bridge gets its films";
    EXPECT_EQ(ulj, film[uj]);
    if (unbridged) {
      EXPECT_EQ(bli, 0.0) << "the host fills no films for a pair with a bridge";
      EXPECT_EQ(blj, 0.0);
    } else {
      EXPECT_GT(film[bi], 0.0);
      EXPECT_EQ(bli, film[bi]) << "a law without WB_FIELD_LIQUID_UNBRIDGED sees every pair's films";
      EXPECT_EQ(blj, film[bj]);
    }
  }
}
