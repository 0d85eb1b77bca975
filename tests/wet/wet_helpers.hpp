// Wet-scene helpers for the liquid-bridge kernel tests: a registry with the build's
// plugins plus the test-only cohesion law test_bridge (tests/wet/plugins), and scene
// builders.
#pragma once

#include "run_helpers.hpp"

#include <wetbed/kernel/simulation.hpp>

#include <cmath>
#include <numbers>

namespace wbwet {

using nlohmann::json;

inline const wetbed::PluginRegistry &registry() {
  static wetbed::PluginRegistry *r = [] {
    auto *reg = new wetbed::PluginRegistry();
    reg->load_directories({WETBED_TEST_PLUGIN_DIR, WB_WET_PLUGIN_DIR});
    return reg;
  }();
  return *r;
}

inline wetbed::Scene resolve(const json &scene) { return wetbed::resolve_scene(scene, registry()); }

constexpr double kD = 3e-3, kRho = 2505;

// The test law's rupture distance (Lian): (1 + theta/2) V^(1/3).
inline double lian(double volume, double theta_deg = 30) {
  return (1 + 0.5 * theta_deg * std::numbers::pi / 180) * std::cbrt(volume);
}

// Film of a particle of diameter d at liquid volume fraction f.
inline double film(double f, double d = kD) { return f * std::numbers::pi / 6 * d * d * d; }

// effects.cohesion with water-like parameters; `model` test_bridge (tests/wet/plugins) or
// a law of plugins/cohesion (same parameter names)
inline json cohesion(double fraction, double viscosity = 0, json liquid_extra = json::object(),
                     const std::string &model = "test_bridge") {
  json liquid = {{"fraction", fraction}};
  for (auto it = liquid_extra.begin(); it != liquid_extra.end(); ++it) liquid[it.key()] = it.value();
  return {{"model", model},
          {"surface_tension", 0.0721},
          {"contact_angle_deg", 30},
          {"viscosity", viscosity},
          {"liquid", liquid}};
}

// Particles from a list, no gravity by default, a box of 2 cm, linear spring-dashpot.
inline json list_scene(const json &positions, const json &velocities, double dt = 1e-6, double end = 1e-3,
                       json gravity = {0, 0, 0}) {
  return {
      {"schema_version", 1},
      {"domain", {{"lo", {-0.01, -0.01, 0}}, {"hi", {0.01, 0.01, 0.02}}}},
      {"time", {{"dt", dt}, {"end", end}}},
      {"gravity", gravity},
      {"materials", {{"glass", {{"density", kRho}, {"diameter", kD}}}}},
      {"particles",
       {{{"material", "glass"}, {"insert", "list"}, {"positions", positions}, {"velocities", velocities}}}},
      {"walls", "box"},
      {"effects",
       {{"contact",
         {{"normal", {{"model", "linear_spring_dashpot"}, {"k", 1000}, {"restitution", 0.9}}},
          {"tangential", {{"model", "coulomb_history"}, {"k", 286}, {"friction", 0.3}}}}}}}};
}

// Index of the particle with this id (re-sorting moves them).
inline std::uint32_t index_of(const wetbed::ParticleStore &p, std::uint64_t id) {
  for (std::uint32_t a = 0; a < p.size(); ++a)
    if (p.id[a] == id) return a;
  throw std::runtime_error("no particle with id " + std::to_string(id));
}

inline double pair_gap(const wetbed::ParticleStore &p, std::uint32_t a, std::uint32_t b) {
  const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], dz = p.z[b] - p.z[a];
  return std::sqrt(dx * dx + dy * dy + dz * dz) - p.radius[a] - p.radius[b];
}

// films + bridges + removed - initial, relative to the initial liquid
inline double conservation_error(const wetbed::Simulation &sim) {
  const auto t = sim.liquid_totals();
  return std::abs(t.films + t.bridges + t.removed - t.initial) / t.initial;
}

}  // namespace wbwet
