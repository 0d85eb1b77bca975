// libFuzzer target: the scene parser and validator with the real plugins loaded.
// Input: a scene file's bytes, optionally followed by a line "--set PATH=VALUE" per
// override (after a line "#sets"). Everything is allowed to be rejected — as an
// InputError (the documented path for bad input) — and nothing else may happen: no other
// exception, no crash, leak or undefined behaviour (ASan + UBSan in the fuzz build).
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {
const wetbed::PluginRegistry &registry() {
  static const wetbed::PluginRegistry *r = [] {
    auto *reg = new wetbed::PluginRegistry();
    reg->load_directories({WETBED_FUZZ_PLUGIN_DIR});
    return reg;
  }();
  return *r;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  std::string scene_text = text;
  std::vector<std::string> sets;
  if (const auto at = text.find("\n#sets\n"); at != std::string::npos) {
    scene_text = text.substr(0, at);
    std::size_t p = at + 7;
    while (p < text.size()) {
      const auto e = text.find('\n', p);
      const std::string line = text.substr(p, e == std::string::npos ? std::string::npos : e - p);
      if (line.rfind("--set ", 0) == 0) sets.push_back(line.substr(6));
      if (e == std::string::npos) break;
      p = e + 1;
    }
  }
  nlohmann::json j = nlohmann::json::parse(scene_text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return 0;  // not JSON: read_json_file reports that (tested elsewhere)
  try {
    std::vector<wetbed::Issue> issues;
    wetbed::apply_overrides(j, sets, issues);
    const wetbed::Scene s = wetbed::resolve_scene(j, registry());
    // the resolved scene is itself a valid scene that resolves to the same
    nlohmann::json again = s.resolved;
    again.erase("models");
    if (wetbed::resolve_scene(again, registry()).resolved != s.resolved) __builtin_trap();
  } catch (const wetbed::InputError &) {
  }
  return 0;
}
