// The life of a run folder (output.hpp, run_lock.hpp, app/run.cpp): one run at a time
// holds it (a second run or a resume is refused naming the holder's PID, a dead holder's
// lock is no obstacle); --overwrite removes the earlier run's checkpoints and outputs;
// summary.json is the last file written; no write follows a symbolic link planted in the
// folder; SIGTERM / SIGINT end the run after a step with a final checkpoint, failure.json
// and exit 128 + signal; the log is on disk as the run goes; a run refused at start-up
// leaves no folder.
#include "run_helpers.hpp"

#include <wetbed/kernel/checkpoint.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

using nlohmann::json;
namespace fs = std::filesystem;
namespace ckpt = wetbed::ckpt;

namespace {

// Two glass spheres at rest, 5 mm apart, no gravity: nothing happens, for as long as
// `end` says (1e3 s of 1 us steps: a run that only a signal ends within a test).
json quiet_pair(double end, double checkpoint_every = 0, bool energy = true) {
  json j = {
      {"schema_version", 1},
      {"domain", {{"lo", {-0.01, -0.01, -0.01}}, {"hi", {0.01, 0.01, 0.01}}}},
      {"time", {{"dt", 1e-6}, {"end", end}}},
      {"gravity", {0, 0, 0}},
      {"materials", {{"glass", {{"density", 2505}, {"diameter", 3e-3}}}}},
      {"particles",
       {{{"material", "glass"}, {"insert", "list"}, {"positions", {{-4e-3, 0, 0}, {4e-3, 0, 0}}}}}},
      {"effects",
       {{"contact", {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.5}}}}},
        {"analysis", {{{"model", "trajectory"}, {"every", 1e-3}, {"ids", {0, 1}}}}}}}};
  if (energy) j["effects"]["analysis"].push_back({{"model", "energy"}, {"every", 1e-3}});
  if (checkpoint_every > 0) j["checkpoint"] = {{"every", checkpoint_every}, {"keep", 3}};
  return j;
}

std::vector<std::string> run_args(const fs::path &scene, const fs::path &out,
                                  const std::vector<std::string> &extra = {}) {
  std::vector<std::string> a{"run", scene.string(), "--out", out.string(), "--quiet", "--threads", "1"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// `wetbed ARGS` in the background, its stdout and stderr into `log`.
struct Background {
  pid_t pid = -1;
  Background(const std::vector<std::string> &args, const fs::path &log) {
    pid = ::fork();
    if (pid == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      std::vector<char *> argv{const_cast<char *>(WETBED_EXE)};
      for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(WETBED_EXE, argv.data());
      std::_Exit(127);
    }
  }
  // Waits (at most 60 s) until `ready()` holds while the process runs; false if it ended.
  template <class F>
  bool wait_until(F &&ready) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
      if (ready()) return true;
      if (::waitpid(pid, nullptr, WNOHANG) == pid) {
        pid = -1;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  bool wait_for(const fs::path &file) {
    return wait_until([&] { return fs::exists(file); });
  }
  // Sends `sig` and returns the wait status.
  int stop(int sig) {
    ::kill(pid, sig);
    int st = 0;
    ::waitpid(pid, &st, 0);
    pid = -1;
    return st;
  }
  ~Background() {
    if (pid > 0) stop(SIGKILL);
  }
};

std::vector<std::string> checkpoint_names(const fs::path &out) {
  std::vector<std::string> v;
  if (fs::exists(out / "checkpoints"))
    for (const auto &e : fs::directory_iterator(out / "checkpoints"))
      v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

// No "NAME.tmp.PID" left anywhere below `dir` (a failed atomic write cleans up).
void expect_no_temp_files(const fs::path &dir) {
  for (const auto &e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// Finding: a second run with --overwrite into a folder whose run was still going wrote
// into the same CSV files. Now it is refused, as is a resume, naming the folder and the
// holder's PID; the running run's files stay its own; once the holder is dead (kill -9:
// the kernel drops its lock) the folder can be resumed.
TEST(RunLifecycle, FolderInUseIsRefusedNamingTheHolderUntilItsProcessEnds) {
  const auto scene = wbtest::write_scene("lock_scene", quiet_pair(1e3, 1e-3));
  const auto dir = wbtest::fresh_dir("lock_run");
  Background a(run_args(scene, dir), dir.string() + ".log");
  ASSERT_TRUE(a.wait_for(dir / "checkpoints" / ckpt::file_name(1000)))
      << wbtest::read_text(dir.string() + ".log");
  const std::string resolved = wbtest::read_text(dir / "resolved.json");

  const auto second = wbtest::run_wetbed(
      run_args(wbtest::write_scene("lock_scene2", quiet_pair(2e-3)), dir, {"--overwrite"}));
  EXPECT_EQ(second.exit_code, 4) << second.output;
  for (const std::string &what : {dir.string(), std::string("in use"), "PID " + std::to_string(a.pid)})
    EXPECT_NE(second.output.find(what), std::string::npos) << "missing '" << what << "':\n" << second.output;
  const auto resumed = wbtest::run_wetbed({"run", "--resume", dir.string(), "--quiet"});
  EXPECT_EQ(resumed.exit_code, 4) << resumed.output;
  EXPECT_NE(resumed.output.find("PID " + std::to_string(a.pid)), std::string::npos) << resumed.output;
  EXPECT_EQ(wbtest::read_text(dir / "resolved.json"), resolved) << "the refused run wrote into the folder";
  EXPECT_TRUE(fs::exists(dir / "energy.csv.partial")) << "the refused run touched the running one's series";

  const int st = a.stop(SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(st));
  // the lock of a dead process is no obstacle; the resume continues (and is stopped)
  Background b({"run", "--resume", dir.string(), "--quiet"}, dir.string() + ".resume.log");
  ASSERT_TRUE(b.wait_until([&] {
    return fs::exists(dir / "wetbed.log") &&
           wbtest::read_text(dir / "wetbed.log").find(" resumes ") != std::string::npos;
  })) << wbtest::read_text(dir.string() + ".resume.log");
  const int st2 = b.stop(SIGTERM);
  ASSERT_TRUE(WIFEXITED(st2)) << wbtest::read_text(dir.string() + ".resume.log");
  EXPECT_EQ(WEXITSTATUS(st2), 128 + SIGTERM) << wbtest::read_text(dir.string() + ".resume.log");
}

// Finding: --overwrite kept the earlier run's checkpoints, which (newer steps) outranked
// the new run's, so a --resume continued the old scene; and its other outputs stayed.
// Now the new run starts from an empty folder: its resume continues its own scene.
TEST(RunLifecycle, OverwriteRemovesTheEarlierRunsCheckpointsAndOutputs) {
  const auto dir = wbtest::fresh_dir("overwrite_ckpt");
  const auto old_run =
      wbtest::run_wetbed(run_args(wbtest::write_scene("overwrite_old", quiet_pair(0.02, 2e-3)), dir));
  ASSERT_EQ(old_run.exit_code, 0) << old_run.output;
  ASSERT_EQ(checkpoint_names(dir).size(), 3u);
  ASSERT_TRUE(fs::exists(dir / "energy.csv"));
  // a shorter scene without the energy series, killed during its second checkpoint write
  const auto new_scene = wbtest::write_scene("overwrite_new", quiet_pair(0.01, 2e-3, false));
  const auto killed =
      wbtest::run_wetbed(run_args(new_scene, dir, {"--overwrite"}), "WETBED_FAULT_CHECKPOINT_KILL=2");
  ASSERT_EQ(killed.exit_code, 137) << killed.output;
  const auto names = checkpoint_names(dir);
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), ckpt::file_name(2000)) << "an earlier run's checkpoint is left";
  for (const auto &n : names) EXPECT_LE(n.substr(0, 17), ckpt::file_name(4000).substr(0, 17)) << n;
  EXPECT_FALSE(fs::exists(dir / "energy.csv")) << "the earlier run's series passes for the new run's";
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const auto resumed = wbtest::run_wetbed({"run", "--resume", dir.string(), "--quiet"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const auto s = wbtest::read_json(dir / "summary.json");
  EXPECT_NEAR(s.at("simulated_time").get<double>(), 0.01, 1e-9) << "resumed the earlier run's scene";
  EXPECT_NE(s.at("resumed_from").get<std::string>().find(ckpt::file_name(2000)), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "energy.csv"));
}

// Finding: summary.json was written before the time series were published, so a
// failure there (a full disk at the very end: WETBED_FAULT_PUBLISH) exited 4 next to a
// summary.json claiming completion. Now the summary comes last: failure.json, no summary.
TEST(RunLifecycle, FailureWhilePublishingLeavesFailureJsonAndNoSummary) {
  const auto dir = wbtest::fresh_dir("publish_fail");
  const auto r = wbtest::run_wetbed(run_args(wbtest::write_scene("publish_scene", quiet_pair(2e-3)), dir),
                                    "WETBED_FAULT_PUBLISH=1");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "a summary claims a run whose outputs are not final";
  ASSERT_TRUE(fs::exists(dir / "failure.json"));
  const auto f = wbtest::read_json(dir / "failure.json");
  EXPECT_EQ(f.at("status"), "failed");
  EXPECT_NE(f.at("error").get<std::string>().find("cannot publish"), std::string::npos) << f.dump();
  EXPECT_NE(wbtest::read_text(dir / "wetbed.log").find("cannot publish"), std::string::npos);
  expect_no_temp_files(dir);
}

// The same finding through a disk that really fills up at the last step: the limit
// (WETBED_FAULT_NOSPACE_AFTER) falls within the last bytes a complete run writes, i.e.
// the probe, resolved.json, the summary and half the time series; earlier, the summary
// was among the bytes written first and survived the exit 4. Now no summary.json is left.
TEST(RunLifecycle, FullDiskAtTheLastStepLeavesNoSummary) {
  json j = quiet_pair(2e-3);
  j["effects"]["analysis"][0]["every"] = 1e-5;  // time series larger than the summary
  const auto scene = wbtest::write_scene("full_last_scene", j);
  const auto clean = wbtest::fresh_dir("full_last_clean");
  ASSERT_EQ(wbtest::run_wetbed(run_args(scene, clean)).exit_code, 0);
  const auto size = [&](const char *f) { return static_cast<long long>(fs::file_size(clean / f)); };
  const long long series = size("trajectory.csv") + size("energy.csv");
  ASSERT_GT(series, size("summary.json"));
  const long long limit = 7 + size("resolved.json") + size("summary.json") + series / 2;
  const auto dir = wbtest::fresh_dir("full_last");
  const auto r =
      wbtest::run_wetbed(run_args(scene, dir), "WETBED_FAULT_NOSPACE_AFTER=" + std::to_string(limit));
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "a summary claims a run whose outputs are not final";
  expect_no_temp_files(dir);
}

// Finding: output files followed symbolic links, so a planted `NAME.partial` (or
// wetbed.log, or checkpoints/) link made the run overwrite any file the user can write.
// Now each link is replaced by the run's own file; the targets are untouched.
TEST(RunLifecycle, PlantedSymbolicLinksAreReplacedNeverFollowed) {
  const auto base = wbtest::fresh_dir("links");
  const auto dir = base / "run", victims = base / "victims";
  fs::create_directories(dir);
  fs::create_directories(victims / "folder");
  for (const char *v : {"series", "log", "ckpt"}) std::ofstream(victims / v) << "precious " << v << "\n";
  fs::create_symlink(victims / "series", dir / "trajectory.csv.partial");
  fs::create_symlink(victims / "log", dir / "wetbed.log");
  fs::create_symlink(victims / "folder", dir / "checkpoints");
  const auto r =
      wbtest::run_wetbed(run_args(wbtest::write_scene("links_scene", quiet_pair(2e-3, 1e-3)), dir));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char *v : {"series", "log", "ckpt"})
    EXPECT_EQ(wbtest::read_text(victims / v), std::string("precious ") + v + "\n") << v << " was overwritten";
  EXPECT_TRUE(fs::is_empty(victims / "folder")) << "checkpoints written through a planted link";
  for (const char *f : {"trajectory.csv", "wetbed.log"}) {
    EXPECT_FALSE(fs::is_symlink(dir / f)) << f;
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  }
  EXPECT_EQ(wbtest::read_csv(dir / "trajectory.csv").rows.size(), 6u);  // t = 0, 1, 2 ms, two ids
  EXPECT_NE(wbtest::read_text(dir / "wetbed.log").find("steps"), std::string::npos);
}

// Finding: SIGTERM, SIGINT and SIGHUP killed the run at once (no checkpoint, no
// failure.json, an empty log). Now the run ends after the current step: a checkpoint of
// that step, failure.json saying so, the log, exit 128 + signal; --resume continues.
TEST(RunLifecycle, SignalsEndTheRunAfterAStepWithACheckpointAndFailureJson) {
  const auto scene = wbtest::write_scene("signal_scene", quiet_pair(1e3, 1e6));  // no checkpoint due
  const auto dir = wbtest::fresh_dir("signal_run");
  std::uint64_t first_step = 0;
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    const std::vector<std::string> args =
        sig == SIGTERM ? run_args(scene, dir)
                       : std::vector<std::string>{"run", "--resume", dir.string(), "--quiet"};
    const fs::path log = dir.string() + "." + std::to_string(sig) + ".log";
    fs::remove(dir / "failure.json");
    Background run(args, log);
    ASSERT_TRUE(run.wait_for(dir / "energy.csv.partial")) << wbtest::read_text(log);
    const int st = run.stop(sig);
    ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0) << "\n"
                               << wbtest::read_text(log);
    EXPECT_EQ(WEXITSTATUS(st), 128 + sig) << wbtest::read_text(log);
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    ASSERT_TRUE(fs::exists(dir / "failure.json")) << wbtest::read_text(log);
    const auto f = wbtest::read_json(dir / "failure.json");
    const std::string name = sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : "SIGHUP";
    EXPECT_EQ(f.at("status"), "interrupted");
    const auto step = f.at("step").get<std::uint64_t>();
    EXPECT_GT(step, first_step) << "the resume did not continue";
    first_step = step;
    EXPECT_NE(f.at("error").get<std::string>().find("interrupted by " + name + " at step " +
                                                    std::to_string(step) + ", t = "),
              std::string::npos)
        << f.dump();
    EXPECT_TRUE(fs::exists(dir / "checkpoints" / ckpt::file_name(step))) << "no checkpoint of the last step";
    const std::string wlog = wbtest::read_text(dir / "wetbed.log");
    EXPECT_NE(wlog.find("interrupted by " + name), std::string::npos) << wlog;
    EXPECT_NE(wbtest::read_text(log).find("interrupted by " + name), std::string::npos);
  }
}

// Finding: wetbed.log was written only at exit, so a run killed (-9) left it empty. Now
// each line is on disk when logged: the run killed in its first checkpoint write has its
// start in the log.
TEST(RunLifecycle, LogIsOnDiskAsTheRunGoes) {
  const auto dir = wbtest::fresh_dir("log_kill");
  const auto r = wbtest::run_wetbed(run_args(wbtest::write_scene("log_scene", quiet_pair(0.01, 2e-3)), dir),
                                    "WETBED_FAULT_CHECKPOINT_KILL=1");
  ASSERT_EQ(r.exit_code, 137) << r.output;
  const std::string log = wbtest::read_text(dir / "wetbed.log");
  EXPECT_NE(log.find("scene.json -> " + dir.string()), std::string::npos) << log;
  EXPECT_NE(log.find("2 particles, 10000 steps"), std::string::npos) << log;
}

// Finding: a run refused at start-up (dt over the stable limit) still created its folder,
// so the corrected rerun was refused until --overwrite. Now nothing is created (a folder
// that existed keeps exactly what it held), and the rerun needs no --overwrite.
TEST(RunLifecycle, RunRefusedAtStartUpLeavesNoFolder) {
  const auto scene = wbtest::write_scene("refused_scene", quiet_pair(2e-3));
  const auto dir = wbtest::fresh_dir("refused_run") / "deeper";
  const auto refused = wbtest::run_wetbed(run_args(scene, dir, {"--set", "time.dt=1e-4"}));
  ASSERT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("exceeds the step limit"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir.parent_path())) << "a refused run left its folder";
  const auto rerun = wbtest::run_wetbed(run_args(scene, dir));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  // an existing folder with a user's file: as it was
  const auto mine = wbtest::fresh_dir("refused_existing");
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "mine\n";
  const auto again = wbtest::run_wetbed(run_args(scene, mine, {"--set", "time.dt=1e-4"}));
  ASSERT_EQ(again.exit_code, 2) << again.output;
  std::vector<std::string> left;
  for (const auto &e : fs::directory_iterator(mine)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
}

}  // namespace
