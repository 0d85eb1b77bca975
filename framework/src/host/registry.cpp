// Plugin discovery and loading: the host side of plugin_abi.h.
//
// A file becomes a plugin in three steps, each gating the next, so that a foreign or
// mismatched library is refused before any of its functions is called:
//   (a) inspect the file without loading it: a well-formed ELF shared object whose
//       section "wetbed" holds both Boost.DLL aliases (stamp and entry) (elf.cpp);
//   (b) dlopen it (RTLD_LAZY | RTLD_LOCAL) and read the ABI stamp, which is plain
//       constant data, and compare ABI major/minor and the build fingerprint;
//   (c) only then call the entry point and check the descriptor it returns
//       (descriptor_check.cpp).
// dlopen itself runs the library's static initialisers; that is the one piece of
// plugin code that cannot be deferred, which is why plugins are built with hidden
// symbols and keep their initialisers trivial (WB_DEFINE_PLUGIN defines only constants).
//
// Every problem becomes a LoadFailure with a one-line reason; nothing escapes. This file
// also holds the search folders, the lookup of models and ModelInstance; the schemas that
// `wetbed plugins --json` and `describe` print are in schema.cpp.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>

#include "host/descriptor_check.hpp"
#include "host/elf.hpp"
#include "host/strings.hpp"

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <boost/filesystem.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace wetbed {
namespace fs = boost::filesystem;
using host::join;
using host::split;

namespace {

// Libraries stay loaded for the life of the process (docs/architecture.md §3): model descriptors
// and their strings are referenced from resolved scenes and instances long after a
// registry is gone, and unloading code that may have registered thread-local
// destructors or atexit handlers is a classic crash at exit. This list is deliberately
// never destroyed.
void keep_loaded(const std::shared_ptr<boost::dll::shared_library> &lib) {
  static std::mutex mu;
  static auto *kept = new std::vector<std::shared_ptr<boost::dll::shared_library>>();
  std::lock_guard<std::mutex> lock(mu);
  kept->push_back(lib);
}

// ---- the steps of load_library ----------------------------------------------------------
// (b) load, and read the stamp: plain data, no plugin function runs. Returns a reason or "".
std::string open_library(const fs::path &canon, std::shared_ptr<boost::dll::shared_library> &lib,
                         wb_abi_stamp &stamp) {
  try {
    lib = std::make_shared<boost::dll::shared_library>(
        canon, boost::dll::load_mode::rtld_lazy | boost::dll::load_mode::rtld_local);
    stamp = lib->get_alias<const wb_abi_stamp>(WB_STAMP_ALIAS);
  } catch (const std::exception &e) {
    return std::string("cannot load: ") + e.what();
  }
  return "";
}

// (c) the entry point: the first plugin function the host calls. Returns a reason or "".
std::string call_entry(const boost::dll::shared_library &lib, const wb_plugin_desc *&desc) {
  try {
    auto &entry = lib.get_alias<const wb_plugin_desc *()>(WB_ENTRY_ALIAS);
    desc = entry();
  } catch (const std::exception &e) {
    return std::string("entry point failed: ") + e.what();
  } catch (...) {
    return "entry point threw a non-standard exception";
  }
  return "";
}

// The host's own copies of the table's model descriptors, read with the plugin's stride
// (checked by check_plugin_desc): fields the plugin's ABI minor does not know are zero.
std::vector<std::shared_ptr<const wb_model_desc>> copy_model_descs(const wb_plugin_desc &desc) {
  std::vector<std::shared_ptr<const wb_model_desc>> copies;
  for (std::size_t k = 0; k < desc.n_models; ++k) {
    auto m = std::make_shared<wb_model_desc>();
    std::memcpy(static_cast<void *>(m.get()),
                reinterpret_cast<const char *>(desc.models) + k * desc.model_desc_size,
                std::min(desc.model_desc_size, sizeof(wb_model_desc)));
    copies.push_back(std::move(m));
  }
  return copies;
}

}  // namespace

PluginRegistry::PluginRegistry() = default;
// Libraries are also held by keep_loaded(), so destroying a registry never unloads code
// that a live ModelInstance or a resolved scene still points into.
PluginRegistry::~PluginRegistry() = default;

std::vector<std::string> PluginRegistry::default_search_paths() {
  std::vector<std::string> out;
  std::vector<fs::path> seen;
  auto add = [&](const std::string &dir, bool must_exist) {
    if (dir.empty()) return;
    boost::system::error_code ec;
    const bool exists = fs::is_directory(dir, ec);
    if (must_exist && !exists) return;
    if (exists) {
      const fs::path c = fs::canonical(dir, ec);
      if (!ec) {
        if (std::find(seen.begin(), seen.end(), c) != seen.end()) return;
        seen.push_back(c);
      }
    }
    out.push_back(dir);
  };
  // User folders are listed even when missing, so a typo shows up as "folder not found".
  if (const char *env = std::getenv("WETBED_PLUGIN_PATH"))
    for (const auto &d : split(env, ':')) add(d, false);

  // Where this libwetbed lives decides between the build tree and an install: an
  // installed copy must not pick up the plugins of a build tree that still exists (two
  // definitions of every model), and a build must not pick up an older install.
  fs::path libdir;
  try {
    libdir = boost::dll::this_line_location().parent_path();
  } catch (const std::exception &) {
    // location unknown: fall back to the compile-time folders below
  }
  bool in_build_tree = true;
#ifdef WETBED_BUILD_PLUGIN_DIR
  {
    // the build puts libwetbed in <build>/lib and plugins in <build>/plugins
    boost::system::error_code ec1, ec2;
    const fs::path build_lib = fs::canonical(fs::path(WETBED_BUILD_PLUGIN_DIR).parent_path() / "lib", ec1);
    const fs::path here = fs::canonical(libdir, ec2);
    in_build_tree = libdir.empty() || ec2 || (!ec1 && build_lib == here);
  }
  if (in_build_tree) add(WETBED_BUILD_PLUGIN_DIR, true);
#endif
  if (!in_build_tree || libdir.empty()) {
#ifdef WETBED_INSTALL_PLUGIN_DIR
    add(WETBED_INSTALL_PLUGIN_DIR, true);
#endif
    // A relocated install: <libdir>/libwetbed.so next to <libdir>/wetbed/plugins, and
    // <prefix>/bin/wetbed next to <prefix>/lib/wetbed/plugins.
    if (!libdir.empty()) add((libdir / "wetbed" / "plugins").string(), true);
    try {
      const fs::path exe = boost::dll::program_location();
      add((exe.parent_path() / ".." / "lib" / "wetbed" / "plugins").lexically_normal().string(), true);
    } catch (const std::exception &) {
      // no /proc/self/exe: nothing to add
    }
  }
  return out;
}

void PluginRegistry::load_directories(const std::vector<std::string> &dirs) {
  for (const auto &dir : dirs) {
    boost::system::error_code ec;
    const fs::path canon = fs::weakly_canonical(dir, ec);
    const std::string key = ec ? dir : canon.string();
    if (std::find(searched_.begin(), searched_.end(), key) != searched_.end()) continue;
    searched_.push_back(key);
    if (!fs::exists(dir, ec)) {
      failures_.push_back({dir, "folder not found"});
      continue;
    }
    if (!fs::is_directory(dir, ec)) {
      failures_.push_back({dir, "not a folder"});
      continue;
    }
    std::vector<fs::path> files;
    try {
      for (const auto &e : fs::directory_iterator(dir)) {
        if (e.path().extension() == ".so" && fs::is_regular_file(e.status())) files.push_back(e.path());
      }
    } catch (const std::exception &e) {
      failures_.push_back({dir, std::string("cannot list folder: ") + e.what()});
      continue;
    }
    // Directory order is arbitrary; name order makes "first wins" reproducible.
    std::sort(files.begin(), files.end());
    for (const auto &f : files) load_library(f.string());
  }
}

bool PluginRegistry::load_library(const std::string &path) {
  boost::system::error_code ec;
  const fs::path canon = fs::canonical(path, ec);
  if (ec) {
    failures_.push_back({path, "file not found"});
    return false;
  }
  const std::string file = canon.string();
  if (std::find(loaded_paths_.begin(), loaded_paths_.end(), file) != loaded_paths_.end())
    return std::any_of(models_.begin(), models_.end(),
                       [&](const LoadedModel &m) { return m.library_path == file; });
  loaded_paths_.push_back(file);
  auto fail = [&](const std::string &reason) {
    failures_.push_back({file, reason});
    spdlog::debug("plugin {} not loaded: {}", file, reason);
    return false;
  };
  if (auto r = host::inspect_plugin_file(file); !r.empty()) return fail(r);  // (a)
  std::shared_ptr<boost::dll::shared_library> lib;
  wb_abi_stamp stamp{};
  if (auto r = open_library(canon, lib, stamp); !r.empty()) return fail(r);  // (b)
  keep_loaded(lib);
  if (auto r = host::check_stamp(stamp, file); !r.empty()) return fail(r);
  const wb_plugin_desc *desc = nullptr;
  if (auto r = call_entry(*lib, desc); !r.empty()) return fail(r);  // (c)
  if (auto r = host::check_plugin_desc(desc, stamp); !r.empty()) return fail(r);
  const auto copies = copy_model_descs(*desc);
  if (auto r = host::check_models(copies); !r.empty()) return fail(r);
  // the first definition of a name wins; a later one is a failure naming both files. A
  // scene's library never shadows a trusted one silently: it replaces it when the scene
  // asked for that, else it is a conflict that load_scene reports as an error.
  bool any = false;
  for (const auto &m : copies) {
    LoadedModel lm;
    lm.desc = m.get();
    lm.desc_copy = m;
    lm.library_path = file;
    lm.family = desc->library;
    lm.library = lib;
    lm.trusted = !untrusted_;
    if (const LoadedModel *prev = find(m->name)) {
      if (untrusted_ && prev->trusted && replace_) {
        spdlog::warn("model '{}' of {} replaces the one of {} (plugins.override_builtin)", m->name, file,
                     prev->library_path);
        *const_cast<LoadedModel *>(prev) = std::move(lm);
        any = true;
        continue;
      }
      const LoadFailure f{file, "model '" + std::string(m->name) + "' is already defined by " +
                                    prev->library_path + "; this definition is ignored"};
      if (untrusted_ && prev->trusted) conflicts_.push_back(f);
      failures_.push_back(f);
      continue;
    }
    models_.push_back(std::move(lm));
    any = true;
  }
  spdlog::debug("plugin {} loaded ({} models)", file, desc->n_models);
  return any;
}

void PluginRegistry::load_untrusted_directories(const std::vector<std::string> &dirs, bool replace) {
  untrusted_ = true;
  replace_ = replace;
  try {
    load_directories(dirs);
  } catch (...) {
    untrusted_ = replace_ = false;
    throw;
  }
  untrusted_ = replace_ = false;
}

namespace {
std::atomic<bool> g_scene_plugins_allowed{false};
}  // namespace

void PluginRegistry::set_scene_plugins_allowed(bool allowed) { g_scene_plugins_allowed = allowed; }
bool PluginRegistry::scene_plugins_allowed() { return g_scene_plugins_allowed; }

const LoadedModel *PluginRegistry::find(std::string_view name) const {
  for (const auto &m : models_)
    if (name == m.desc->name) return &m;
  return nullptr;
}

std::vector<const LoadedModel *> PluginRegistry::models(std::optional<wb_stage> stage) const {
  std::vector<const LoadedModel *> out;
  for (const auto &m : models_)
    if (!stage || m.desc->stage == *stage) out.push_back(&m);
  return out;
}

std::string PluginRegistry::unknown_model_message(std::string_view name,
                                                  std::optional<wb_stage> stage) const {
  const std::string n(name);
  const std::string what = stage ? std::string(stage_name(*stage)) + " model" : std::string("model");
  std::vector<std::string> candidates;
  for (const auto *m : models(stage)) candidates.push_back(m->desc->name);
  std::string msg;
  const LoadedModel *other = find(name);
  if (other && stage && other->desc->stage != *stage) {
    const std::string is = stage_name(other->desc->stage);
    msg = "'" + n + "' is " + (is[0] == 'a' ? "an " : "a ") + is + " model, not " +
          (what[0] == 'a' ? "an " : "a ") + what;
  } else {
    msg = "unknown " + what + " '" + n + "'";
    if (auto s = did_you_mean(n, candidates); !s.empty()) msg += "; did you mean '" + s + "'?";
  }
  msg += msg.back() == '?' ? " " : "; ";
  msg += "available " + what + "s: " + (candidates.empty() ? std::string("none") : join(candidates, ", "));
  if (models_.empty())
    msg += "; searched: " + (searched_.empty() ? std::string("nothing") : join(searched_, ", "));
  if (!failures_.empty()) {
    std::vector<std::string> f;
    for (const auto &x : failures_) f.push_back(x.path + ": " + x.reason);
    msg += "; libraries that failed to load: " + join(f, "; ");
  }
  return msg;
}

ModelInstance::ModelInstance(const LoadedModel &model, const nlohmann::json &params, const wb_host *host)
    : model_(model) {
  wb_error err{};
  int rc = 1;
  const std::string text = params.dump();
  try {
    rc = model_.desc->create(text.c_str(), host, &self_, &err);
  } catch (...) {
    // an exception crossing the C boundary is a plugin bug; report it, do not crash
    std::snprintf(err.message, sizeof err.message, "create threw across the plugin boundary");
    rc = 1;
  }
  if (rc != 0) {
    err.message[sizeof err.message - 1] = '\0';
    self_ = nullptr;
    throw PluginError("model '" + label() + "' (" + model_.library_path +
                      "): " + (err.message[0] ? err.message : "create failed without a message"));
  }
}

ModelInstance::~ModelInstance() {
  if (self_) model_.desc->destroy(self_);
}

std::string ModelInstance::label() const {
  return std::string(model_.desc->name) + "@" + model_.desc->version;
}

namespace {
[[noreturn]] void throw_call_error(std::string_view who, const ModelInstance &m, std::int64_t step,
                                   const wb_error &err) {
  std::string msg(who);
  msg += " model " + m.label() + " reported an error";
  if (step >= 0) msg += " at step " + std::to_string(step);
  throw PluginError(msg + ": " + err.message);
}
}  // namespace

void ModelInstance::compute_pairs(wb_pair_batch &b, std::string_view who, std::int64_t step) const {
  wb_error err{};
  if (model_.desc->compute_pairs(self_, &b, &err) != 0) throw_call_error(who, *this, step, err);
}

void ModelInstance::compute_particles(wb_particle_batch &b, std::string_view who, std::int64_t step) const {
  wb_error err{};
  if (model_.desc->compute_particles(self_, &b, &err) != 0) throw_call_error(who, *this, step, err);
}

const char *ModelInstance::analyze(const wb_state_view &v, std::string_view who, std::int64_t step) const {
  const char *obs = nullptr;
  wb_error err{};
  if (model_.desc->analyze(self_, &v, &obs, &err) != 0) throw_call_error(who, *this, step, err);
  return obs;
}

}  // namespace wetbed
