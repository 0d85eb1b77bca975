// Helpers for the coupling tests: a registry with the build's plugins and the test-only
// drag closure (tests/unit/plugins/test_drag.cpp), and a small fluidised-bed scene.
#pragma once

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace wbtest {

inline const wetbed::PluginRegistry &coupling_registry() {
  static wetbed::PluginRegistry *r = [] {
    auto *reg = new wetbed::PluginRegistry();
    reg->load_directories({WETBED_TEST_PLUGIN_DIR, WB_UNIT_PLUGIN_DIR});
    return reg;
  }();
  return *r;
}

inline wetbed::Scene resolve_coupled(const nlohmann::json &scene) {
  return wetbed::resolve_scene(scene, coupling_registry());
}

// Every issue of an invalid scene as "path: message (got value)"; empty when it resolves.
inline std::vector<std::string> coupled_issues(const nlohmann::json &scene) {
  try {
    resolve_coupled(scene);
  } catch (const wetbed::InputError &e) {
    std::vector<std::string> out;
    for (const wetbed::Issue &i : e.issues()) out.push_back(i.str());
    return out;
  }
  return {};
}

// A 2 x 1 x 4 cm column, 4 x 2 x 8 cells, a uniform inlet at the bottom, outlet on top,
// `count` glass beads of 2 mm, the test drag closure.
inline nlohmann::json coupled_scene(int count = 200) {
  using nlohmann::json;
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {0, 0, 0}}, {"hi", {0.02, 0.01, 0.04}}}},
      {"time", {{"dt", 2e-5}, {"end", 1e-3}}},
      {"materials", {{"glass", {{"density", 2500}, {"diameter", 2e-3}}}}},
      {"particles", {{{"material", "glass"}, {"insert", "random_pack"}, {"count", count}, {"seed", 3}}}},
      {"walls", "box"},
      {"fluid",
       {{"cells", {4, 2, 8}},
        {"density", 1.2},
        {"viscosity", 1.8e-5},
        {"every", 5},
        {"boundaries",
         {{"z_min", {{"type", "velocity_inlet"}, {"velocity", 0.5}}}, {"z_max", "pressure_outlet"}}}}},
      {"effects",
       {{"contact", {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}}}},
        {"drag", {{"model", "test_drag"}, {"mode", "re_linear"}, {"value", 2.0}}}}}};
}

}  // namespace wbtest
