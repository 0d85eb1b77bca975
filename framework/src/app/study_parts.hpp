// The parts of `wetbed study` (run_study in study.cpp): the variants and the plan read
// from the study file (study_plan.cpp), running them (study_run.cpp) and the report, the
// comparison tables and plots (study_report.cpp). Private to the app.
#pragma once

#include "app/study.hpp"

#include <wetbed/kernel/timing.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace wetbed::study {

namespace fs = std::filesystem;
using json = nlohmann::json;

// --set-style overrides: "PATH=VALUE" texts (applied in order) and paths to remove first.
struct Overrides {
  std::vector<std::string> set;
  std::vector<std::string> unset;
  void append(const Overrides &o) {
    set.insert(set.end(), o.set.begin(), o.set.end());
    unset.insert(unset.end(), o.unset.begin(), o.unset.end());
  }
  std::string text() const {
    std::string s;
    for (const auto &u : unset) s += (s.empty() ? "" : ", ") + ("unset " + u);
    for (const auto &v : set) s += (s.empty() ? "" : ", ") + v;
    return s.empty() ? "(base scene)" : s;
  }
};

struct Variant {
  std::string name, group, description;
  std::string origin;  // where in the study file it comes from, for messages
  Overrides ov;
  json scene;  // base + overrides, plugin folders absolute: <dir>/scene.json
  fs::path dir;
  // results
  std::string status = "not run", error;
  int exit_code = -1;
  double run_seconds = 0;  // the run process, start-up and outputs included
  double cpu_seconds = 0;  // its user + system time: what it cost on a shared machine
  json summary;            // summary.json of a completed run, else null
  bool kept = false;       // completed by an earlier invocation (--keep-completed)
};

// The study file read and every variant's scene validated. `ref` and `def` point into
// `variants`, so a plan is moved, never copied.
struct Plan {
  std::string description;
  fs::path scene_path;
  std::vector<Variant> variants;
  const Variant *ref = nullptr;  // the reference variant: errors are against it
  const Variant *def = nullptr;  // the default setting
  std::optional<std::int64_t> file_jobs, file_threads;

  Plan() = default;
  Plan(Plan &&) = default;
  Plan(const Plan &) = delete;
};

// The header of the report: the study as it was run.
struct StudyInfo {
  std::string file, scene, description, command, machine, started;
  int jobs = 1, threads = 1;
  double seconds = 0;
};

// ---- study_plan.cpp ----------------------------------------------------------------------
// Reads the study file, expands the variants (explicit, product, sweeps), applies --only
// and validates every variant's scene. Throws InputError with every issue.
Plan plan_study(const std::string &study_file, const StudyOptions &opt);

// ---- study_run.cpp -----------------------------------------------------------------------
// Runs argv[0] with the arguments, stdout and stderr into `log`; returns the wait status
// and, in *cpu_seconds, the user + system time of the process (all its threads).
int spawn_wait(const std::vector<std::string> &args, const fs::path &log, bool search_path = false,
               double *cpu_seconds = nullptr);
// Gives every variant its folder under `out`, keeps completed runs (--keep-completed) or
// clears earlier ones (--overwrite), and writes each scene to be run.
void prepare_folders(std::vector<Variant> &vs, const fs::path &out, const StudyOptions &opt);
// Runs the variants not kept, `jobs` at once with `threads` each, printing each result.
void run_variants(std::vector<Variant> &vs, const std::string &exe, int jobs, int threads, bool quiet);

// ---- study_report.cpp --------------------------------------------------------------------
std::string fmt_short(double x);  // "%.4g"
std::string machine_text();       // "host, N cores (cpu model)"
std::string utc_now();
// study.csv, study.md and study.json in `out`.
void write_report(const fs::path &out, const StudyInfo &info, const std::vector<Variant> &vs,
                  const Variant *ref, const Variant *def);
// tools/compare_runs.py's overlay plots of the completed runs in <out>/compare, when the
// tool is found and two or more runs completed; its failure is only a warning.
void run_compare_tool(const std::vector<std::string> &completed, const fs::path &out, const fs::path &exe);

}  // namespace wetbed::study
