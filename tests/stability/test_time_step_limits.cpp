// The coupling's entries of the start-up time-step check (simulation.cpp coupling_limits):
// gas CFL, particle relaxation time and, with explicit coupling, the gas relaxation time.
// Each appears in summary.json time_step.limits; a scene over one exits 2 naming it unless
// time.allow_unstable; the shipped scenes with a fluid are within all of them.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kD = 3e-3, kRho = 2505, kMu = 1.8e-5, kRhoG = 1.2;

// A 40 x 10 mm column of beads with a jet of `jet` m/s through 10 mm cells, gas every
// `every` steps of 2e-5 s; one step is enough for the check.
json column(double jet, int every, const std::string &coupling = "semi_implicit") {
  return {{"schema_version", 1},
          {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.0099, 0.12}}}},
          {"time", {{"dt", 2e-5}, {"end", 2e-5}}},
          {"materials", {{"glass", {{"density", kRho}, {"diameter", kD}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "lattice"},
             {"spacing", 3.05e-3},
             {"region", {{"lo", {0, 0, 0}}, {"hi", {0.04, 0.0099, 0.03}}}}}}},
          {"walls", "box"},
          {"fluid",
           {{"cells", {4, 1, 12}},
            {"density", kRhoG},
            {"viscosity", kMu},
            {"every", every},
            {"coupling", coupling},
            {"boundaries",
             {{"z_min", json::array({{{"x", {0, 0.015}}, {"velocity", 0.5}},
                                     {{"x", {0.015, 0.025}}, {"velocity", jet}},
                                     {{"x", {0.025, 0.04}}, {"velocity", 0.5}}})},
              {"z_max", "pressure_outlet"}}}}},
          {"effects",
           {{"contact",
             {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
              {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}},
            {"drag", {{"model", "beetstra"}}}}}};
}

struct RunResult {
  wbtest::CommandResult r;
  fs::path out;
  json time_step;  // summary.json time_step, when the run completed
};

RunResult run_scene(const json &scene, const std::string &tag) {
  const auto dir = wbtest::fresh_dir(tag);
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << scene.dump(2);
  RunResult R{
      wbtest::run_wetbed({"run", (dir / "scene.json").string(), "--out", (dir / "out").string(), "--quiet"}),
      dir / "out", json()};
  if (fs::exists(R.out / "summary.json"))
    R.time_step = wbtest::read_json(R.out / "summary.json").at("time_step");
  return R;
}

const json *limit(const json &time_step, const std::string &model) {
  for (const auto &l : time_step.at("limits"))
    if (l.at("stage") == "fluid" && l.at("model") == model) return &l;
  return nullptr;
}

// Over the limit `model`: exit 2 naming it and its rule; with time.allow_unstable the
// run goes on and summary.json says it is over.
void expect_refused_then_allowed(json scene, const std::string &model, const std::string &rule_words,
                                 const std::string &tag) {
  const RunResult over = run_scene(scene, tag);
  EXPECT_EQ(over.r.exit_code, 2) << over.r.output;
  EXPECT_NE(over.r.output.find("time.dt"), std::string::npos) << over.r.output;
  EXPECT_NE(over.r.output.find("fluid " + model), std::string::npos) << over.r.output;
  EXPECT_NE(over.r.output.find(rule_words), std::string::npos) << over.r.output;
  EXPECT_FALSE(fs::exists(over.out / "summary.json"));
  scene["time"]["allow_unstable"] = true;
  const RunResult allowed = run_scene(scene, tag + "_allowed");
  ASSERT_EQ(allowed.r.exit_code, 0) << allowed.r.output;
  EXPECT_EQ(allowed.time_step.at("within_limit"), false);
  EXPECT_EQ(allowed.time_step.at("limited_by"), "fluid " + model);
}

// CFL = u * every * dt / dx: 30 m/s, 2e-5 s, 9.9 mm cells (the y cell is the smallest):
// every 30 gives 1.82, within the limit of 5; every 90 gives 5.45, over it: the scene
// check refuses it (exit 2, fluid.every), and with time.allow_unstable the run goes on
// and time_step names gas_cfl as the limit it is over.
TEST(TimeStepLimits, GasCflOverTheLimitExitsTwoNamingIt) {
  const RunResult ok = run_scene(column(30, 30), "dt_cfl_ok");
  ASSERT_EQ(ok.r.exit_code, 0) << ok.r.output;
  const json *l = limit(ok.time_step, "gas_cfl");
  ASSERT_NE(l, nullptr) << ok.time_step.dump(2);
  // time scale = dx_min / u_max, dt_limit = 5 dx_min / (u_max every)
  EXPECT_NEAR(l->at("time_scale").get<double>(), 0.0099 / 30, 1e-15);
  EXPECT_NEAR(l->at("dt_limit").get<double>(), 5 * 0.0099 / (30 * 30.0), 1e-15);
  EXPECT_EQ(ok.time_step.at("within_limit"), true) << ok.time_step.dump(2);
  json over = column(30, 90);
  const RunResult refused = run_scene(over, "dt_cfl_over");
  EXPECT_EQ(refused.r.exit_code, 2) << refused.r.output;
  EXPECT_NE(refused.r.output.find("fluid.every"), std::string::npos) << refused.r.output;
  EXPECT_NE(refused.r.output.find("CFL > 5"), std::string::npos) << refused.r.output;
  over["time"]["allow_unstable"] = true;
  const RunResult allowed = run_scene(over, "dt_cfl_allowed");
  ASSERT_EQ(allowed.r.exit_code, 0) << allowed.r.output;
  EXPECT_EQ(allowed.time_step.at("within_limit"), false);
  EXPECT_EQ(allowed.time_step.at("limited_by"), "fluid gas_cfl");
  EXPECT_NEAR(allowed.time_step.at("dt_over_limit").get<double>(), 30 * 90 * 2e-5 / 0.0099 / 5, 1e-12);
}

// tau_p = m / K, K = 3 pi mu d eps f_hat, at eps 0.4 and slip u_max / eps, f_hat from the
// closure itself (wetbed eval): the limit is max_drag_relaxation * tau_p per gas step. A
// guard of 1e-4 brings it below dt_gas = 5 * 2e-5 s.
TEST(TimeStepLimits, ParticleRelaxationTimeFromTheClosureAndOverItExitsTwo) {
  const double eps = 0.4, slip = 30 / eps, re = kRhoG * eps * kD * slip / kMu;
  const auto ev = wbtest::run_wetbed(
      {"eval", "drag", "beetstra", "--set", "eps=" + wbtest::num(eps), "--set", "re=" + wbtest::num(re)});
  ASSERT_EQ(ev.exit_code, 0) << ev.output;
  const double f_hat = json::parse(ev.output.substr(ev.output.find('{'))).at("f_hat").get<double>();
  const double m = kRho * std::numbers::pi / 6 * kD * kD * kD;
  const double tau_p = m / (3 * std::numbers::pi * kMu * kD * eps * f_hat);
  const RunResult ok = run_scene(column(30, 5), "dt_taup_ok");
  ASSERT_EQ(ok.r.exit_code, 0) << ok.r.output;
  const json *l = limit(ok.time_step, "particle_relaxation");
  ASSERT_NE(l, nullptr) << ok.time_step.dump(2);
  EXPECT_NEAR(l->at("time_scale").get<double>(), tau_p, 1e-9 * tau_p);
  EXPECT_NEAR(l->at("dt_limit").get<double>(), tau_p / 5, 1e-9 * tau_p);
  EXPECT_EQ(limit(ok.time_step, "gas_relaxation"), nullptr) << "semi-implicit coupling has no gas-side limit";
  json tight = column(30, 5);
  tight["fluid"]["guards"] = {{"max_drag_relaxation", 1e-4}};
  ASSERT_LT(1e-4 * tau_p, 5 * 2e-5);
  expect_refused_then_allowed(tight, "particle_relaxation", "max_drag_relaxation * tau_p", "dt_taup_over");
}

// Explicit coupling adds the gas relaxation time of a packed cell, tau_g = rho_g eps V_p /
// (phi K) = tau_p rho_g eps / (rho_p phi), about 6e-5 s here: a gas step of 1e-4 s is over
// it, 2e-5 s within; semi-implicit at 1e-4 s is within (the coupled runs above).
TEST(TimeStepLimits, ExplicitCouplingOverTheGasRelaxationTimeExitsTwo) {
  const RunResult ok = run_scene(column(30, 1, "explicit"), "dt_taug_ok");
  ASSERT_EQ(ok.r.exit_code, 0) << ok.r.output;
  const json *g = limit(ok.time_step, "gas_relaxation"), *p = limit(ok.time_step, "particle_relaxation");
  ASSERT_NE(g, nullptr) << ok.time_step.dump(2);
  ASSERT_NE(p, nullptr);
  const double eps = 0.4;
  EXPECT_NEAR(g->at("time_scale").get<double>(),
              p->at("time_scale").get<double>() * kRhoG * eps / (kRho * (1 - eps)),
              1e-9 * g->at("time_scale").get<double>());
  expect_refused_then_allowed(column(30, 5, "explicit"), "gas_relaxation", "semi_implicit", "dt_taug_over");
}

// Every shipped scene with a fluid passes `wetbed check` and the start-up check of a run.
TEST(TimeStepLimits, ShippedFluidScenesAreWithinTheirLimits) {
  int n = 0;
  for (const auto &e : fs::recursive_directory_iterator(fs::path(WETBED_SOURCE_DIR) / "configs")) {
    if (e.path().extension() != ".json" || e.path().string().find("/schema/") != std::string::npos) continue;
    json j;
    try {
      j = wbtest::read_json(e.path());
    } catch (const std::exception &) {
      continue;
    }
    if (!j.is_object() || !j.contains("fluid") || !j.contains("domain")) continue;
    ++n;
    const auto check = wbtest::run_wetbed({"check", e.path().string()});
    EXPECT_EQ(check.exit_code, 0) << e.path() << "\n" << check.output;
    const auto dir = wbtest::fresh_dir("dt_shipped_" + e.path().stem().string());
    const double dt = j.at("time").at("dt").get<double>();
    const auto r = wbtest::run_wetbed({"run", e.path().string(), "--out", dir.string(), "--quiet", "--set",
                                       "time.end=" + wbtest::num(dt), "--set", "effects.analysis=[]"});
    ASSERT_EQ(r.exit_code, 0) << e.path() << "\n" << r.output;
    const json ts = wbtest::read_json(dir / "summary.json").at("time_step");
    EXPECT_EQ(ts.at("within_limit"), true) << e.path() << "\n" << ts.dump(2);
    EXPECT_NE(limit(ts, "gas_cfl"), nullptr) << e.path();
    EXPECT_NE(limit(ts, "particle_relaxation"), nullptr) << e.path();
  }
  EXPECT_GE(n, 2) << "configs/demo/spout_demo.json and configs/tang2017/single_spout_dry.json at least";
}

}  // namespace
