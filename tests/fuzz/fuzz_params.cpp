// libFuzzer target: one plugin family's parameter parsing (validate_model_params, then
// the model's own create/destroy), built once per family (WETBED_FUZZ_FAMILY).
// Input: "MODEL\n{parameters as JSON}"; a first line that names no model of the family
// picks one by its hash, so every model is reached. Validation may reject (issues), and
// create may refuse (PluginError with the plugin's message); nothing else may happen.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/output.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace {
// The registry lives as long as the process, beside the models taken from it (held by a
// static pointer, so LeakSanitizer sees it reachable: the model pointers point inside it).
struct Family {
  wetbed::PluginRegistry registry;
  std::vector<const wetbed::LoadedModel *> models;
};

const std::vector<const wetbed::LoadedModel *> &family_models() {
  static const Family *f = [] {
    auto *fam = new Family();
    fam->registry.load_directories({WETBED_FUZZ_PLUGIN_DIR});
    for (const wetbed::LoadedModel *m : fam->registry.models())
      if (m->family == WETBED_FUZZ_FAMILY) fam->models.push_back(m);
    if (fam->models.empty()) __builtin_trap();  // the family's library did not load
    return fam;
  }();
  return f->models;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  const auto nl = text.find('\n');
  const std::string name = text.substr(0, nl);
  const auto &models = family_models();
  const wetbed::LoadedModel *m = models[std::hash<std::string>{}(name) % models.size()];
  for (const auto *c : models)
    if (name == c->desc->name) m = c;
  nlohmann::json given = nlohmann::json::parse(nl == std::string::npos ? std::string() : text.substr(nl + 1),
                                               nullptr, /*allow_exceptions=*/false);
  if (given.is_discarded()) return 0;
  std::vector<wetbed::Issue> issues;
  // the host keys a scene passes for pair and analysis models
  const nlohmann::json params =
      wetbed::validate_model_params(*m->desc, given, "effects.x", issues, {"model", "every", "start"});
  if (!issues.empty()) return 0;
  try {
    wetbed::ModelInstance inst(*m, params, wetbed::null_host());
    // what the kernel asks of a pair model right after create
    const auto &d = inst.desc();
    double steps = 0;
    if (d.time_scale) (void)d.time_scale(inst.self(), 1e-5, 1e-3, &steps);
    if (d.interaction_range) (void)d.interaction_range(inst.self(), 1e-3, 1e-3);
    if (d.bridge_range) (void)d.bridge_range(inst.self(), 1e-3, 5e-4, 1e-11);
  } catch (const wetbed::PluginError &) {
  }
  return 0;
}
