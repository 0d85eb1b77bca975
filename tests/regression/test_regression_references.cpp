// Stored regression references (tests/regression/<case>/{scene.json,reference.json}, see
// README.md there): each case runs with the built `wetbed` on one thread, its observables
// are extracted (summary observables, liquid and gas bookkeeping, the final energy, bridge
// and pressure-drop rows, particle positions and velocity statistics from the trajectory)
// and compared with reference.json under the tolerance stated there for each quantity.
// WETBED_REGENERATE_REFERENCES=1 rewrites reference.json from the current build instead.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Observables = std::map<std::string, double>;

const fs::path kCasesDir = fs::path(WETBED_SOURCE_DIR) / "tests" / "regression";

// The case folders CMake found (a folder with a scene.json); a comma-separated list.
std::vector<std::string> compiled_cases() {
  std::vector<std::string> v;
  std::stringstream in(WB_REGRESSION_CASES);
  for (std::string c; std::getline(in, c, ',');)
    if (!c.empty()) v.push_back(c);
  return v;
}

// ---- extraction --------------------------------------------------------------------------

void numeric_leaves(const nlohmann::json &j, const std::string &prefix, Observables &out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) numeric_leaves(it.value(), prefix + "." + it.key(), out);
  } else if (j.is_number()) {  // (booleans and strings, e.g. a spectrum method, are settings)
    out[prefix] = j.get<double>();
  }
}

// The last row of a CSV, by column name without its "[unit]".
std::map<std::string, double> last_row(const fs::path &p) {
  const wbtest::Csv c = wbtest::read_csv(p);
  if (c.rows.empty()) throw std::runtime_error(p.string() + " has no rows");
  std::map<std::string, double> row;
  for (std::size_t k = 0; k < c.header.size(); ++k)
    row[c.header[k].substr(0, c.header[k].find(' '))] = c.rows.back()[k];
  return row;
}

void final_row(const fs::path &p, const std::string &prefix, const std::vector<std::string> &cols,
               Observables &out) {
  if (!fs::exists(p)) return;
  const auto row = last_row(p);
  for (const auto &c : cols) out[prefix + c] = row.at(c);
}

// Positions of the first, middle and last sampled particle at the final sample, and the
// velocity statistics of all sampled particles there.
void trajectory_observables(const fs::path &p, Observables &out) {
  if (!fs::exists(p)) return;
  const auto traj = wbtest::read_trajectory(p);
  if (traj.empty()) return;
  std::vector<std::uint64_t> ids;
  for (const auto &[id, samples] : traj) ids.push_back(id);
  for (std::uint64_t id : {ids.front(), ids[ids.size() / 2], ids.back()}) {
    const wbtest::Sample &s = traj.at(id).back();
    out["trajectory.final.id" + std::to_string(id) + ".x"] = s.x;
    out["trajectory.final.id" + std::to_string(id) + ".z"] = s.z;
  }
  // (no mean vx: the beds are symmetric about x, its mean is round-off-level noise)
  double vz = 0, v2 = 0, vmax = 0, z = 0;
  for (const auto &[id, samples] : traj) {
    const wbtest::Sample &s = samples.back();
    const double speed2 = s.vx * s.vx + s.vy * s.vy + s.vz * s.vz;
    vz += s.vz, v2 += speed2, z += s.z;
    vmax = std::max(vmax, std::sqrt(speed2));
  }
  const double n = static_cast<double>(traj.size());
  out["trajectory.final.mean_vz"] = vz / n;
  out["trajectory.final.rms_speed"] = std::sqrt(v2 / n);
  out["trajectory.final.max_speed"] = vmax;
  out["trajectory.final.mean_z"] = z / n;
}

Observables extract(const fs::path &dir) {
  Observables out;
  const nlohmann::json s = wbtest::read_json(dir / "summary.json");
  numeric_leaves(s.at("observables"), "summary.observables", out);
  for (const char *k : {"particles", "particles_removed", "steps", "neighbour_builds"})
    out[std::string("summary.") + k] = s.at(k).get<double>();
  if (s.contains("liquid")) numeric_leaves(s["liquid"], "summary.liquid", out);
  if (s.contains("fluid")) {
    out["summary.fluid.gas_steps"] = s["fluid"].at("gas_steps").get<double>();
    out["summary.fluid.cfl_max"] = s["fluid"].at("cfl_max").get<double>();
  }
  final_row(dir / "energy.csv", "energy_csv.final.",
            {"kinetic", "rotational", "potential", "elastic", "total", "dissipated"}, out);
  final_row(dir / "bridges.csv", "bridges_csv.final.",
            {"bridges", "wall_bridges", "liquid_bridges", "liquid_films", "liquid_total", "coordination"},
            out);
  final_row(dir / "pressure_drop.csv", "pressure_drop_csv.final.", {"dp", "p_low", "p_high"}, out);
  trajectory_observables(dir / "trajectory.csv", out);
  return out;
}

// ---- tolerances --------------------------------------------------------------------------

struct Tolerance {
  double rel = 0, abs = 0;
  std::string why;
};

bool ends_with(const std::string &s, const std::string &tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Quantities the scene or a conservation law fixes, whatever the order of round-off: their
// tolerance is stated here, not measured. Every other quantity follows the particles'
// trajectories, which a DEM run amplifies from round-off to percents within 0.1 s (a bed of
// colliding beads is chaotic); its tolerance is measured at regeneration (chaotic_tolerance).
std::optional<Tolerance> fixed_tolerance(const std::string &q) {
  // integer bookkeeping set by the scene: any change is a change of behaviour
  for (const char *k :
       {"summary.particles", "summary.particles_removed", "summary.steps", "summary.fluid.gas_steps"})
    if (q == k) return Tolerance{0, 0, "fixed by the scene (particle count, steps): exact"};
  if (ends_with(q, ".samples"))
    return Tolerance{0, 0, "the number of analysis samples is fixed by the schedule: exact"};
  // the initial state and what conservation keeps equal to it: round-off only
  if (ends_with(q, "initial_total") || ends_with(q, "liquid_initial") || q == "summary.liquid.initial" ||
      q == "bridges_csv.final.liquid_total" || q == "summary.liquid.removed")
    return Tolerance{1e-12, 0, "set by the initial state (and liquid conservation): round-off only"};
  // pressure-drop record settings: the grid and the schedule
  for (const char *k : {".z_low", ".z_high", ".record_length", ".frequency_resolution"})
    if (ends_with(q, k)) return Tolerance{1e-12, 0, "set by the gas grid and the sampling schedule"};
  // the conservation error is round-off itself: bounded, not compared
  if (ends_with(q, "conservation_error"))
    return Tolerance{0, 1e-12, "round-off of the liquid bookkeeping: must stay below 1e-12 absolute"};
  return std::nullopt;
}

// A trajectory-borne quantity: 4x the largest relative change a round-off perturbation
// (the same run on 2, 3 and 4 threads: other summation orders) caused, at least 1e-6. 4x:
// three perturbed runs sample the spread of a chaotic quantity, not its maximum; 1e-6: a
// quantity that moved less still meets other compilers' and libm's round-off. A quantity
// that round-off moves by more than kMaxSpread tells nothing and is left out (listed under
// "omitted" in reference.json with its spread).
constexpr double kMaxSpread = 0.25;
Tolerance chaotic_tolerance(double spread) {
  const double t = std::max(4.0 * spread, 1e-6);
  const int exponent = static_cast<int>(std::floor(std::log10(t)));
  const int digit = static_cast<int>(std::ceil(t / std::pow(10.0, exponent) - 1e-9));  // rounded up
  // (through the decimal text, so that 3e-1 is stored as 0.3, not 0.30000000000000004)
  const double rel = std::stod(std::to_string(digit) + "e" + std::to_string(exponent));
  char why[200];
  std::snprintf(
      why, sizeof why,
      "trajectory-borne (chaotic): 2-4 threads instead of 1 moved it by up to %.2g relative; 4x that, "
      "at least 1e-6",
      spread);
  return Tolerance{rel, 0, why};
}

// ---- the reference file ------------------------------------------------------------------

struct Reference {
  std::map<std::string, std::pair<double, Tolerance>> quantities;
  std::map<std::string, std::string> omitted;  // too chaotic to compare: why
};

Reference read_reference(const fs::path &p) {
  const nlohmann::json j = wbtest::read_json(p);
  Reference r;
  for (auto it = j.at("quantities").begin(); it != j.at("quantities").end(); ++it) {
    const auto &q = it.value();
    r.quantities[it.key()] = {
        q.at("value").get<double>(),
        Tolerance{q.at("rel_tol").get<double>(), q.value("abs_tol", 0.0), q.value("why", "")}};
  }
  if (j.contains("omitted"))
    for (auto it = j["omitted"].begin(); it != j["omitted"].end(); ++it) r.omitted[it.key()] = it.value();
  return r;
}

void write_reference(const fs::path &p, const std::string &name, const Reference &r) {
  nlohmann::ordered_json j;
  j["about"] = "Stored regression reference of tests/regression/" + name +
               "/scene.json, run with `wetbed run scene.json --threads 1`; passes when "
               "|value - reference| <= rel_tol |reference| + abs_tol for every quantity. Written by "
               "WETBED_REGENERATE_REFERENCES=1 (tests/regression/README.md); do not edit values by hand.";
  j["threads"] = 1;
  nlohmann::ordered_json q = nlohmann::ordered_json::object();
  for (const auto &[k, v] : r.quantities) {
    nlohmann::ordered_json e;
    e["value"] = v.first;
    e["rel_tol"] = v.second.rel;
    if (v.second.abs > 0) e["abs_tol"] = v.second.abs;
    e["why"] = v.second.why;
    q[k] = e;
  }
  j["quantities"] = q;
  j["omitted"] = r.omitted;
  std::ofstream(p) << j.dump(2) << "\n";
}

wbtest::RunResult run_case(const std::string &name, int threads) {
  return wbtest::run_scene((kCasesDir / name / "scene.json").string(),
                           "regression_" + name + "_t" + std::to_string(threads), {},
                           {"--threads", std::to_string(threads)});
}

bool regenerate_requested() {
  const char *v = std::getenv("WETBED_REGENERATE_REFERENCES");
  return v && std::string(v) == "1";
}

// Runs the case on 1 thread (the values) and on 2-4 threads (the spread of each quantity
// under round-off), and writes reference.json.
void regenerate(const std::string &name) {
  const auto base = run_case(name, 1);
  ASSERT_EQ(base.exit_code, 0) << base.output;
  const Observables values = extract(base.dir);
  std::map<std::string, double> spread;
  for (int threads : {2, 3, 4}) {
    const auto r = run_case(name, threads);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const Observables other = extract(r.dir);
    for (const auto &[k, v] : values) {
      const double d = std::abs(other.at(k) - v);
      spread[k] = std::max(spread[k], v != 0 ? d / std::abs(v) : (d == 0 ? 0.0 : HUGE_VAL));
    }
  }
  Reference ref;
  for (const auto &[k, v] : values) {
    const auto fixed = fixed_tolerance(k);
    if (!fixed && !(spread.at(k) <= kMaxSpread)) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "2-4 threads instead of 1 moved it by %.2g relative (> %.2g): too chaotic to compare",
                    spread.at(k), kMaxSpread);
      ref.omitted[k] = why;
      continue;
    }
    ref.quantities[k] = {v, fixed ? *fixed : chaotic_tolerance(spread.at(k))};
  }
  write_reference(kCasesDir / name / "reference.json", name, ref);
  std::printf("regenerated %s (%zu quantities)\n", (kCasesDir / name / "reference.json").c_str(),
              values.size());
}

class StoredReference : public ::testing::TestWithParam<std::string> {};

TEST_P(StoredReference, MatchesTheCurrentBuild) {
  const std::string name = GetParam();
  if (regenerate_requested()) {
    regenerate(name);
    return;
  }
  const fs::path ref_path = kCasesDir / name / "reference.json";
  ASSERT_TRUE(fs::exists(ref_path)) << ref_path << " is missing: run with WETBED_REGENERATE_REFERENCES=1";
  const Reference ref = read_reference(ref_path);
  const auto r = run_case(name, 1);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Observables got = extract(r.dir);
  for (const auto &[k, want] : ref.quantities) {
    const auto it = got.find(k);
    if (it == got.end()) {
      ADD_FAILURE() << name << ": the run no longer gives " << k;
      continue;
    }
    const Tolerance &t = want.second;
    EXPECT_LE(std::abs(it->second - want.first), t.rel * std::abs(want.first) + t.abs)
        << name << ": " << k << " = " << wbtest::num(it->second) << ", reference " << wbtest::num(want.first)
        << " (rel_tol " << t.rel << ", abs_tol " << t.abs << ": " << t.why << ")";
  }
  for (const auto &[k, v] : got)
    if (!ref.quantities.count(k) && !ref.omitted.count(k))
      ADD_FAILURE() << name << ": " << k
                    << " has no stored reference (regenerate: tests/regression/README.md)";
}

INSTANTIATE_TEST_SUITE_P(Regression, StoredReference, ::testing::ValuesIn(compiled_cases()),
                         [](const auto &p) { return p.param; });

TEST(StoredReferences, EveryCaseFolderIsRunAndComplete) {
  // A case folder added after configuring is not among the compiled cases until CMake runs
  // again (it globs at configure time): that must fail, not skip the new case.
  const std::vector<std::string> compiled = compiled_cases();
  std::size_t found = 0;
  for (const auto &e : fs::directory_iterator(kCasesDir)) {
    if (!e.is_directory() || !fs::exists(e.path() / "scene.json")) continue;
    ++found;
    const std::string name = e.path().filename().string();
    EXPECT_NE(std::find(compiled.begin(), compiled.end(), name), compiled.end())
        << name << " is not among the compiled cases: re-run CMake";
    EXPECT_TRUE(fs::exists(e.path() / "reference.json")) << name << ": no reference.json";
  }
  EXPECT_GE(found, 3u) << "the dry, wet and spout cases";
}

TEST(StoredReferences, TolerancesAreStatedAndSensible) {
  // Every quantity carries a tolerance with its reason; none is looser than 4 kMaxSpread
  // rounded up (100 %; a quantity that chaotic is omitted at regeneration).
  for (const auto &name : compiled_cases()) {
    const fs::path p = kCasesDir / name / "reference.json";
    if (!fs::exists(p)) continue;  // reported by EveryCaseFolderIsRunAndComplete
    for (const auto &[k, v] : read_reference(p).quantities) {
      EXPECT_FALSE(v.second.why.empty()) << name << ": " << k;
      EXPECT_LE(v.second.rel, 1.0) << name << ": " << k;
      EXPECT_GE(v.second.rel, 0.0) << name << ": " << k;
    }
  }
  EXPECT_EQ(fixed_tolerance("summary.steps")->rel, 0.0);
  EXPECT_EQ(chaotic_tolerance(0.0).rel, 1e-6);
  EXPECT_DOUBLE_EQ(chaotic_tolerance(0.012).rel, 0.05);
}

}  // namespace
