// Failure exits of `wetbed run` (errors.hpp): 3 when the run turns non-finite (naming
// stage, model, particles and step; failure.json, no summary.json), 2 for an invalid
// scene (every issue listed: too many particles for the region, a model no library
// provides, a time step over the models' limit), 4 for an output folder that cannot be
// written or fills up, and a refusal to write over an earlier run. None of them leaves a
// summary.json (the mark of a complete run) or a temporary file behind.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Two glass spheres overlapping by 0.1 mm at t = 0 (in contact from the first force
// evaluation), pushed apart by nan_after's spring, which turns NaN at call `after`.
json nan_scene(int after) {
  return {{"schema_version", 1},
          {"plugins", {{"search_paths", {WB_STABILITY_PLUGIN_DIR}}}},
          {"domain", {{"lo", {-0.01, -0.01, -0.01}}, {"hi", {0.01, 0.01, 0.01}}}},
          {"time", {{"dt", 1e-6}, {"end", 1e-3}}},
          {"gravity", {0, 0, 0}},
          {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
          {"particles",
           {{{"material", "glass"}, {"insert", "list"}, {"positions", {{-1.45e-3, 0, 0}, {1.45e-3, 0, 0}}}}}},
          {"effects",
           {{"contact", {{"normal", {{"model", "nan_after"}, {"k", 1000}, {"after", after}}}}},
            {"analysis", {{{"model", "trajectory"}, {"every", 1e-5}, {"ids", {0, 1}}}}}}}};
}

TEST(FailureExits, NonFiniteForceExitsThreeNamingStageModelParticlesAndStep) {
  constexpr int kAfter = 25;
  const auto r = wbtest::run_scene(wbtest::write_scene("nan_scene", nan_scene(kAfter)).string(), "nan_run",
                                   {}, {"--allow-scene-plugins"});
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
  const auto r = wbtest::run_scene(wbtest::write_scene("nan_scene_ok", nan_scene(1000000)).string(), "nan_ok",
                                   {}, {"--allow-scene-plugins"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(r.dir / "summary.json"));
  EXPECT_FALSE(fs::exists(r.dir / "failure.json"));
}

TEST(FailureExits, InvalidSceneExitsTwoListingEveryIssue) {
  json j = nan_scene(10);
  j["time"]["dt"] = -1e-6;                       // must be > 0
  j["neighbour"] = {{"skn", 1e-4}};              // unknown key, did you mean skin
  j["particles"][0]["material"] = "glas";        // unknown material, did you mean glass
  j["effects"]["contact"]["normal"]["kk"] = 10;  // unknown model parameter
  const auto r = wbtest::run_scene(wbtest::write_scene("invalid_scene", j).string(), "invalid_run", {},
                                   {"--allow-scene-plugins"});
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
  const auto again =
      wbtest::run_wetbed({"run", std::string(WETBED_SOURCE_DIR) + "/configs/verify/wall_collision.json",
                          "--out", first.dir.string(), "--quiet", "--set", "time.end=3e-4"});
  EXPECT_NE(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << "should say how to proceed:\n"
                                                                 << again.output;
  EXPECT_EQ(wbtest::read_text(first.dir / "summary.json"), summary);
  EXPECT_EQ(wbtest::read_text(first.dir / "trajectory.csv"), traj);
  EXPECT_EQ(fs::last_write_time(first.dir / "summary.json"), stamp);
  EXPECT_FALSE(fs::exists(first.dir / "failure.json"));
  // with --overwrite it runs
  const auto forced =
      wbtest::run_wetbed({"run", std::string(WETBED_SOURCE_DIR) + "/configs/verify/wall_collision.json",
                          "--out", first.dir.string(), "--quiet", "--overwrite", "--set", "time.end=3e-4"});
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(wbtest::read_text(first.dir / "trajectory.csv"), traj);
}

// No "NAME.tmp.PID" left anywhere below `dir` (a failed atomic write cleans up).
void expect_no_temp_files(const fs::path &dir) {
  if (!fs::exists(dir)) return;
  for (const auto &e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

std::vector<std::string> run_args(const std::string &scene, const fs::path &out,
                                  const std::vector<std::string> &sets) {
  std::vector<std::string> a{"run", std::string(WETBED_SOURCE_DIR) + "/" + scene, "--out", out.string(),
                             "--quiet"};
  for (const auto &s : sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

// A disk that fills up during the run (the ENOSPC path, injected after 20 kB of output
// so that resolved.json is written and the trajectory's CSV is not): exit 4 naming the
// file and the cause, no summary.json, no temporary file.
TEST(FailureExits, FullDiskDuringTheRunExitsFourNamingTheFile) {
  const auto dir = wbtest::fresh_dir("full_disk");
  const auto r = wbtest::run_wetbed(
      run_args("configs/verify/normal_collision.json", dir, {"effects.analysis[0].every=1e-6"}),
      "WETBED_FAULT_NOSPACE_AFTER=20000");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("disk or quota is full"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trajectory.csv"), std::string::npos) << "should name the file:\n" << r.output;
  EXPECT_TRUE(fs::exists(dir / "resolved.json"));
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "a failed run must not look complete";
  expect_no_temp_files(dir);
}

// A real operating-system limit: `ulimit -f` (file size, in 1 KiB blocks). The write
// fails with EFBIG (wetbed ignores SIGXFSZ, which would otherwise kill it half-way).
TEST(FailureExits, FileSizeLimitExitsFourInsteadOfDyingOnASignal) {
  const auto dir = wbtest::fresh_dir("fsize");
  const auto r = wbtest::run_wetbed(
      run_args("configs/verify/normal_collision.json", dir, {"effects.analysis[0].every=1e-6"}),
      "ulimit -f 16;");
  EXPECT_EQ(r.exit_code, 4) << "killed by a signal? " << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  expect_no_temp_files(dir);
}

// Folders that cannot hold a run (root passes permission checks, so: a folder below a
// regular file, and a folder of /proc): exit 4 before any simulation, naming the folder.
TEST(FailureExits, UnwritableOutputFolderExitsFourBeforeRunning) {
  const auto base = wbtest::fresh_dir("unwritable");
  fs::create_directories(base);
  std::ofstream(base / "file") << "x";
  for (const fs::path &out : {base / "file" / "run", fs::path("/proc/self/wetbed-run")}) {
    const auto r = wbtest::run_wetbed(run_args("configs/verify/normal_collision.json", out, {}));
    EXPECT_EQ(r.exit_code, 4) << out << ": " << r.output;
    EXPECT_NE(r.output.find(out.string()), std::string::npos) << "should name the folder:\n" << r.output;
  }
  const auto r = wbtest::run_wetbed(run_args("configs/verify/normal_collision.json", "/proc/self", {}));
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("not writable"), std::string::npos) << r.output;
}

// A model whose library is missing (plugin folder misspelt) or broken (not a shared
// library): exit 2 naming the model, the folders searched and why each library failed.
TEST(FailureExits, MissingOrBrokenPluginLibraryExitsTwoSayingWhy) {
  json j = nan_scene(10);
  const auto dir = wbtest::fresh_dir("missing_plugin");
  fs::create_directories(dir / "broken");
  std::ofstream(dir / "broken" / "libwetbed_acme.so") << "not an ELF file";
  j["plugins"]["search_paths"] = {(dir / "no_such_folder").string(), (dir / "broken").string()};
  j["effects"]["contact"]["normal"] = {{"model", "acme_linear_elastic"}, {"k", 1000}};
  const auto r = wbtest::run_scene(wbtest::write_scene("missing_plugin_scene", j).string(),
                                   "missing_plugin_run", {}, {"--allow-scene-plugins"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char *what : {"effects.contact.normal.model", "acme_linear_elastic", "no_such_folder",
                           "folder not found", "libwetbed_acme.so"})
    EXPECT_NE(r.output.find(what), std::string::npos) << "missing '" << what << "':\n" << r.output;
  EXPECT_FALSE(fs::exists(r.dir)) << "an invalid scene creates no output folder";
}

// More particles than their region holds (random pack and lattice): exit 2 naming the
// count, before any output folder exists.
TEST(FailureExits, MoreParticlesThanTheRegionHoldsExitsTwo) {
  json j = nan_scene(10);
  j["particles"] = {{{"material", "glass"}, {"insert", "random_pack"}, {"count", 5000}},
                    {{"material", "glass"}, {"insert", "lattice"}, {"count", 400}, {"spacing", 3.1e-3}}};
  const auto r = wbtest::run_scene(wbtest::write_scene("too_many_scene", j).string(), "too_many_run", {},
                                   {"--allow-scene-plugins"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("particles[0].count"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("do not fit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particles[1].count"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lattice sites"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(r.dir));
}

// The two-sphere collision's step limit: t_c / 20 with t_c = pi / (w0 sqrt(1 - zeta^2)),
// w0 = sqrt(k / m_eff), from the scene's k = 1000 N/m, e = 0.5 and 3 mm glass.
double collision_step_limit() {
  const double pi = 3.14159265358979323846, m = 2505 * pi / 6 * 27e-9, m_eff = m / 2;
  const double le = std::log(0.5), zeta = -le / std::sqrt(pi * pi + le * le);
  return pi / (std::sqrt(1000 / m_eff) * std::sqrt(1 - zeta * zeta)) / 20;
}

// dt 5x over the contact law's limit: exit 2 before the first step, naming dt, the
// limit, the model and the way out; a run refused at start-up creates no folder.
TEST(FailureExits, TimeStepOverTheContactLimitIsAnError) {
  const double lim = collision_step_limit();
  const auto r = wbtest::run_scene("configs/verify/normal_collision.json", "dt_over",
                                   {"time.dt=" + wbtest::num(5 * lim)});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char *what : {"time.dt", "exceeds the step limit", "contact.normal", "linear_spring_dashpot@",
                           "time.allow_unstable"})
    EXPECT_NE(r.output.find(what), std::string::npos) << "missing '" << what << "':\n" << r.output;
  EXPECT_NE(r.output.find("by 5x"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(r.dir)) << "a run refused at start-up created its folder";
}

// Allowed explicitly, the same kind of step runs (1.4x over: still stable for Verlet),
// and summary.json records the limit and the excess; within the limit it says so.
TEST(FailureExits, TimeStepOverTheLimitRunsWhenAllowedAndIsReported) {
  const double lim = collision_step_limit();
  const auto r = wbtest::run_scene("configs/verify/normal_collision.json", "dt_allowed",
                                   {"time.dt=" + wbtest::num(1.4 * lim), "time.allow_unstable=true"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ts = wbtest::read_json(r.dir / "summary.json").at("time_step");
  EXPECT_NEAR(ts.at("dt_limit").get<double>(), lim, 1e-9 * lim);
  EXPECT_NEAR(ts.at("dt_over_limit").get<double>(), 1.4, 1e-9);
  EXPECT_EQ(ts.at("within_limit"), false);
  EXPECT_EQ(ts.at("allow_unstable"), true);
  EXPECT_EQ(ts.at("limited_by").get<std::string>().rfind("contact.normal linear_spring_dashpot@", 0), 0u);
  EXPECT_NE(wbtest::read_text(r.dir / "wetbed.log").find("running anyway"), std::string::npos);
  const auto ok = wbtest::run_scene("configs/verify/normal_collision.json", "dt_ok", {});
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(wbtest::read_json(ok.dir / "summary.json").at("time_step").at("within_limit"), true);
}

}  // namespace
