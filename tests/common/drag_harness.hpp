// Test helper for drag closures: loads libwetbed_drag.so through the registry, lists its
// drag models and evaluates a closure on a batch, as the coupling does.
//
//   for (const auto &name : drag::models()) ...
//   const auto &m = drag::instance("beetstra");
//   double f = drag::f_hat(m, 0.4, 1000);
#pragma once

#include <wetbed/plugin_abi.h>
#include <wetbed/kernel/registry.hpp>

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace drag {

inline wetbed::PluginRegistry &registry() {
  static wetbed::PluginRegistry *reg = [] {
    auto *r = new wetbed::PluginRegistry();
    const std::string path = std::string(WETBED_TEST_PLUGIN_DIR) + "/libwetbed_drag.so";
    if (!r->load_library(path)) {
      std::string why;
      for (const auto &f : r->failures()) why += f.path + ": " + f.reason + "; ";
      throw std::runtime_error("cannot load " + path + ": " + why);
    }
    return r;
  }();
  return *reg;
}

// Every drag-stage model of libwetbed_drag.so, as the registry lists them (a new closure
// is found here without editing any test list; the suites fail for one without fixture).
inline std::vector<std::string> models() {
  std::vector<std::string> names;
  for (const wetbed::LoadedModel *m : registry().models(WB_STAGE_DRAG)) names.emplace_back(m->desc->name);
  return names;
}

// One instance per model for the test process (closures are stateless).
inline const wetbed::ModelInstance &instance(const std::string &name) {
  static std::map<std::string, std::unique_ptr<wetbed::ModelInstance>> made;
  auto it = made.find(name);
  if (it != made.end()) return *it->second;
  const wetbed::LoadedModel *m = registry().find(name);
  if (!m) throw std::runtime_error("model '" + name + "' not in libwetbed_drag.so");
  if (m->desc->stage != WB_STAGE_DRAG) throw std::runtime_error(name + " is not a drag model");
  return *made.emplace(name, std::make_unique<wetbed::ModelInstance>(*m, nlohmann::json::object(), nullptr))
              .first->second;
}

struct Result {
  int rc = 0;
  std::string error;
  std::vector<double> f_hat;
};

// Evaluates f_hat for particles with the given eps and Re (d = 3 mm in air; a closure sees
// only eps and Re, the rest is for the batch to be complete).
inline Result run(const wetbed::ModelInstance &m, const std::vector<double> &eps,
                  const std::vector<double> &re) {
  const std::size_t n = eps.size();
  const double d = 3e-3, rho = 1.2, mu = 1.8e-5;
  std::vector<uint32_t> index(n);
  std::vector<double> diameter(n, d), slip(n);
  Result r;
  r.f_hat.assign(n, -1.0);
  for (std::size_t k = 0; k < n; ++k) {
    index[k] = static_cast<uint32_t>(k);
    slip[k] = re[k] * mu / (rho * eps[k] * d);
  }
  wb_particle_batch b{};
  b.n = n;
  b.dt = 1e-5;
  b.gas_density = rho;
  b.gas_viscosity = mu;
  b.index = index.data();
  b.diameter = diameter.data();
  b.eps = eps.data();
  b.slip = slip.data();
  b.re = re.data();
  b.f_hat = r.f_hat.data();
  wb_error err{};
  r.rc = m.desc().compute_particles(m.self(), &b, &err);
  r.error = err.message;
  return r;
}

inline double f_hat(const std::string &model, double eps, double re) {
  const Result r = run(instance(model), {eps}, {re});
  if (r.rc != 0) throw std::runtime_error(model + ": " + r.error);
  return r.f_hat[0];
}

}  // namespace drag
