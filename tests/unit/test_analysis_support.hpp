// Shared by the test_analysis_*.cpp tests: a hand-built wb_state_view, the analysis
// plugin loaded through the registry, and a temporary output folder.
#pragma once

#include <wetbed/kernel/output.hpp>
#include <wetbed/kernel/registry.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace analysis_test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path &p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines(const std::string &text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

inline std::vector<std::string> split(const std::string &line, char sep = ',') {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

// Owns the columns a wb_state_view points into.
struct State {
  std::vector<uint64_t> id;
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, radius, mass, inertia;
  std::vector<int32_t> set;
  std::vector<wb_stage_timing> timings;
  wb_state_view v{};

  // Particle k: distinct, non-round values in every column so that a swapped column or
  // particle shows up.
  explicit State(size_t n) {
    for (size_t k = 0; k < n; ++k) {
      const double a = static_cast<double>(k) + 1.0;
      id.push_back(k);
      x.push_back(0.01 * a + 1e-9);
      y.push_back(-0.02 * a + 3e-10);
      z.push_back(0.03 * a * a + 0.1);
      vx.push_back(0.1 * a);
      vy.push_back(-0.25 * a + 0.03);
      vz.push_back(1.0 / 3.0 * a);
      wx.push_back(10.0 * a);
      wy.push_back(-7.0 / a);
      wz.push_back(2.5);
      fx.push_back(1e-3 * a);
      fy.push_back(-2e-3);
      fz.push_back(-9.81e-4 * a);
      radius.push_back(1e-3 * (1.0 + 0.1 * a));
      const double r = radius.back();
      mass.push_back(2500.0 * 4.0 / 3.0 * 3.14159265358979 * r * r * r);
      inertia.push_back(0.4 * mass.back() * r * r);
      set.push_back(static_cast<int32_t>(k % 2));
    }
    v.time = 0;
    v.dt = 1e-5;
    v.gravity[2] = -9.81;
    v.domain_hi[0] = v.domain_hi[1] = v.domain_hi[2] = 1;
    sync();
  }

  // Call after changing any vector's size.
  const wb_state_view &sync() {
    v.n = id.size();
    v.id = id.data();
    v.x = x.data(), v.y = y.data(), v.z = z.data();
    v.vx = vx.data(), v.vy = vy.data(), v.vz = vz.data();
    v.wx = wx.data(), v.wy = wy.data(), v.wz = wz.data();
    v.fx = fx.data(), v.fy = fy.data(), v.fz = fz.data();
    v.radius = radius.data(), v.mass = mass.data(), v.inertia = inertia.data();
    v.set = set.data();
    v.n_timings = timings.size();
    v.timings = timings.data();
    return v;
  }

  // Removes particle k (as an outlet would), keeping the others' order.
  void remove(size_t k) {
    auto drop = [k](auto &vec) { vec.erase(vec.begin() + static_cast<std::ptrdiff_t>(k)); };
    drop(id), drop(x), drop(y), drop(z), drop(vx), drop(vy), drop(vz), drop(wx), drop(wy), drop(wz), drop(fx),
        drop(fy), drop(fz), drop(radius), drop(mass), drop(inertia), drop(set);
    sync();
  }

  // Advances by `steps` steps, moving every particle a little (x += v dt steps).
  void advance(uint64_t steps) {
    const double h = v.dt * static_cast<double>(steps);
    for (size_t k = 0; k < id.size(); ++k) {
      x[k] += vx[k] * h, y[k] += vy[k] * h, z[k] += vz[k] * h;
      vz[k] += v.gravity[2] * h;
    }
    v.step += steps;
    v.time = static_cast<double>(v.step) * v.dt;
  }
};

// The analysis plugin, loaded once per test program through the registry.
inline wetbed::PluginRegistry &registry() {
  static wetbed::PluginRegistry reg;
  static const bool loaded = [] {
    const std::string lib = std::string(WETBED_TEST_PLUGIN_DIR) + "/libwetbed_analysis.so";
    const bool ok = reg.load_library(lib);
    if (!ok)
      for (const auto &f : reg.failures()) ADD_FAILURE() << f.path << ": " << f.reason;
    return ok;
  }();
  (void)loaded;
  return reg;
}

// Validated parameters as the scene layer would pass them: defaults filled in.
inline nlohmann::json with_defaults(const wb_model_desc &d, nlohmann::json given) {
  for (size_t k = 0; k < d.n_params; ++k)
    if (!given.contains(d.params[k].name) && d.params[k].default_json)
      given[d.params[k].name] = wetbed::param_default(d.params[k]);
  return given;
}

// A temporary output folder and one model instance writing into it.
class ModelRun {
 public:
  // `tag` tells apart the folders of several runs of one model in one test
  ModelRun(const std::string &model, nlohmann::json params = nlohmann::json::object(),
           const std::string &tag = "") {
    const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wetbed_test_" + model + "_" + std::to_string(::getpid()) + "_" + info->name() + tag);
    fs::remove_all(dir_);
    out_ = std::make_unique<wetbed::OutputDir>(dir_.string(), false);
    const wetbed::LoadedModel *m = registry().find(model);
    if (!m) throw std::runtime_error("model '" + model + "' not found in the analysis plugin");
    if (m->desc->stage != WB_STAGE_ANALYSIS) throw std::runtime_error(model + " is not analysis");
    inst_ = std::make_unique<wetbed::ModelInstance>(*m, with_defaults(*m->desc, params), out_->host());
  }
  ~ModelRun() {
    inst_.reset();
    out_.reset();
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Calls analyze; returns the observables (null when the model returned none).
  nlohmann::json analyze(const wb_state_view &v) {
    const char *obs = nullptr;
    wb_error err{};
    const int rc = inst_->desc().analyze(inst_->self(), &v, &obs, &err);
    if (rc != 0) throw std::runtime_error(std::string("analyze failed: ") + err.message);
    return obs ? nlohmann::json::parse(obs) : nlohmann::json();
  }
  // analyze that is expected to fail: returns the message.
  std::string analyze_error(const wb_state_view &v) {
    const char *obs = nullptr;
    wb_error err{};
    const int rc = inst_->desc().analyze(inst_->self(), &v, &obs, &err);
    return rc != 0 ? std::string(err.message) : std::string();
  }

  wetbed::OutputDir &out() { return *out_; }
  // the live instance, for the checkpoint hooks (desc().get_state / set_state)
  const wetbed::ModelInstance &instance() const { return *inst_; }
  const fs::path &dir() const { return dir_; }

 private:
  fs::path dir_;
  std::unique_ptr<wetbed::OutputDir> out_;
  std::unique_ptr<wetbed::ModelInstance> inst_;
};

// create that is expected to fail: returns the PluginError message.
inline std::string create_error(const std::string &model, const nlohmann::json &params) {
  const wetbed::LoadedModel *m = registry().find(model);
  if (!m) return "model not found";
  try {
    wetbed::ModelInstance inst(*m, with_defaults(*m->desc, params), wetbed::null_host());
  } catch (const std::exception &e) {
    return e.what();
  }
  return "";
}

}  // namespace analysis_test
