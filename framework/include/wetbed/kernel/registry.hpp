// Plugin discovery and loading (host side of plugin_abi.h).
//
// A plugin is code that runs with the user's rights (dlopen runs its initialisers).
// Trusted folders load without asking: WETBED_PLUGIN_PATH (':'-separated), then the
// build's (or install's) plugin folder. The folders a scene or a checkpoint names
// (plugins.search_paths) are not trusted: load_scene loads them only when the user
// consented (--allow-scene-plugins: set_scene_plugins_allowed), after the trusted ones,
// and a model there that a trusted library already defines is an error unless the scene
// asks for the replacement (plugins.override_builtin).
// Every file that fails to load is kept with its reason; `wetbed plugins` and every
// "unknown model" error show them. Libraries are never unloaded: each model instance
// holds a reference to its library and is destroyed before it.
#pragma once

#include <wetbed/plugin_abi.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace boost::dll {
class shared_library;
}

namespace wetbed {

struct LoadFailure {
  std::string path;    // library file
  std::string reason;  // one line: why it was not accepted
};

struct LoadedModel {
  // the host's own copy of the plugin's descriptor (read with the plugin's stride, fields
  // the plugin's ABI minor does not know are zero); shared so that copies stay valid
  std::shared_ptr<const wb_model_desc> desc_copy;
  const wb_model_desc *desc = nullptr;
  std::string library_path;
  std::string family;  // wb_plugin_desc::library
  std::shared_ptr<boost::dll::shared_library> library;
  bool trusted = true;  // from a trusted folder (load_directories), not a scene's
};

// "contact.normal", "cohesion", "contact.tangential", "rolling", "drag", "analysis"
const char *stage_name(wb_stage stage);

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry &) = delete;
  PluginRegistry &operator=(const PluginRegistry &) = delete;

  // The default folders: WETBED_PLUGIN_PATH entries, then the build/install plugin dir.
  static std::vector<std::string> default_search_paths();

  // Scans each folder for *.so files and loads every wetbed plugin in them. A folder
  // that does not exist is recorded as a failure. Loading the same file twice is a
  // no-op; two libraries defining the same model name: the first wins, the second is
  // recorded as a failure naming both files.
  void load_directories(const std::vector<std::string> &dirs);
  // Loads one library file (used by tests and by load_directories).
  bool load_library(const std::string &path);

  // The folders of a scene or checkpoint (untrusted: the caller has the user's consent).
  // Their models are marked trusted = false. A model whose name a trusted library
  // already defines replaces that definition when `replace`, else it is not loaded and
  // recorded in conflicts() (and failures()).
  void load_untrusted_directories(const std::vector<std::string> &dirs, bool replace);
  const std::vector<LoadFailure> &conflicts() const { return conflicts_; }

  // The user's consent, for this process, to load the plugin folders that scenes and
  // checkpoints name (`--allow-scene-plugins`); off by default.
  static void set_scene_plugins_allowed(bool allowed);
  static bool scene_plugins_allowed();

  const LoadedModel *find(std::string_view name) const;
  std::vector<const LoadedModel *> models(std::optional<wb_stage> stage = {}) const;
  const std::vector<LoadFailure> &failures() const { return failures_; }
  const std::vector<std::string> &searched() const { return searched_; }

  // "unknown model 'x' for stage contact.normal; did you mean 'y'? available: a, b.
  //  Libraries that failed to load: path: reason; ..."
  std::string unknown_model_message(std::string_view name, std::optional<wb_stage> stage) const;

  // Everything `wetbed plugins --json` prints: models with their schemas, failures.
  nlohmann::json to_json() const;
  // Everything `wetbed describe MODEL` prints, or nullopt if unknown.
  std::optional<nlohmann::json> describe(std::string_view name) const;

 private:
  std::vector<LoadedModel> models_;
  std::vector<LoadFailure> failures_;
  std::vector<std::string> searched_;
  std::vector<std::string> loaded_paths_;
  std::vector<LoadFailure> conflicts_;
  // how load_library treats a name already defined: untrusted_ while loading a scene's
  // folders, replace_ when those may replace a trusted definition
  bool untrusted_ = false, replace_ = false;
};

// One live model: created from validated parameters, destroyed before its library.
class ModelInstance {
 public:
  // Throws wetbed::PluginError (errors.hpp) with the plugin's message if create fails.
  ModelInstance(const LoadedModel &model, const nlohmann::json &params, const wb_host *host);
  ~ModelInstance();
  ModelInstance(const ModelInstance &) = delete;
  ModelInstance &operator=(const ModelInstance &) = delete;

  const wb_model_desc &desc() const { return *model_.desc; }
  const LoadedModel &model() const { return model_; }
  void *self() const { return self_; }
  std::string label() const;  // "name@version"

  // The plugin's calls. Each turns a non-zero return into wetbed::PluginError
  //   "<who> model <name@version> reported an error[ at step N]: <the plugin's message>"
  // (step < 0: no step in the message), so that no call site translates return codes.
  void compute_pairs(wb_pair_batch &b, std::string_view who, std::int64_t step = -1) const;
  void compute_particles(wb_particle_batch &b, std::string_view who, std::int64_t step = -1) const;
  // Returns the observables JSON text the model handed back (null when it gave none).
  const char *analyze(const wb_state_view &v, std::string_view who, std::int64_t step = -1) const;

 private:
  LoadedModel model_;  // holds the library reference: destroyed after self_
  void *self_ = nullptr;
};

// The JSON value of a parameter's default, or null when required.
nlohmann::json param_default(const wb_param &p);

}  // namespace wetbed
