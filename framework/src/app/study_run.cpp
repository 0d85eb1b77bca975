// `wetbed study`, running: every variant a separate `wetbed run` process on its own
// scene file in its own folder, `jobs` at once; a variant that fails (non-finite, crash)
// is recorded with its exit status and error and the others go on.
#include "app/study_parts.hpp"
#include "io/run_lock.hpp"

#include "scene/scene_check.hpp"

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/output.hpp>
#include <wetbed/kernel/registry.hpp>

#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char **environ;

namespace wetbed::study {

int spawn_wait(const std::vector<std::string> &args, const fs::path &log, bool search_path,
               double *cpu_seconds) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa, STDIN_FILENO);
  std::vector<char *> argv;
  for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = search_path ? posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ)
                             : posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw OutputError("cannot start " + args[0] + ": " + std::strerror(rc));
  int status = 0;
  struct rusage ru {};
  while (wait4(pid, &status, 0, &ru) < 0)
    if (errno != EINTR) throw OutputError("wait4 failed: " + std::string(std::strerror(errno)));
  if (cpu_seconds)
    *cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                   1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  return status;
}

namespace {

// Files of an earlier run in a variant folder (OutputDir refuses to write over the first two).
const std::vector<std::string> kRunMarkers = {"summary.json", "resolved.json", "failure.json"};

std::string read_text(const fs::path &p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last non-empty line of a log (the CLI prints its error there).
std::string last_line(const std::string &text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

std::string exit_status_name(int code) {
  switch (code) {
    case kExitOk:
      return "completed";
    case kExitInvalidInput:
      return "invalid input";
    case kExitNonFinite:
      return "non-finite";
    case kExitRuntime:
      return "runtime error";
    default:
      return "exit " + std::to_string(code);
  }
}

void run_variant(Variant &v, const std::string &exe, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path log = v.dir / "run.log";
  std::vector<std::string> args{exe,
                                "run",
                                (v.dir / "scene.json").string(),
                                "--out",
                                v.dir.string(),
                                "--threads",
                                std::to_string(threads),
                                "--quiet"};
  // the consent given to the study covers its variants' runs
  if (PluginRegistry::scene_plugins_allowed()) args.push_back("--allow-scene-plugins");
  const int status = spawn_wait(args, log, false, &v.cpu_seconds);
  v.run_seconds = seconds_since(t0);
  // the costs only this process measured, for a later --keep-completed
  try {
    write_file_atomic((v.dir / "study_run.json").string(),
                      json{{"run_seconds", v.run_seconds}, {"cpu_seconds", v.cpu_seconds}}.dump(2) + "\n");
  } catch (const std::exception &e) {
    spdlog::warn("{}: {}", (v.dir / "study_run.json").string(), e.what());
  }
  if (WIFSIGNALED(status)) {
    v.exit_code = 128 + WTERMSIG(status);
    v.status = "killed by signal " + std::to_string(WTERMSIG(status));
  } else {
    v.exit_code = WEXITSTATUS(status);
    v.status = exit_status_name(v.exit_code);
  }
  const fs::path summary = v.dir / "summary.json";
  if (v.exit_code == 0) {
    try {
      v.summary = json::parse(read_text(summary));
    } catch (const std::exception &e) {
      v.status = "no summary";
      v.error = "summary.json unreadable: " + std::string(e.what());
      v.exit_code = kExitRuntime;
    }
    return;
  }
  try {
    const json f = json::parse(read_text(v.dir / "failure.json"));
    v.error = f.value("error", "");
  } catch (...) {
  }
  if (v.error.empty()) v.error = last_line(read_text(log));
  constexpr std::size_t kMaxError = 400;
  if (v.error.size() > kMaxError) v.error = v.error.substr(0, kMaxError - 3) + "...";
}

// --keep-completed: v's folder holds a completed run (summary.json) of exactly v's scene?
// Then v keeps it. Its costs come from the study_run.json that the study that ran it
// wrote, else from the run's own summary (wall time; CPU time when it recorded one).
// A completed run of another scene is an error (it is not this variant's result); a
// folder without a summary (a run that was killed) is rerun.
bool keep_completed_run(Variant &v, std::vector<Issue> &issues) {
  const fs::path summary = v.dir / "summary.json", scene = v.dir / "scene.json";
  if (!fs::exists(summary)) return false;
  json s, sc;
  try {
    s = json::parse(read_text(summary));
    sc = json::parse(read_text(scene));
  } catch (const std::exception &e) {
    issues.push_back({"", v.dir.string(),
                      "--keep-completed: the folder's summary.json or scene.json is unreadable (" +
                          std::string(e.what()) + "); pass --overwrite to rerun it"});
    return false;
  }
  if (sc != v.scene) {
    issues.push_back({"", v.dir.string(),
                      "--keep-completed: the folder holds a completed run of another scene than variant '" +
                          v.name + "' has now; pass --overwrite to rerun it, or another --out"});
    return false;
  }
  v.summary = std::move(s);
  v.kept = true;
  v.status = exit_status_name(kExitOk);
  v.exit_code = kExitOk;
  v.run_seconds = v.summary.value("wall_seconds", NAN);
  v.cpu_seconds = v.summary.value("cpu_seconds", NAN);
  try {
    const json r = json::parse(read_text(v.dir / "study_run.json"));
    v.run_seconds = r.value("run_seconds", v.run_seconds);
    v.cpu_seconds = r.value("cpu_seconds", v.cpu_seconds);
  } catch (...) {  // run outside this study (or by an older one): the summary's figures
  }
  return true;
}

// One finished variant's line: "[n/N] name: status in T s[, W s wall per simulated s][ — error]".
void print_result(const Variant &v, std::size_t n, std::size_t total) {
  std::string extra;
  if (!v.summary.is_null() && v.summary.value("simulated_time", 0.0) > 0)
    extra = ", " +
            fmt_short(v.summary.value("wall_seconds", 0.0) / v.summary["simulated_time"].get<double>()) +
            " s wall per simulated s";
  std::printf("  [%zu/%zu] %s: %s in %.3g s%s%s\n", n, total, v.name.c_str(), v.status.c_str(), v.run_seconds,
              extra.c_str(), v.error.empty() ? "" : (" — " + v.error).c_str());
  std::fflush(stdout);
}

}  // namespace

void prepare_folders(std::vector<Variant> &vs, const fs::path &out, const StudyOptions &opt) {
  if (opt.keep_completed && opt.overwrite)
    throw InputError(
        "--keep-completed keeps earlier runs and --overwrite replaces them: give one of the two");
  std::vector<std::string> taken;
  std::vector<Issue> unkeepable;
  for (Variant &v : vs) {
    v.dir = out / v.name;
    if (opt.keep_completed && keep_completed_run(v, unkeepable)) continue;
    for (const auto &m : kRunMarkers)
      if (fs::exists(v.dir / m)) {
        taken.push_back(v.dir.string());
        break;
      }
  }
  if (!unkeepable.empty()) throw InputError(std::move(unkeepable));
  if (!taken.empty() && !opt.overwrite && !opt.keep_completed)
    throw OutputError("the variant folder(s) " + detail::join(taken) +
                      " hold an earlier run; pass --overwrite, --keep-completed or another --out");
  // nothing stale may reach the table; but no folder is removed while a run writes in
  // any of them (every lock taken first)
  std::vector<std::unique_ptr<io::RunLock>> locks;
  for (const auto &d : taken) locks.push_back(std::make_unique<io::RunLock>(d));
  for (const auto &d : taken) fs::remove_all(d);
  locks.clear();
  fs::create_directories(out);
  for (const Variant &v : vs) {
    if (v.kept) continue;
    fs::create_directories(v.dir);
    write_file_atomic((v.dir / "scene.json").string(), v.scene.dump(2) + "\n");
  }
}

void run_variants(std::vector<Variant> &vs, const std::string &exe, int jobs, int threads, bool quiet) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print_mutex;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < vs.size();) {
      Variant &v = vs[k];
      if (v.kept) {
        const std::size_t n = ++done;
        if (quiet) continue;
        std::lock_guard<std::mutex> lock(print_mutex);
        std::printf("  [%zu/%zu] %s: kept (completed earlier in %s)\n", n, vs.size(), v.name.c_str(),
                    v.dir.string().c_str());
        std::fflush(stdout);
        continue;
      }
      try {
        run_variant(v, exe, threads);
      } catch (const std::exception &e) {
        v.status = "not started";
        v.error = e.what();
        v.exit_code = kExitRuntime;
      }
      const std::size_t n = ++done;
      if (quiet) continue;
      std::lock_guard<std::mutex> lock(print_mutex);
      print_result(v, n, vs.size());
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < jobs; ++w) pool.emplace_back(worker);
  for (auto &t : pool) t.join();
}

}  // namespace wetbed::study
