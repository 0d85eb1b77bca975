// `wetbed study`: a base scene run over variants, one run folder each, and the comparison
// table (study.csv, study.md, study.json) of every headline observable and the cost.
//
// Every variant is a separate `wetbed run` process on its own scene file (the base with
// the variant's overrides, written as <variant>/scene.json so the folder reproduces the
// run alone): a variant that fails (non-finite, crash) is reported in the table and the
// others go on. The study file and every variant's scene are validated before anything
// runs, with the scene validator's paths, values, allowed values and suggestions.
#include "app/study.hpp"

#include "scene/scene_check.hpp"

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/output.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char **environ;

namespace wetbed {

namespace {

namespace fs = std::filesystem;
using detail::Bound;
using detail::Checker;
using detail::json;
using detail::Key;
using detail::num_text;
using detail::Obj;
using detail::path_index;
using detail::path_key;

// ---- the allowed keys of a study file ----------------------------------------------------
const std::vector<Key> kStudyKeys = {{"schema_version", true}, {"description"}, {"scene", true},
                                     {"set"},     {"unset"},   {"variants"},      {"product"},
                                     {"sweep"},   {"reference"}, {"default"},     {"jobs"},
                                     {"threads"}};
const std::vector<Key> kVariantKeys = {{"name", true}, {"description"}, {"group"}, {"set"}, {"unset"}};
const std::vector<Key> kAxisKeys = {{"name", true}, {"path"}, {"values"}, {"levels"}};
const std::vector<Key> kLevelKeys = {{"name", true}, {"description"}, {"set"}, {"unset"}};

// Folder names inside the study folder that are not variants.
const std::vector<std::string> kReservedNames = {"compare"};
// Objects of summary.json that are cost or bookkeeping, not observables (the cost table has them).
const std::vector<std::string> kNotObservables = {"observables", "stages", "time_step", "models"};
// Files of an earlier run in a variant folder (OutputDir refuses to write over the first two).
const std::vector<std::string> kRunMarkers = {"summary.json", "resolved.json", "failure.json"};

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
  json scene;          // base + overrides, plugin folders absolute: <dir>/scene.json
  fs::path dir;
  // results
  std::string status = "not run", error;
  int exit_code = -1;
  double run_seconds = 0;  // the run process, start-up and outputs included
  double cpu_seconds = 0;  // its user + system time: what it cost on a shared machine
  json summary;            // summary.json of a completed run, else null
  bool kept = false;       // completed by an earlier invocation (--keep-completed)
};

// ---- JSON paths for unset and for reading the base's value ---------------------------------
// "a.b[0].c" or "a.b.0.c" -> {"a", "b", "0", "c"}
std::vector<std::string> path_steps(const std::string &path) {
  std::vector<std::string> steps;
  std::string cur;
  for (char c : path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) steps.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) steps.push_back(cur);
  return steps;
}

// The node at steps[0..count) below root, or null.
json *walk(json &root, const std::vector<std::string> &steps, std::size_t count) {
  json *node = &root;
  for (std::size_t k = 0; k < count; ++k) {
    const std::string &s = steps[k];
    const auto idx = node->is_array() ? detail::parse_index(s) : std::nullopt;
    if (idx && *idx < node->size()) {
      node = &(*node)[*idx];
    } else if (node->is_object() && node->contains(s)) {
      node = &(*node)[s];
    } else {
      return nullptr;
    }
  }
  return node;
}

// Removes the value at `path`; false when there is none.
bool remove_path(json &root, const std::string &path) {
  const auto steps = path_steps(path);
  if (steps.empty()) return false;
  json *parent = walk(root, steps, steps.size() - 1);
  if (!parent) return false;
  const std::string &last = steps.back();
  const auto idx = parent->is_array() ? detail::parse_index(last) : std::nullopt;
  if (idx && *idx < parent->size()) {
    parent->erase(*idx);
    return true;
  }
  return parent->is_object() && parent->erase(last) > 0;
}

const json *value_at(const json &root, const std::string &path) {
  const auto steps = path_steps(path);
  return walk(const_cast<json &>(root), steps, steps.size());
}

// Applies unset, then set; issues carry the scene path.
void apply(json &scene, const Overrides &ov, std::vector<Issue> &issues) {
  for (const auto &u : ov.unset)
    if (!remove_path(scene, u))
      issues.push_back({u, "", "unset: the scene has no value at this path"});
  apply_overrides(scene, ov.set, issues);
}

// ---- names -------------------------------------------------------------------------------
bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-' || c == '+';
}

// A value as a short name part: strings as they are, numbers as short text ("1e-05"),
// characters a folder name should not hold replaced by '_'; "" for arrays and objects.
std::string value_label(const json &v) {
  std::string s;
  if (v.is_string()) s = v.get<std::string>();
  else if (v.is_boolean()) s = v.get<bool>() ? "true" : "false";
  else if (v.is_number()) s = num_text(v.get<double>());
  else return "";
  for (char &c : s)
    if (!name_char(c)) c = '_';
  return s;
}

std::string name_problem(const std::string &name) {
  if (name.empty()) return "a variant name must not be empty";
  if (name[0] == '.' || name[0] == '-')
    return "a variant name must not start with '.' or '-'";
  for (char c : name)
    if (!name_char(c))
      return "a variant name is a folder name: letters, digits and . _ - + only";
  if (std::find(kReservedNames.begin(), kReservedNames.end(), name) != kReservedNames.end())
    return "'" + name + "' is reserved (a folder of the study's own outputs)";
  return "";
}

// ---- reading the study file ----------------------------------------------------------------
// "a[9]" < "a[10]": runs of digits compare by value, everything else by character.
bool natural_less(const std::string &a, const std::string &b) {
  std::size_t i = 0, j = 0;
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      const auto na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      const auto ta = na.substr(std::min(na.find_first_not_of('0'), na.size()));
      const auto tb = nb.substr(std::min(nb.find_first_not_of('0'), nb.size()));
      if (ta.size() != tb.size()) return ta.size() < tb.size();
      if (ta != tb) return ta < tb;
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

class StudyReader {
 public:
  explicit StudyReader(std::vector<Issue> &issues) : c_(issues) {}

  // "set": {"path": value, ...} or ["path=value", ...]; "unset": ["path", ...]
  Overrides overrides(const Obj &o) {
    Overrides ov;
    if (const json *s = o.get("set")) {
      const std::string at = o.at("set");
      if (s->is_object()) {
        // Applied in natural order (digit runs compared as numbers): a parent path before
        // its children, and "a[9]" before "a[10]", so appends by index work in order.
        std::vector<std::string> keys;
        for (auto it = s->begin(); it != s->end(); ++it) keys.push_back(it.key());
        std::sort(keys.begin(), keys.end(), natural_less);
        for (const auto &key : keys) {
          if (key.empty()) c_.error(path_key(at, "\"\""), &s->at(key), "empty scene path");
          else ov.set.push_back(key + "=" + s->at(key).dump());
        }
      } else if (s->is_array()) {
        for (std::size_t k = 0; k < s->size(); ++k) {
          const json &e = (*s)[k];
          if (!e.is_string() || e.get<std::string>().find('=') == std::string::npos)
            c_.error(path_index(at, k), &e, "expected \"PATH=VALUE\" as for --set");
          else ov.set.push_back(e.get<std::string>());
        }
      } else {
        c_.error(at, s, "expected an object {\"scene.path\": value, ...} or an array of \"PATH=VALUE\"");
      }
    }
    if (const json *u = c_.array(o.get("unset"), o.at("unset")))
      for (std::size_t k = 0; k < u->size(); ++k) {
        const json &e = (*u)[k];
        if (!e.is_string() || e.get<std::string>().empty())
          c_.error(path_index(o.at("unset"), k), &e, "expected a scene path such as \"effects.cohesion\"");
        else ov.unset.push_back(e.get<std::string>());
      }
    return ov;
  }

  std::string text(const Obj &o, std::string_view key) { return c_.string(o, key).value_or(""); }

  // One axis of "product" or "sweep": its labelled override sets.
  struct Level {
    std::string label;
    std::string path;    // the axis path ("" for levels)
    json value;          // the value at path (null for levels)
    Overrides ov;
  };
  struct Axis {
    std::string name, origin;
    std::vector<Level> levels;
  };

  std::vector<Axis> axes(const Obj &root, std::string_view key) {
    std::vector<Axis> out;
    const json *v = root.get(key);
    if (!v) return out;
    const std::string at = root.at(key);
    if (v->is_object()) {  // shorthand {"scene.path": [values], ...}: labels are the values
      for (auto it = v->begin(); it != v->end(); ++it) {
        const std::string apath = path_key(at, "\"" + it.key() + "\"");
        if (!it.value().is_array() || it.value().empty()) {
          c_.error(apath, &it.value(), "expected a non-empty array of values for scene path '" + it.key() + "'");
          continue;
        }
        const auto steps = path_steps(it.key());
        Axis a{steps.empty() ? it.key() : steps.back(), apath, {}};
        add_values(a, it.key(), it.value(), apath, false);
        out.push_back(std::move(a));
      }
      return out;
    }
    if (!v->is_array()) {
      c_.error(at, v, "expected an array of axes [{\"name\", \"path\", \"values\"} or {\"name\", \"levels\"}] "
                      "or an object {\"scene.path\": [values]}");
      return out;
    }
    for (std::size_t k = 0; k < v->size(); ++k) {
      const std::string ap = path_index(at, k);
      Obj o = c_.object(&(*v)[k], ap, kAxisKeys);
      if (!o) continue;
      Axis a{text(o, "name"), ap, {}};
      const json *values = o.get("values"), *levels = o.get("levels");
      if (!!values == !!levels) {
        c_.error(ap, nullptr, "an axis has either \"path\" and \"values\" or \"levels\"");
        continue;
      }
      if (values) {
        if (!o.has("path")) c_.error(o.at("path"), nullptr, "missing required key 'path' (the scene path the values go to)");
        const std::string path = text(o, "path");
        if (!values->is_array() || values->empty()) {
          c_.error(o.at("values"), values, "expected a non-empty array of values");
          continue;
        }
        add_values(a, path, *values, o.at("values"), true);
      } else {
        if (o.has("path")) c_.error(o.at("path"), o.get("path"), "\"path\" goes with \"values\"; a level sets its own paths");
        if (!levels->is_array() || levels->empty()) {
          c_.error(o.at("levels"), levels, "expected a non-empty array of {\"name\", \"set\", \"unset\"}");
          continue;
        }
        for (std::size_t l = 0; l < levels->size(); ++l) {
          Obj lo = c_.object(&(*levels)[l], path_index(o.at("levels"), l), kLevelKeys);
          if (!lo) continue;
          Level lev{text(lo, "name"), "", nullptr, overrides(lo)};
          if (const std::string why = name_problem(lev.label); !why.empty() && lo.has("name"))
            c_.error(lo.at("name"), lo.get("name"), why);
          a.levels.push_back(std::move(lev));
        }
      }
      out.push_back(std::move(a));
    }
    return out;
  }

 private:
  void add_values(Axis &a, const std::string &path, const json &values, const std::string &at,
                  bool prefix_name) {
    for (std::size_t k = 0; k < values.size(); ++k) {
      std::string label = value_label(values[k]);
      if (label.empty()) label = std::to_string(k);  // arrays and objects: by position
      if (prefix_name) label = a.name + "-" + label;
      Level lev{label, path, values[k], {}};
      lev.ov.set.push_back(path + "=" + values[k].dump());
      if (const std::string why = name_problem(label); !why.empty())
        c_.error(path_index(at, k), &values[k], why + " (the variant name made of it is '" + label + "')");
      a.levels.push_back(std::move(lev));
    }
  }

  Checker c_;
};

// Issues of one variant's scene, named by the variant.
void add_prefixed(std::vector<Issue> &to, const std::vector<Issue> &from, const std::string &prefix) {
  for (const Issue &i : from)
    to.push_back({i.path.empty() ? prefix : prefix + " -> " + i.path, i.value, i.message});
}

std::string variant_prefix(const Variant &v) { return "variant '" + v.name + "' (" + v.origin + ")"; }

// ---- running -------------------------------------------------------------------------------
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs argv[0] with the arguments, stdout and stderr into `log`; returns the wait status
// and, in *cpu_seconds, the user + system time of the process (all its threads).
int spawn_wait(const std::vector<std::string> &args, const fs::path &log, bool search_path = false,
               double *cpu_seconds = nullptr) {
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
    case kExitOk: return "completed";
    case kExitInvalidInput: return "invalid input";
    case kExitNonFinite: return "non-finite";
    case kExitRuntime: return "runtime error";
    default: return "exit " + std::to_string(code);
  }
}

void run_variant(Variant &v, const std::string &exe, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path log = v.dir / "run.log";
  const int status = spawn_wait({exe, "run", (v.dir / "scene.json").string(), "--out", v.dir.string(),
                                 "--threads", std::to_string(threads), "--quiet"},
                                log, false, &v.cpu_seconds);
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
    issues.push_back({"", v.dir.string(), "--keep-completed: the folder's summary.json or scene.json is unreadable (" +
                                              std::string(e.what()) + "); pass --overwrite to rerun it"});
    return false;
  }
  if (sc != v.scene) {
    issues.push_back({"", v.dir.string(),
                      "--keep-completed: the folder holds a completed run of another scene than variant '" + v.name +
                          "' has now; pass --overwrite to rerun it, or another --out"});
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

// ---- the table -----------------------------------------------------------------------------
// Leaves of an observables object as "model.key[.sub]" -> value.
void flatten(const json &j, const std::string &prefix, std::vector<std::pair<std::string, json>> &out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), path_key(prefix, it.key()), out);
    return;
  }
  out.emplace_back(prefix, j);
}

bool numeric_array(const json &v) {
  if (!v.is_array() || v.empty()) return false;
  for (const auto &e : v)
    if (!e.is_number()) return false;
  return true;
}

// Error of x against the reference r: (x - r)/|r| (relative) or x - r when r = 0; for
// numeric arrays of equal length ||x - r||_2 / ||r||_2 (or ||x - r||_2).
struct Error {
  double value = 0;
  bool relative = true;
};
std::optional<Error> error_of(const json &x, const json &r) {
  if (x.is_number() && r.is_number() && !x.is_boolean()) {
    const double a = x.get<double>(), b = r.get<double>();
    if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
    return b != 0 ? Error{(a - b) / std::fabs(b), true} : Error{a - b, false};
  }
  if (numeric_array(x) && numeric_array(r) && x.size() == r.size()) {
    double d2 = 0, r2 = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double a = x[k].get<double>(), b = r[k].get<double>();
      d2 += (a - b) * (a - b);
      r2 += b * b;
    }
    if (!std::isfinite(d2)) return std::nullopt;
    return r2 > 0 ? Error{std::sqrt(d2 / r2), true} : Error{std::sqrt(d2), false};
  }
  return std::nullopt;
}

std::string fmt(double x) {
  if (!std::isfinite(x)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}
std::string fmt_short(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

std::string csv_field(const std::string &s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}
std::string md_cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c == '\n' ? ' ' : c);
  return out;
}

std::string value_cell(const json &v) {
  if (v.is_number_float()) return fmt(v.get<double>());
  if (v.is_number()) return v.dump();
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_array()) return "[" + std::to_string(v.size()) + " values]";
  return v.is_null() ? "" : v.dump();
}

// Cost figures of one completed run, in table order, as (column, value).
std::vector<std::pair<std::string, double>> cost_of(const Variant &v) {
  std::vector<std::pair<std::string, double>> c;
  c.emplace_back("run_seconds [s]", v.run_seconds);
  c.emplace_back("cpu_seconds [s]", v.cpu_seconds);
  if (v.summary.is_null()) return c;
  const json &s = v.summary;
  const double wall = s.value("wall_seconds", 0.0), sim = s.value("simulated_time", 0.0);
  c.emplace_back("wall_seconds [s]", wall);
  c.emplace_back("simulated_time [s]", sim);
  c.emplace_back("wall_per_simulated_second [s/s]", sim > 0 ? wall / sim : NAN);
  c.emplace_back("cpu_per_simulated_second [s/s]", sim > 0 ? v.cpu_seconds / sim : NAN);
  c.emplace_back("particle_steps_per_second [1/s]", s.value("particle_steps_per_second", 0.0));
  c.emplace_back("steps", s.value("steps", 0.0));
  c.emplace_back("particles", s.value("particles_initial", 0.0));
  c.emplace_back("threads", s.value("threads", 0.0));
  c.emplace_back("neighbour_builds", s.value("neighbour_builds", 0.0));
  if (s.contains("time_step") && s["time_step"].is_object()) {  // dt against the models' limit
    c.emplace_back("dt [s]", s["time_step"].value("dt", NAN));
    c.emplace_back("dt_over_limit", s["time_step"].value("dt_over_limit", NAN));
  }
  if (s.contains("stages") && s["stages"].is_object())
    for (auto it = s["stages"].begin(); it != s["stages"].end(); ++it)
      if (it.value().is_object()) c.emplace_back("stage." + it.key() + " [s]", it.value().value("seconds", 0.0));
  return c;
}

struct Table {
  std::vector<std::string> cost_cols, obs_cols;
  std::vector<std::map<std::string, double>> cost;  // per variant
  std::vector<std::map<std::string, json>> obs;
  std::vector<std::map<std::string, Error>> err;
  std::map<std::string, bool> relative;  // per observable: error relative (else absolute)
};

template <class T>
void add_column(std::vector<std::string> &cols, const T &name) {
  if (std::find(cols.begin(), cols.end(), name) == cols.end()) cols.push_back(name);
}

Table make_table(const std::vector<Variant> &vs, const Variant *ref) {
  Table t;
  for (const Variant &v : vs) {
    std::map<std::string, double> c;
    for (const auto &[k, x] : cost_of(v)) {
      add_column(t.cost_cols, k);
      c[k] = x;
    }
    t.cost.push_back(std::move(c));
    std::vector<std::pair<std::string, json>> flat;
    if (!v.summary.is_null() && v.summary.contains("observables"))
      flatten(v.summary["observables"], "", flat);
    // the kernel's own headline objects (summary.json "liquid", the gas phase's, ...)
    if (v.summary.is_object())
      for (auto it = v.summary.begin(); it != v.summary.end(); ++it)
        if (it.value().is_object() && std::find(kNotObservables.begin(), kNotObservables.end(), it.key()) ==
                                          kNotObservables.end())
          flatten(it.value(), it.key(), flat);
    std::map<std::string, json> o;
    for (auto &[k, x] : flat) {
      add_column(t.obs_cols, k);
      o[k] = x;
    }
    t.obs.push_back(std::move(o));
  }
  const std::map<std::string, json> *r = nullptr;
  for (std::size_t k = 0; k < vs.size(); ++k)
    if (ref == &vs[k]) r = &t.obs[k];
  for (const auto &o : t.obs) {
    std::map<std::string, Error> e;
    if (r)
      for (const auto &[k, x] : o) {
        auto it = r->find(k);
        if (it == r->end()) continue;
        if (auto err = error_of(x, it->second)) {
          e[k] = *err;
          t.relative[k] = err->relative;
        }
      }
    t.err.push_back(std::move(e));
  }
  return t;
}

std::string role_of(const Variant &v, const Variant *ref, const Variant *def) {
  std::string r;
  if (&v == ref) r = "reference";
  if (&v == def) r += r.empty() ? "default" : "+default";
  return r;
}

std::string err_col(const Table &t, const std::string &obs) {
  auto it = t.relative.find(obs);
  return obs + (it == t.relative.end() || it->second ? " rel_err" : " abs_err");
}

std::string write_csv(const std::vector<Variant> &vs, const Table &t, const Variant *ref, const Variant *def) {
  // cells joined per row (appending "," + text trips GCC 12's false -Wrestrict)
  std::vector<std::string> head = {"variant", "group", "role", "status", "exit_code", "error"};
  for (const auto &c : t.cost_cols) head.push_back(csv_field(c));
  for (const auto &o : t.obs_cols) {
    head.push_back(csv_field(o));
    if (t.relative.count(o)) head.push_back(csv_field(err_col(t, o)));
  }
  std::string s = detail::join(head, ",") + "\n";
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const Variant &v = vs[k];
    std::vector<std::string> row = {csv_field(v.name),   csv_field(v.group),          role_of(v, ref, def),
                                    csv_field(v.status), std::to_string(v.exit_code), csv_field(v.error)};
    for (const auto &c : t.cost_cols) {
      auto it = t.cost[k].find(c);
      row.push_back(it == t.cost[k].end() ? std::string() : fmt(it->second));
    }
    for (const auto &o : t.obs_cols) {
      auto it = t.obs[k].find(o);
      row.push_back(it == t.obs[k].end() || it->second.is_array() ? std::string() : csv_field(value_cell(it->second)));
      if (t.relative.count(o)) {
        auto e = t.err[k].find(o);
        row.push_back(e == t.err[k].end() ? std::string() : fmt(e->second.value));
      }
    }
    s += detail::join(row, ",") + "\n";
  }
  return s;
}

std::string machine_text() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string cpu;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return std::string(host) + ", " + std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
         " cores" + (cpu.empty() ? "" : " (" + cpu + ")");
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return b;
}

struct StudyInfo {
  std::string file, scene, description, command, machine, started;
  int jobs = 1, threads = 1;
  double seconds = 0;
};

std::string write_md(const StudyInfo &info, const std::vector<Variant> &vs, const Table &t,
                     const Variant *ref, const Variant *def) {
  std::string s = "# Study " + fs::path(info.file).stem().string() + "\n\n";
  if (!info.description.empty()) s += info.description + "\n\n";
  s += "- study file: `" + info.file + "`, base scene: `" + info.scene + "`\n";
  s += "- command: `" + info.command + "`\n";
  s += "- machine: " + info.machine + "; " + std::to_string(info.jobs) + " run(s) at once, " +
       std::to_string(info.threads) + " thread(s) each\n";
  s += "- started ";
  s += info.started + ", " + fmt_short(info.seconds) + " s wall for the whole study\n";
  if (ref) s += "- errors are relative to the reference variant `" + ref->name + "` (absolute where its value is 0)\n";
  if (def) s += "- the default setting is variant `" + def->name + "`\n";
  s += "\n## Variants\n\n| variant | group | role | overrides | status |\n|:--|:--|:--|:--|:--|\n";
  for (const Variant &v : vs)
    s += "| " + md_cell(v.name) + " | " + md_cell(v.group) + " | " + role_of(v, ref, def) + " | " +
         md_cell(v.ov.text()) + " | " + md_cell(v.status + (v.error.empty() ? "" : ": " + v.error)) + " |\n";

  s += "\n## Cost\n\nwall = the time loop (summary.json wall_seconds); run = the whole process; cpu = its "
       "user + system time (start-up included; on a shared machine the steadier figure); stage times are "
       "thread-seconds.\n\n| variant |";
  std::string rule = "|:--|";
  for (const auto &c : t.cost_cols) {
    s += " ";
    s += md_cell(c) + " |";
    rule += "--:|";
  }
  if (ref) {
    s += " cost / reference |";
    rule += "--:|";
  }
  s += "\n" + rule + "\n";
  const std::string wps = "wall_per_simulated_second [s/s]";
  std::optional<double> ref_cost;
  for (std::size_t k = 0; k < vs.size(); ++k)
    if (&vs[k] == ref && t.cost[k].count(wps)) ref_cost = t.cost[k].at(wps);
  for (std::size_t k = 0; k < vs.size(); ++k) {
    s += "| ";
    s += md_cell(vs[k].name) + " |";
    for (const auto &c : t.cost_cols) {
      auto it = t.cost[k].find(c);
      s += " ";
      s += (it == t.cost[k].end() ? std::string("-") : fmt_short(it->second)) + " |";
    }
    if (ref) {
      auto it = t.cost[k].find(wps);
      s += " ";
      s += (it != t.cost[k].end() && ref_cost && *ref_cost > 0 ? fmt_short(it->second / *ref_cost) : std::string("-")) + " |";
    }
    s += "\n";
  }

  s += "\n## Observables\n\n";
  if (t.obs_cols.empty()) {
    s += "No run reported observables (the scene has no analysis model with headline numbers).\n";
    return s;
  }
  if (ref) s += "Each cell: value (error against `" + ref->name + "`; relative unless marked abs).\n\n";
  s += "| observable |";
  rule = "|:--|";
  for (const Variant &v : vs) {
    s += " ";
    s += md_cell(v.name) + " |";
    rule += "--:|";
  }
  s += "\n" + rule + "\n";
  for (const auto &o : t.obs_cols) {
    s += "| ";
    s += md_cell(o) + " |";
    for (std::size_t k = 0; k < vs.size(); ++k) {
      auto it = t.obs[k].find(o);
      std::string cell = it == t.obs[k].end() ? "-" : value_cell(it->second);
      if (auto e = t.err[k].find(o); e != t.err[k].end() && &vs[k] != ref) {
        char b[48];
        if (e->second.relative) std::snprintf(b, sizeof b, " (%+.3g %%)", 100 * e->second.value);
        else std::snprintf(b, sizeof b, " (abs %+.3g)", e->second.value);
        cell += b;
      }
      s += " ";
      s += md_cell(cell) + " |";
    }
    s += "\n";
  }
  return s;
}

json write_json(const StudyInfo &info, const std::vector<Variant> &vs, const Table &t,
                const Variant *ref, const Variant *def) {
  json j = {{"study", info.file},     {"scene", info.scene},     {"description", info.description},
            {"command", info.command}, {"machine", info.machine}, {"started", info.started},
            {"jobs", info.jobs},       {"threads", info.threads}, {"wall_seconds", info.seconds},
            {"reference", ref ? json(ref->name) : json(nullptr)},
            {"default", def ? json(def->name) : json(nullptr)}};
  json arr = json::array();
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const Variant &v = vs[k];
    json e = {{"name", v.name},       {"group", v.group},          {"origin", v.origin},
              {"description", v.description}, {"set", v.ov.set},  {"unset", v.ov.unset},
              {"dir", v.dir.string()}, {"status", v.status},       {"exit_code", v.exit_code},
              {"error", v.error}};
    json cost = json::object(), obs = json::object(), err = json::object();
    for (const auto &[c, x] : t.cost[k]) cost[c] = std::isfinite(x) ? json(x) : json(nullptr);
    for (const auto &[o, x] : t.obs[k]) obs[o] = x;
    for (const auto &[o, x] : t.err[k]) err[o] = x.value;
    e["cost"] = cost;
    e["observables"] = obs;
    e["errors"] = err;
    arr.push_back(std::move(e));
  }
  j["variants"] = std::move(arr);
  return j;
}

// tools/compare_runs.py (the diagnostics engineer's overlay plots): WETBED_TOOLS_DIR, then
// the source tree's tools/, then <prefix>/share/wetbed/tools next to the installed CLI.
std::optional<fs::path> find_tool(const std::string &name, const fs::path &exe) {
  std::vector<fs::path> dirs;
  if (const char *e = std::getenv("WETBED_TOOLS_DIR"); e && *e) dirs.emplace_back(e);
#ifdef WETBED_SOURCE_TOOLS_DIR
  dirs.emplace_back(WETBED_SOURCE_TOOLS_DIR);
#endif
  dirs.push_back(exe.parent_path().parent_path() / "share" / "wetbed" / "tools");
  for (const auto &d : dirs)
    if (fs::is_regular_file(d / name)) return d / name;
  return std::nullopt;
}

}  // namespace

int run_study(const std::string &study_file, const StudyOptions &opt) {
  const auto t_study = std::chrono::steady_clock::now();
  const json root_json = read_json_file(study_file);
  std::vector<Issue> issues;
  Checker c(issues);
  StudyReader rd(issues);
  Obj root = c.object(&root_json, "", kStudyKeys);
  if (!root) throw InputError(std::move(issues));
  if (const json *v = root.get("schema_version")) {
    auto n = c.integer(*v, root.at("schema_version"));
    if (n && *n != 1) c.error(root.at("schema_version"), v, "this wetbed reads study schema_version 1");
  }
  const std::string description = rd.text(root, "description");
  const fs::path study_dir = fs::absolute(study_file).parent_path();
  fs::path scene_path;
  json base;
  if (auto s = c.string(root, "scene")) {
    scene_path = fs::path(*s).is_relative() ? (study_dir / *s).lexically_normal() : fs::path(*s);
    try {
      base = read_json_file(scene_path.string());
    } catch (const InputError &e) {
      add_prefixed(issues, e.issues(), root.at("scene"));
    }
  }
  Overrides common = rd.overrides(root);
  Overrides cli;
  cli.set = opt.sets;

  // ---- the variants: explicit, then product, then sweeps around the base ----
  std::vector<Variant> vs;
  if (const json *arr = c.array(root.get("variants"), root.at("variants")))
    for (std::size_t k = 0; k < arr->size(); ++k) {
      const std::string at = path_index(root.at("variants"), k);
      Obj o = c.object(&(*arr)[k], at, kVariantKeys);
      if (!o) continue;
      Variant v;
      v.name = rd.text(o, "name");
      v.group = rd.text(o, "group");
      v.description = rd.text(o, "description");
      v.origin = at;
      v.ov = rd.overrides(o);
      if (const std::string why = name_problem(v.name); !why.empty() && o.has("name"))
        c.error(o.at("name"), o.get("name"), why);
      vs.push_back(std::move(v));
    }
  const auto product = rd.axes(root, "product");
  if (!product.empty()) {
    std::vector<std::size_t> idx(product.size(), 0);
    bool empty_axis = false;
    for (const auto &a : product) empty_axis = empty_axis || a.levels.empty();
    while (!empty_axis) {
      Variant v;
      v.origin = "product";
      for (std::size_t a = 0; a < product.size(); ++a) {
        const auto &lev = product[a].levels[idx[a]];
        v.name += (a ? "_" : "") + lev.label;
        v.ov.append(lev.ov);
      }
      vs.push_back(std::move(v));
      std::size_t a = product.size();
      while (a > 0 && ++idx[a - 1] == product[a - 1].levels.size()) idx[--a] = 0;
      if (a == 0) break;
    }
  }
  const auto sweep = rd.axes(root, "sweep");
  if (!sweep.empty()) {
    json probe = base;  // the base as every variant sees it, to skip sweep points equal to it
    std::vector<Issue> ignored;
    apply(probe, common, ignored);
    apply_overrides(probe, cli.set, ignored);
    const bool has_base = std::any_of(vs.begin(), vs.end(), [](const Variant &v) { return v.name == "base"; });
    if (!has_base) {
      Variant b;
      b.name = "base";
      b.origin = "sweep (the base scene)";
      vs.insert(vs.begin(), std::move(b));
    }
    for (const auto &a : sweep)
      for (const auto &lev : a.levels) {
        if (!lev.path.empty())
          if (const json *now = value_at(probe, lev.path); now && *now == lev.value) continue;
        Variant v;
        v.name = lev.label;
        v.group = a.name;
        v.origin = a.origin;
        v.ov = lev.ov;
        vs.push_back(std::move(v));
      }
  }
  if (vs.empty() && root)
    c.error("variants", nullptr, "the study has no variants: give \"variants\", \"product\" or \"sweep\"");
  std::map<std::string, std::string> seen;
  std::vector<std::string> names;
  for (const Variant &v : vs) {
    names.push_back(v.name);
    if (auto [it, fresh] = seen.emplace(v.name, v.origin); !fresh)
      c.error(v.origin, nullptr, "variant name '" + v.name + "' is used twice (also by " + it->second + ")");
  }
  auto pick = [&](std::string_view key) -> const Variant * {
    auto n = c.string(root, key);
    if (!n) return nullptr;
    for (const Variant &v : vs)
      if (v.name == *n) return &v;
    c.error(root.at(key), root.get(key),
            "no variant is named '" + *n + "'" + detail::suggestion(*n, names) + " Variants: " + detail::join(names));
    return nullptr;
  };
  const Variant *ref = pick("reference");
  const Variant *def = root.has("default") ? pick("default") : nullptr;
  if (!root.has("default"))
    for (const Variant &v : vs)
      if (v.name == "base") def = &v;
  const std::optional<std::int64_t> file_jobs = c.integer(root, "jobs", Bound{1, 4096});
  const std::optional<std::int64_t> file_threads = c.integer(root, "threads", Bound{1, 4096});
  if (!issues.empty()) throw InputError(std::move(issues));

  // ---- --only: a subset of the variants (the others are not built, validated or run) ----
  if (!opt.only.empty()) {
    for (const auto &n : opt.only)
      if (std::find(names.begin(), names.end(), n) == names.end())
        issues.push_back({"", n, "--only: no variant is named '" + n + "'" + detail::suggestion(n, names) +
                                     " Variants: " + detail::join(names)});
    if (!issues.empty()) throw InputError(std::move(issues));
    const std::string ref_name = ref ? ref->name : "", def_name = def ? def->name : "";
    std::erase_if(vs, [&](const Variant &v) {
      return std::find(opt.only.begin(), opt.only.end(), v.name) == opt.only.end();
    });
    ref = def = nullptr;
    for (const Variant &v : vs) {
      if (v.name == ref_name) ref = &v;
      if (v.name == def_name) def = &v;
    }
    if (!ref_name.empty() && !ref)
      spdlog::warn("--only leaves out the reference variant '{}': the table has no errors", ref_name);
  }

  // ---- every variant's scene, validated before anything runs ----
  PluginRegistry reg;
  {
    json b = base;
    std::vector<Issue> found;
    apply(b, common, found);
    apply_overrides(b, cli.set, found);
    try {
      load_scene_json(b, scene_path.string(), reg, std::move(found));
    } catch (const InputError &e) {
      std::vector<Issue> all;
      add_prefixed(all, e.issues(), "base scene " + scene_path.string() + " with the study's set/unset");
      throw InputError(std::move(all));
    }
  }
  for (Variant &v : vs) {
    v.scene = base;
    std::vector<Issue> found;
    apply(v.scene, common, found);
    apply(v.scene, v.ov, found);
    apply_overrides(v.scene, cli.set, found);
    try {
      load_scene_json(v.scene, scene_path.string(), reg, std::move(found));
    } catch (const InputError &e) {
      add_prefixed(issues, e.issues(), variant_prefix(v));
    }
  }
  if (!issues.empty()) throw InputError(std::move(issues));

  if (opt.print) {
    for (const Variant &v : vs)
      std::printf("%-28s %-10s %s\n", v.name.c_str(), v.group.c_str(), v.ov.text().c_str());
    std::printf("%zu variant(s)%s%s\n", vs.size(), ref ? (", reference " + ref->name).c_str() : "",
                def ? (", default " + def->name).c_str() : "");
    return kExitOk;
  }

  // ---- folders ----
  const fs::path out = fs::absolute(opt.out.empty() ? fs::path("out") / fs::path(study_file).stem()
                                                    : fs::path(opt.out));
  if (opt.keep_completed && opt.overwrite)
    throw InputError("--keep-completed keeps earlier runs and --overwrite replaces them: give one of the two");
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
  for (const auto &d : taken) fs::remove_all(d);  // nothing stale may reach the table
  fs::create_directories(out);
  for (const Variant &v : vs) {
    if (v.kept) continue;
    fs::create_directories(v.dir);
    write_file_atomic((v.dir / "scene.json").string(), v.scene.dump(2) + "\n");
  }

  // ---- run: `jobs` variants at once, `threads` each ----
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(file_jobs.value_or(1));
  jobs = std::max(1, std::min(jobs, static_cast<int>(vs.size())));
  const int threads =
      opt.threads > 0 ? opt.threads : static_cast<int>(file_threads.value_or(std::max(1, cores / jobs)));
  if (jobs * threads > cores)
    spdlog::warn("{} runs x {} threads exceed the {} cores: the runs slow each other and their costs are not comparable",
                 jobs, threads, cores);
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  StudyInfo info{fs::absolute(study_file).string(), scene_path.string(), description, "", machine_text(),
                 utc_now(), jobs, threads, 0};
  info.command = "wetbed study " + study_file;
  for (const auto &s : opt.sets) info.command += " --set " + s;
  if (!opt.out.empty()) info.command += " --out " + opt.out;
  info.command += " --jobs " + std::to_string(jobs) + " --threads " + std::to_string(threads);
  if (!opt.only.empty()) info.command += " --only " + detail::join(opt.only, ",");
  if (!opt.quiet)
    std::printf("study %s: %zu variant(s), %d at once, %d thread(s) each -> %s\n", study_file.c_str(), vs.size(),
                jobs, threads, out.string().c_str());
  std::fflush(stdout);

  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print_mutex;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < vs.size();) {
      Variant &v = vs[k];
      if (v.kept) {
        const std::size_t n = ++done;
        if (opt.quiet) continue;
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
      if (opt.quiet) continue;
      std::lock_guard<std::mutex> lock(print_mutex);
      std::string extra;
      if (!v.summary.is_null() && v.summary.value("simulated_time", 0.0) > 0)
        extra = ", " + fmt_short(v.summary.value("wall_seconds", 0.0) / v.summary["simulated_time"].get<double>()) +
                " s wall per simulated s";
      std::printf("  [%zu/%zu] %s: %s in %.3g s%s%s\n", n, vs.size(), v.name.c_str(), v.status.c_str(),
                  v.run_seconds, extra.c_str(), v.error.empty() ? "" : (" — " + v.error).c_str());
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < jobs; ++w) pool.emplace_back(worker);
  for (auto &t : pool) t.join();

  // ---- tables ----
  info.seconds = seconds_since(t_study);
  const Table table = make_table(vs, ref);
  write_file_atomic((out / "study.csv").string(), write_csv(vs, table, ref, def));
  write_file_atomic((out / "study.md").string(), write_md(info, vs, table, ref, def));
  write_file_atomic((out / "study.json").string(), write_json(info, vs, table, ref, def).dump(2) + "\n");

  std::size_t failed = 0;
  std::vector<std::string> completed;
  for (const Variant &v : vs) {
    if (v.summary.is_null()) ++failed;
    else completed.push_back(v.dir.string());
  }
  if (auto tool = find_tool("compare_runs.py", exe); tool && completed.size() >= 2) {
    // the tools need matplotlib: Debian's python3 (tools/debian-packages.txt) unless told
    const char *py_env = std::getenv("WETBED_PYTHON");
    const std::string python = py_env && *py_env ? py_env : fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    std::vector<std::string> args{python, tool->string(), "--out", (out / "compare").string()};
    args.insert(args.end(), completed.begin(), completed.end());
    try {
      const int st = spawn_wait(args, out / "compare.log", true);
      if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        spdlog::warn("{} failed (see {}); the study's own tables are complete", tool->string(),
                     (out / "compare.log").string());
    } catch (const std::exception &e) {
      spdlog::warn("{}: {}", tool->string(), e.what());
    }
  }
  if (!opt.quiet)
    std::printf("%zu of %zu variant(s) completed in %.3g s; table: %s\n", vs.size() - failed, vs.size(),
                info.seconds, (out / "study.md").string().c_str());
  return failed ? kExitRuntime : kExitOk;
}

}  // namespace wetbed
