// Kernel: outlet walls remove the particles whose centre crosses them, and the run
// counts them (summary.json particles_removed), through the real CLI.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <string>

using nlohmann::json;

namespace {

// 12 particles, no gravity, floor = outlet, lid = contact wall. Ids 0-3 fly down at
// 1 m/s from z = 5 mm (out after 5 ms); ids 4-5 are a touching pair falling together at
// 0.5 m/s from z = 8 mm (out after 16 ms, with live contact history when the first goes);
// ids 6-11 rise at 0.5 m/s and bounce off the lid (at 17 ms). Run 30 ms.
json outlet_scene() {
  json pos = json::array(), vel = json::array();
  for (int k = 0; k < 4; ++k) {
    pos.push_back({-0.006 + 0.004 * k, 0.0, 0.005});
    vel.push_back({0, 0, -1.0});
  }
  pos.push_back({0.0, 0.005, 0.008});
  pos.push_back({0.0, 0.005, 0.008 + 2.999e-3});
  vel.push_back({0, 0, -0.5});
  vel.push_back({0.01, 0, -0.5});
  for (int k = 0; k < 6; ++k) {
    pos.push_back({-0.008 + 0.0032 * k, -0.005, 0.010});
    vel.push_back({0, 0, 0.5});
  }
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {-0.01, -0.01, 0}}, {"hi", {0.01, 0.01, 0.02}}}},
      {"time", {{"dt", 2e-6}, {"end", 0.03}}},
      {"gravity", {0, 0, 0}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "list"}, {"positions", pos}, {"velocities", vel}}}},
      {"walls",
       {{{"name", "bottom"}, {"plane", "z_min"}, {"outlet", true}}, {{"name", "lid"}, {"plane", "z_max"}}}},
      {"effects",
       {{"contact",
         {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
          {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}},
        {"analysis", {{{"model", "trajectory"}, {"every", 1e-4}, {"ids", {0, 4, 5, 6, 11}}}}}}}};
}

TEST(KernelOutlet, RemovesCrossingParticlesAndCountsThem) {
  const auto dir = wbtest::fresh_dir("outlet_scene");
  std::filesystem::create_directories(dir);
  const auto scene = dir / "outlet.json";
  std::ofstream(scene) << outlet_scene().dump(2);
  const auto r = wbtest::run_scene(scene.string(), "outlet_run", {});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = wbtest::read_json(r.dir / "summary.json");
  EXPECT_EQ(s.at("particles_initial").get<int>(), 12);
  EXPECT_EQ(s.at("particles_removed").get<int>(), 6);
  EXPECT_EQ(s.at("particles").get<int>(), 6);

  const auto tr = wbtest::read_trajectory(r.dir / "trajectory.csv");
  // id 0 crosses z = 0 at t = 5 ms: its last row is before, and none after 5.1 ms
  ASSERT_TRUE(tr.count(0));
  EXPECT_LT(tr.at(0).back().t, 5.0e-3 + 1e-4);
  EXPECT_GT(tr.at(0).back().t, 5.0e-3 - 2e-4);
  EXPECT_GT(tr.at(0).back().z, -1e-4);
  // the touching pair: the lower (id 4) crosses at 16 ms, the upper ~6 ms later; the
  // 1 um initial overlap pushes id 4 down a little faster, and the last sample before the
  // crossing is up to one sampling interval (1e-4 s) early: 0.0158 s is inside
  ASSERT_TRUE(tr.count(4) && tr.count(5));
  EXPECT_NEAR(tr.at(4).back().t, 0.016, 2.5e-4);
  EXPECT_GT(tr.at(5).back().t, tr.at(4).back().t + 1e-3);
  EXPECT_LT(tr.at(5).back().t, 0.029);
  // the drifting ones stay to the end, having bounced off the lid
  for (int id : {6, 11}) {
    ASSERT_TRUE(tr.count(static_cast<std::uint64_t>(id)));
    const auto &v = tr.at(static_cast<std::uint64_t>(id));
    EXPECT_NEAR(v.back().t, 0.03, 1e-9);
    EXPECT_LT(v.back().vz, 0.0) << "id " << id << " should have bounced off the lid";
    EXPECT_GT(v.back().z, 0.0);
  }
}

}  // namespace

// Every particle leaving is a removal like any other (the run goes on with none left).
TEST(KernelOutlet, AllParticlesLeave) {
  json s = outlet_scene();
  s["particles"][0]["positions"] = json::array({{0.0, 0.0, 0.003}, {0.004, 0.0, 0.003}});
  s["particles"][0]["velocities"] = json::array({{0, 0, -1.0}, {0, 0, -1.0}});
  s["effects"]["analysis"] = json::array();
  const auto dir = wbtest::fresh_dir("outlet_all_scene");
  std::filesystem::create_directories(dir);
  const auto scene = dir / "outlet_all.json";
  std::ofstream(scene) << s.dump(2);
  const auto r = wbtest::run_scene(scene.string(), "outlet_all_run", {});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto sum = wbtest::read_json(r.dir / "summary.json");
  EXPECT_EQ(sum.at("particles_removed").get<int>(), 2);
  EXPECT_EQ(sum.at("particles").get<int>(), 0);
}
