// Failure exits of `wetbed run` (errors.hpp): 3 when the run turns non-finite (naming
// stage, model, particles and step; failure.json, no summary.json), 2 for an invalid
// scene (every issue listed), and a refusal to write over an earlier run.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path write_scene(const std::string &tag, const json &j) {
  const auto dir = wbtest::fresh_dir(tag);
  fs::create_directories(dir);
  const auto path = dir / "scene.json";
  std::ofstream(path) << j.dump(2);
  return path;
}

// Two glass spheres overlapping by 0.1 mm at t = 0 (in contact from the first force
// evaluation), pushed apart by nan_after's spring, which turns NaN at call `after`.
json nan_scene(int after) {
  return {{"schema_version", 1},
          {"plugins", {{"search_paths", {WB_STABILITY_PLUGIN_DIR}}}},
          {"domain", {{"lo", {-0.01, -0.01, -0.01}}, {"hi", {0.01, 0.01, 0.01}}}},
          {"time", {{"dt", 1e-6}, {"end", 1e-3}}},
          {"gravity", {0, 0, 0}},
          {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
          {"particles", {{{"material", "glass"}, {"insert", "list"},
                          {"positions", {{-1.45e-3, 0, 0}, {1.45e-3, 0, 0}}}}}},
          {"effects", {{"contact", {{"normal", {{"model", "nan_after"}, {"k", 1000}, {"after", after}}}}},
                       {"analysis", {{{"model", "trajectory"}, {"every", 1e-5}, {"ids", {0, 1}}}}}}}};
}

TEST(FailureExits, NonFiniteForceExitsThreeNamingStageModelParticlesAndStep) {
  constexpr int kAfter = 25;
  const auto r = wbtest::run_scene(write_scene("nan_scene", nan_scene(kAfter)).string(), "nan_run", {});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("contact.normal"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nan_after"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle id 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle id 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("step " + std::to_string(kAfter) + " "), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(r.dir / "failure.json"));
  EXPECT_FALSE(fs::exists(r.dir / "summary.json")) << "a failed run must not look complete";
  const auto f = wbtest::read_json(r.dir / "failure.json");
  EXPECT_EQ(f.at("status"), "failed");
  EXPECT_NE(f.at("error").get<std::string>().find("contact.normal"), std::string::npos);
  // the trajectory written before the failure is published, and holds no NaN
  ASSERT_TRUE(fs::exists(r.dir / "trajectory.csv"));
  const auto tr = wbtest::read_trajectory(r.dir / "trajectory.csv");
  for (const auto &[id, v] : tr)
    for (const auto &q : v) {
      ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.vx)) << "id " << id << " t " << q.t;
      ASSERT_LT(q.t, kAfter * 1e-6) << "a row after the failure";
    }
}

// Without the poison the same scene completes: the exit 3 above is the NaN's doing.
TEST(FailureExits, SameSceneWithoutNaNCompletes) {
  const auto r = wbtest::run_scene(write_scene("nan_scene_ok", nan_scene(1000000)).string(), "nan_ok", {});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(r.dir / "summary.json"));
  EXPECT_FALSE(fs::exists(r.dir / "failure.json"));
}

TEST(FailureExits, InvalidSceneExitsTwoListingEveryIssue) {
  json j = nan_scene(10);
  j["time"]["dt"] = -1e-6;                        // must be > 0
  j["neighbour"] = {{"skn", 1e-4}};              // unknown key, did you mean skin
  j["particles"][0]["material"] = "glas";        // unknown material, did you mean glass
  j["effects"]["contact"]["normal"]["kk"] = 10;  // unknown model parameter
  const auto r = wbtest::run_scene(write_scene("invalid_scene", j).string(), "invalid_run", {});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("4 problems"), std::string::npos) << r.output;
  for (const char *path : {"time.dt", "neighbour.skn", "particles[0].material", "effects.contact.normal.kk"})
    EXPECT_NE(r.output.find(path), std::string::npos) << "missing issue " << path << ":\n" << r.output;
  EXPECT_NE(r.output.find("skin"), std::string::npos) << "no suggestion";
  EXPECT_NE(r.output.find("glass"), std::string::npos) << "no suggestion";
  EXPECT_FALSE(fs::exists(r.dir / "summary.json"));
  // --set errors are listed with the rest
  const auto r2 = wbtest::run_scene("configs/verify/normal_collision.json", "invalid_set",
                                    {"time.dt=-1", "effects.contact.normal.restitution=2"});
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("time.dt"), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("effects.contact.normal.restitution"), std::string::npos) << r2.output;
}

TEST(FailureExits, EarlierRunIsNotOverwrittenWithoutOverwrite) {
  const auto first = wbtest::run_scene("configs/verify/wall_collision.json", "rerun", {"time.end=2e-4"});
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string summary = wbtest::read_text(first.dir / "summary.json");
  const std::string traj = wbtest::read_text(first.dir / "trajectory.csv");
  const auto stamp = fs::last_write_time(first.dir / "summary.json");
  // same folder again, a different run, no --overwrite
  const auto again = wbtest::run_wetbed({"run", std::string(WETBED_SOURCE_DIR) + "/configs/verify/wall_collision.json",
                                         "--out", first.dir.string(), "--quiet", "--set", "time.end=3e-4"});
  EXPECT_NE(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << "should say how to proceed:\n" << again.output;
  EXPECT_EQ(wbtest::read_text(first.dir / "summary.json"), summary);
  EXPECT_EQ(wbtest::read_text(first.dir / "trajectory.csv"), traj);
  EXPECT_EQ(fs::last_write_time(first.dir / "summary.json"), stamp);
  EXPECT_FALSE(fs::exists(first.dir / "failure.json"));
  // with --overwrite it runs
  const auto forced = wbtest::run_wetbed({"run", std::string(WETBED_SOURCE_DIR) + "/configs/verify/wall_collision.json",
                                          "--out", first.dir.string(), "--quiet", "--overwrite", "--set", "time.end=3e-4"});
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(wbtest::read_text(first.dir / "trajectory.csv"), traj);
}

}  // namespace
