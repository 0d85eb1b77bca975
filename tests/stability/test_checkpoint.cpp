// Checkpoint and restart (checkpoint.hpp, `wetbed run --resume`): a run interrupted —
// by a kill in the middle of a checkpoint write, or a real SIGKILL at a random moment —
// and resumed ends bitwise identical to the same run never interrupted (every CSV row,
// every VTK snapshot, summary.json's observables); a corrupt newest checkpoint falls back
// to an older one and says so; a resume whose models differ is refused with the list.
#include "run_helpers.hpp"

#include <wetbed/kernel/checkpoint.hpp>

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

using nlohmann::json;
namespace fs = std::filesystem;
namespace ckpt = wetbed::ckpt;

namespace {

// 400 glass beads poured into a box: collisions, friction history, wall contacts,
// neighbour rebuilds and re-sorts all happen between the checkpoints (every 0.01 s).
json bed() {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.02, 0.02, 0.04}}}},
          {"time", {{"dt", 5e-6}, {"end", 0.06}}},
          {"neighbour", {{"sort_every", 400}}},
          {"materials", {{"glass", {{"density", 2500}, {"diameter", 2e-3}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "random_pack"},
             {"count", 400},
             {"seed", 3},
             {"velocity", {0.1, 0, -0.3}}}}},
          {"walls", "box"},
          {"checkpoint", {{"every", 0.01}, {"keep", 2}}},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 4000}, {"restitution", 0.6}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 1143}, {"friction", 0.4}}}}},
            {"analysis",
             {{{"model", "trajectory"}, {"every", 1e-3}, {"ids", {0, 7, 99}}},
              {{"model", "energy"}, {"every", 5e-4}},
              {{"model", "vtk"}, {"every", 0.015}}}}}}};
}

// The scenes under test by name: "bed" (dry, above), "fluid", "wet" and "fluid_wet" (below).
json scene_of(const std::string &name);

const fs::path &scene_file(const std::string &name = "bed") {
  static std::map<std::string, fs::path> files;
  auto it = files.find(name);
  if (it == files.end()) {
    const auto dir = wbtest::fresh_dir("ckpt_scene_" + name);
    fs::create_directories(dir);
    std::ofstream(dir / (name + ".json")) << scene_of(name).dump(2);
    it = files.emplace(name, dir / (name + ".json")).first;
  }
  return it->second;
}

std::vector<std::string> run_args(const fs::path &out, const std::string &name = "bed") {
  return {"run", scene_file(name).string(), "--out", out.string(), "--quiet", "--threads", "2"};
}

wbtest::CommandResult with_env(const std::string &var, const std::string &value,
                               const std::vector<std::string> &args) {
  return wbtest::run_wetbed(args, var + "=" + value);
}

wbtest::CommandResult resume(const fs::path &out, const std::vector<std::string> &extra = {}) {
  std::vector<std::string> a{"run", "--resume", out.string(), "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  return wbtest::run_wetbed(a);
}

// The outputs that must agree bit for bit: every file but the log, the timings and the
// checkpoints themselves; summary.json by its observables, steps and particle counts.
void expect_same_outputs(const fs::path &a, const fs::path &b) {
  std::vector<std::string> files;
  for (const auto &e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), a).string();
    if (rel == "wetbed.log" || rel == "summary.json" || rel.rfind("timing", 0) == 0 ||
        rel.rfind("checkpoints", 0) == 0)
      continue;
    files.push_back(rel);
  }
  ASSERT_GE(files.size(), 5u) << "resolved, trajectory, energy, vtk snapshots and collection";
  for (const auto &rel : files) {
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_TRUE(wbtest::read_text(a / rel) == wbtest::read_text(b / rel)) << rel << " differs";
  }
  for (const auto &e : fs::recursive_directory_iterator(b)) {
    const std::string n = e.path().filename().string();
    EXPECT_EQ(n.find(".partial"), std::string::npos) << e.path();
  }
  const json sa = wbtest::read_json(a / "summary.json"), sb = wbtest::read_json(b / "summary.json");
  for (const char *k : {"observables", "steps", "simulated_time", "particles", "particles_initial",
                        "particles_removed", "neighbour_builds", "neighbour_pairs"})
    EXPECT_EQ(sa.at(k), sb.at(k)) << k;
  // the gas counters and guard sums, the liquid budget and bridge counters
  for (const char *k : {"fluid", "liquid"}) {
    ASSERT_EQ(sa.contains(k), sb.contains(k)) << k;
    if (sa.contains(k)) {
      EXPECT_EQ(sa.at(k), sb.at(k)) << k;
    }
  }
}

const fs::path &reference(const std::string &name = "bed") {
  static std::map<std::string, fs::path> dirs;
  auto it = dirs.find(name);
  if (it == dirs.end()) {
    const auto d = wbtest::fresh_dir("ckpt_reference_" + name);
    const auto r = wbtest::run_wetbed(run_args(d, name));
    if (r.exit_code != 0) throw std::runtime_error("reference run failed:\n" + r.output);
    it = dirs.emplace(name, d).first;
  }
  return it->second;
}

std::vector<fs::path> checkpoints(const fs::path &out) {
  std::vector<fs::path> v;
  if (fs::exists(out / "checkpoints"))
    for (const auto &e : fs::directory_iterator(out / "checkpoints")) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

TEST(Checkpoint, FileFormatRoundTripsAndRefusesDamage) {
  ckpt::Sections s;
  s.add("meta", "{\"a\":1}");
  s.add("blob", std::string("\0\1\2\3", 4));
  const std::string bytes = ckpt::encode(s);
  const ckpt::Sections back = ckpt::decode(bytes);
  ASSERT_EQ(back.items, s.items);
  EXPECT_THROW((void)ckpt::decode(bytes.substr(0, bytes.size() / 2)), ckpt::CheckpointError);
  std::string flipped = bytes;
  flipped[20] = static_cast<char>(flipped[20] ^ 0x10);
  try {
    (void)ckpt::decode(flipped);
    ADD_FAILURE() << "a flipped bit passed";
  } catch (const ckpt::CheckpointError &e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  // CRC-64/XZ check value
  EXPECT_EQ(ckpt::crc64("123456789", 9), 0x995DC9BBDF1939FAULL);
}

// The run killed half-way through its third checkpoint write (the temp file holds half
// the bytes): the resume uses the second, ignores the torn file, and ends identical.
TEST(Checkpoint, KilledDuringACheckpointWriteResumesBitwiseIdentical) {
  const auto dir = wbtest::fresh_dir("ckpt_killed");
  const auto r = with_env("WETBED_FAULT_CHECKPOINT_KILL", "3", run_args(dir));
  ASSERT_EQ(r.exit_code, 137) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const auto files = checkpoints(dir);
  ASSERT_EQ(files.size(), 3u) << "two checkpoints and the torn temp file";
  EXPECT_NE(files.back().string().find(".tmp."), std::string::npos);
  const auto again = resume(dir);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  expect_same_outputs(reference(), dir);
  EXPECT_NE(
      wbtest::read_json(dir / "summary.json").at("resumed_from").get<std::string>().find("ckpt_000000004000"),
      std::string::npos);
  // a complete run has nothing to resume
  const auto done = resume(dir);
  EXPECT_EQ(done.exit_code, 4) << done.output;
  EXPECT_NE(done.output.find("complete"), std::string::npos) << done.output;
}

// The newest checkpoint is damaged (one flipped byte): the resume says so, falls back
// to the older one (and so rewinds the CSV files further), and still ends identical.
TEST(Checkpoint, CorruptNewestCheckpointFallsBackToAnOlderOne) {
  const auto dir = wbtest::fresh_dir("ckpt_corrupt");
  const auto r = with_env("WETBED_FAULT_CHECKPOINT_KILL", "4", run_args(dir));
  ASSERT_EQ(r.exit_code, 137) << r.output;
  auto files = checkpoints(dir);
  ASSERT_EQ(files.size(), 3u);  // keep = 2, and the torn one
  const fs::path newest = files[1];
  {
    std::fstream f(newest, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(newest) / 2));
    f.put('\x5a');
  }
  const auto again = resume(dir);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("skipping checkpoint " + newest.string()), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("checksum mismatch"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("falling back"), std::string::npos) << again.output;
  expect_same_outputs(reference(), dir);
}

// A real SIGKILL at an arbitrary moment after the first checkpoint exists.
TEST(Checkpoint, RealKillAtARandomMomentResumesBitwiseIdentical) {
  const auto dir = wbtest::fresh_dir("ckpt_sigkill");
  const auto args = run_args(dir);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::vector<char *> argv{const_cast<char *>(WETBED_EXE)};
    for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(WETBED_EXE, argv.data());
    std::_Exit(127);
  }
  // wait for the second checkpoint to appear, then kill without warning
  const auto t0 = std::chrono::steady_clock::now();
  bool killed = false;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) break;  // finished before the kill
    if (fs::exists(dir / "checkpoints" / ckpt::file_name(4000))) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      killed = WIFSIGNALED(st);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(killed) << "the run ended before it could be killed";
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const auto again = resume(dir);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  expect_same_outputs(reference(), dir);
}

// A checkpoint written by other model versions is refused, each difference listed;
// --allow-changed-diagnostics accepts a new version of an analysis model only.
TEST(Checkpoint, ResumeWithOtherModelVersionsIsRefusedWithTheDifferences) {
  const auto dir = wbtest::fresh_dir("ckpt_versions");
  const auto r = with_env("WETBED_FAULT_CHECKPOINT_KILL", "2", run_args(dir));
  ASSERT_EQ(r.exit_code, 137) << r.output;
  const fs::path file = checkpoints(dir).front();
  const std::string original = wbtest::read_text(file);
  auto tamper = [&](const std::string &path, const std::string &label) {
    ckpt::Sections s = ckpt::decode(original);
    for (auto &[name, bytes] : s.items) {
      if (name != "meta") continue;
      json m = json::parse(bytes);
      for (auto &e : m["models"])
        if (e["path"] == path) e["model"] = label;
      bytes = m.dump();
    }
    std::ofstream(file, std::ios::binary | std::ios::trunc) << ckpt::encode(s);
  };
  tamper("effects.contact.normal", "linear_spring_dashpot@0.9.0");
  auto refused = resume(dir, {"--allow-changed-diagnostics"});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find(
                "effects.contact.normal: the checkpoint was written with linear_spring_dashpot@0.9.0, "
                "this run would load linear_spring_dashpot@"),
            std::string::npos)
      << refused.output;
  tamper("effects.analysis[1]", "energy@0.1.0");
  refused = resume(dir);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("effects.analysis[1]"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--allow-changed-diagnostics"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const auto allowed = resume(dir, {"--allow-changed-diagnostics"});
  ASSERT_EQ(allowed.exit_code, 0) << allowed.output;
  EXPECT_NE(allowed.output.find("resuming with a changed diagnostic"), std::string::npos) << allowed.output;
  expect_same_outputs(reference(), dir);
}

TEST(Checkpoint, ResumeWithoutCheckpointsOrArgumentsIsRefused) {
  const auto dir = wbtest::fresh_dir("ckpt_none");
  const auto r =
      wbtest::run_wetbed({"run", std::string(WETBED_SOURCE_DIR) + "/configs/verify/normal_collision.json",
                          "--out", dir.string(), "--quiet", "--set", "time.end=1e-4"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::remove(dir / "summary.json");
  const auto none = resume(dir);
  EXPECT_EQ(none.exit_code, 4) << none.output;
  EXPECT_NE(none.output.find("no checkpoint"), std::string::npos) << none.output;
  const auto both = wbtest::run_wetbed({"run", "scene.json", "--resume", dir.string()});
  EXPECT_EQ(both.exit_code, 2) << both.output;
  // the scene key is validated
  json j = bed();
  j["checkpoint"] = {{"every", -1}, {"keeep", 2}};
  try {
    (void)wbtest::resolve(j);
    ADD_FAILURE() << "accepted";
  } catch (const wetbed::InputError &e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].path, "checkpoint.keeep");
    EXPECT_EQ(e.issues()[1].path, "checkpoint.every");
  }
}

// ---- scenes with a gas and with liquid bridges ---------------------------------------

// 351 beads on a loose lattice in a 40 x 10 mm column; a 25 m/s jet between two 0.5 m/s
// sections lifts them. The gas steps on DEM steps 0, 4, 8, ...; a checkpoint after step
// 500 is followed by three steps (501-503) on the drag and pressure forces held from step
// 500, so those must travel. The gas diagnostics write CSV and .vtr files from the saved
// fields.
json fluid_scene() {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.0099, 0.12}}}},
          {"time", {{"dt", 2e-5}, {"end", 0.04}}},
          {"neighbour", {{"sort_every", 300}}},
          {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "lattice"},
             {"spacing", 3.05e-3},
             {"jitter", 2e-5},
             {"seed", 5},
             {"region", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.0099, 0.03}}}}}}},
          {"walls", "box"},
          {"checkpoint", {{"every", 0.01}, {"keep", 2}}},
          {"fluid",
           {{"cells", {4, 1, 12}},
            {"density", 1.2},
            {"viscosity", 1.8e-5},
            {"every", 4},
            {"void_fraction", "divided"},
            {"boundaries",
             {{"z_min", json::array({{{"x", {0, 0.015}}, {"velocity", 0.5}},
                                     {{"x", {0.015, 0.025}}, {"velocity", 25.0}},
                                     {{"x", {0.025, 0.04}}, {"velocity", 0.5}}})},
              {"z_max", "pressure_outlet"}}}}},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}},
            {"drag", {{"model", "beetstra"}}},
            {"analysis",
             {{{"model", "trajectory"}, {"every", 1e-3}, {"ids", {0, 100, 200}}},
              {{"model", "energy"}, {"every", 5e-4}},
              {{"model", "vtk"}, {"every", 0.015}},
              {{"model", "pressure_drop"}, {"every", 2e-4}},
              {{"model", "grid_vtk"}, {"every", 0.015}},
              {{"model", "forces"}, {"every", 0.005}}}}}}};
}

// effects.cohesion of a law of plugins/cohesion, water-like, with lubrication
json water(double fraction) {
  return {{"model", "rabinovich"},
          {"surface_tension", 0.0721},
          {"contact_angle_deg", 30},
          {"viscosity", 1e-3},
          {"liquid", {{"fraction", fraction}}}};
}

// 250 wet beads poured into a box: bridges form and rupture between the checkpoints; the
// films, the bridge volumes and the counters must travel.
json wet_scene() {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.02, 0.02, 0.04}}}},
          {"time", {{"dt", 2e-5}, {"end", 0.05}}},
          {"neighbour", {{"sort_every", 200}}},
          {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "random_pack"},
             {"count", 250},
             {"seed", 3},
             {"velocity", {0.1, -0.2, -0.3}}}}},
          {"walls", "box"},
          {"checkpoint", {{"every", 0.0125}, {"keep", 2}}},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}},
            {"cohesion", water(0.01)},
            {"analysis",
             {{{"model", "trajectory"}, {"every", 1e-3}, {"ids", {0, 7, 99}}},
              {{"model", "energy"}, {"every", 5e-4}},
              {{"model", "vtk"}, {"every", 0.02}},
              {{"model", "bridges"}, {"every", 5e-4}}}}}}};
}

// The spout with wet beads: both subsystems' state in one checkpoint.
json fluid_wet_scene() {
  json s = fluid_scene();
  s["effects"]["cohesion"] = water(0.001);
  s["effects"]["analysis"].push_back({{"model", "bridges"}, {"every", 5e-4}});
  return s;
}

// test_kernel_determinism's pour (seed 3, 4000 steps, energy diagnostic), with a
// checkpoint every 1000 steps
json pour() {
  json s = bed();
  s["time"]["end"] = 0.02;
  s["checkpoint"] = {{"every", 0.005}, {"keep", 2}};
  s["effects"]["analysis"] = {{{"model", "energy"}, {"every", 1e-3}}};
  return s;
}

json scene_of(const std::string &name) {
  if (name == "bed") return bed();
  if (name == "pour") return pour();
  if (name == "fluid") return fluid_scene();
  if (name == "wet") return wet_scene();
  if (name == "fluid_wet") return fluid_wet_scene();
  throw std::runtime_error("no test scene " + name);
}

// Killed half-way through the second checkpoint write, resumed from the first: every
// output file and summary.json's observables, gas counters and liquid budget are the
// uninterrupted run's, byte for byte.
void expect_kill_and_resume_identical(const std::string &name) {
  const auto dir = wbtest::fresh_dir("ckpt_killed_" + name);
  const auto r = with_env("WETBED_FAULT_CHECKPOINT_KILL", "2", run_args(dir, name));
  ASSERT_EQ(r.exit_code, 137) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  ASSERT_EQ(checkpoints(dir).size(), 2u) << "one checkpoint and the torn temp file";
  const auto again = resume(dir);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  expect_same_outputs(reference(name), dir);
}

TEST(Checkpoint, FluidSceneKilledDuringAWriteResumesBitwiseIdentical) {
  expect_kill_and_resume_identical("fluid");
  // the run really coupled: gas steps, a spout, drag on the particles
  const json s = wbtest::read_json(reference("fluid") / "summary.json");
  EXPECT_GE(s.at("fluid").at("gas_steps").get<int>(), 500) << s.dump();
}

TEST(Checkpoint, WetSceneKilledDuringAWriteResumesBitwiseIdentical) {
  expect_kill_and_resume_identical("wet");
  const json s = wbtest::read_json(reference("wet") / "summary.json");
  EXPECT_GT(s.at("liquid").at("bridges_formed").get<int>(), 100) << s.dump();
  EXPECT_GT(s.at("liquid").at("bridges_ruptured").get<int>(), 10) << s.dump();
}

TEST(Checkpoint, FluidAndWetSceneKilledDuringAWriteResumesBitwiseIdentical) {
  expect_kill_and_resume_identical("fluid_wet");
  const json s = wbtest::read_json(reference("fluid_wet") / "summary.json");
  EXPECT_GE(s.at("fluid").at("gas_steps").get<int>(), 500) << s.dump();
  EXPECT_GT(s.at("liquid").at("bridges_formed").get<int>(), 10) << s.dump();
}

// A checkpoint of a wet scene does not resume a dry one (and the reverse): the sections
// of the missing subsystem are named.
TEST(Checkpoint, SectionsOfAnotherSubsystemAreRefused) {
  const auto dir = wbtest::fresh_dir("ckpt_swap");
  const auto r = with_env("WETBED_FAULT_CHECKPOINT_KILL", "2", run_args(dir, "wet"));
  ASSERT_EQ(r.exit_code, 137) << r.output;
  const fs::path file = checkpoints(dir).front();
  ckpt::Sections s = ckpt::decode(wbtest::read_text(file));
  std::erase_if(s.items, [](const auto &it) { return it.first == "liquid"; });
  std::ofstream(file, std::ios::binary | std::ios::trunc) << ckpt::encode(s);
  const auto refused = resume(dir);
  EXPECT_NE(refused.exit_code, 0) << refused.output;
  EXPECT_NE(refused.output.find("liquid/fluid sections"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

// Resumed with one thread where the checkpoint had two (half-way through the pour of
// test_kernel_determinism): a warning says the result agrees to round-off only, and it
// does, within that test's 1-vs-2-thread tolerance (1e-9 of the initial energy), against
// the uninterrupted run with two threads and the one with one.
TEST(Checkpoint, ResumeWithAnotherThreadCountWarnsAndAgreesToRoundOff) {
  const auto dir = wbtest::fresh_dir("ckpt_threads");
  const auto r = with_env("WETBED_FAULT_CHECKPOINT_KILL", "3", run_args(dir, "pour"));
  ASSERT_EQ(r.exit_code, 137) << r.output;
  const auto again = resume(dir, {"--threads", "1"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming with 1 thread range(s) where the checkpoint had 2"),
            std::string::npos)
      << again.output;
  const auto one = wbtest::fresh_dir("ckpt_threads_one");
  auto args = run_args(one, "pour");
  args.back() = "1";
  ASSERT_EQ(wbtest::run_wetbed(args).exit_code, 0);
  const json b = wbtest::read_json(dir / "summary.json").at("observables").at("energy");
  for (const fs::path &ref : {reference("pour"), one}) {
    const json a = wbtest::read_json(ref / "summary.json").at("observables").at("energy");
    const double scale = std::abs(a.at("initial_total").get<double>());
    for (const char *k : {"initial_total", "final_total", "final_dissipated"}) {
      const double x = a.at(k).get<double>(), y = b.at(k).get<double>();
      EXPECT_NEAR(x, y, 1e-9 * scale) << k << " against " << ref;
      std::printf("  %s: uninterrupted %.17g, resumed with 1 thread %.17g\n", k, x, y);
    }
  }
}

}  // namespace
