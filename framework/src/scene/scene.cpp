// Scene files: reading JSON with file:line:column errors, --set overrides, and
// load_scene (read + override + load plugins + resolve). Validation is in
// scene_resolve.cpp, model parameters in scene_params.cpp.
#include "scene/scene_check.hpp"

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/scene.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

namespace wetbed {

namespace detail {
// Defined in scene_resolve.cpp: resolve_scene that starts from issues already found
// (by the overrides), so the user sees every problem at once.
Scene resolve_with(const json &scene, const PluginRegistry &registry, std::vector<Issue> issues);
}  // namespace detail

using detail::json;

namespace {

// nlohmann reports the 1-based index of the last byte it read; turn that into the
// line and column an editor shows.
std::pair<std::size_t, std::size_t> line_column(const std::string &text, std::size_t byte) {
  const std::size_t pos = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1, line_start = 0;
  for (std::size_t k = 0; k < pos; ++k)
    if (text[k] == '\n') {
      ++line;
      line_start = k + 1;
    }
  return {line, pos - line_start + 1};
}

// "[json.exception.parse_error.101] parse error at line 1, column 2: syntax error ..."
// -> "syntax error ..."; our own line:column replaces nlohmann's position text.
std::string parse_reason(const char *what) {
  std::string_view w(what);
  auto at = w.find("parse error");
  if (at != std::string_view::npos) {
    auto colon = w.find(": ", at);
    if (colon != std::string_view::npos) return std::string(w.substr(colon + 2));
  }
  return std::string(w);
}

// "[json.exception.out_of_range.406] number overflow parsing '1e400'" -> "the number
// 1e400 is larger than a double holds"; nlohmann throws it (not a parse_error) for a
// number literal past DBL_MAX. `number` gets the literal, to find it in the text.
std::string overflow_reason(const char *what, std::string &number) {
  const std::string_view w(what);
  const auto open = w.find('\''), close = w.rfind('\'');
  number =
      open != std::string_view::npos && close > open ? std::string(w.substr(open + 1, close - open - 1)) : "";
  return "the number " + number + " is larger than a double holds";
}

// One step of an override path: an object key, or an array index ("[0]" or ".0").
struct Step {
  std::string key;
  bool bracket = false;  // written as [n]: must index an array
  bool digits = false;   // all digits: an index when the node is an array
};

bool all_digits(std::string_view s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
}

// Splits "a.b[0].c" / "a.b.0.c" into steps; returns false on a malformed path.
bool split_path(std::string_view path, std::vector<Step> &steps, std::string &why) {
  std::size_t k = 0;
  bool expect_key = true;
  while (k < path.size()) {
    if (path[k] == '[') {
      const auto close = path.find(']', k);
      if (close == std::string_view::npos) {
        why = "unclosed '['";
        return false;
      }
      const auto idx = path.substr(k + 1, close - k - 1);
      if (!all_digits(idx)) {
        why = "array index '" + std::string(idx) + "' is not a non-negative integer";
        return false;
      }
      if (steps.empty()) {
        why = "the path must start with a key";
        return false;
      }
      steps.push_back({std::string(idx), true, true});
      k = close + 1;
      expect_key = false;
      continue;
    }
    if (path[k] == '.') {
      if (expect_key) {
        why = "empty key";
        return false;
      }
      ++k;
      expect_key = true;
      if (k == path.size()) {
        why = "empty key at the end";
        return false;
      }
      continue;
    }
    if (!expect_key) {
      why = "expected '.' or '[' after ']'";
      return false;
    }
    const auto end = path.find_first_of(".[", k);
    const auto key = path.substr(k, end == std::string_view::npos ? std::string_view::npos : end - k);
    steps.push_back({std::string(key), false, all_digits(key)});
    k += key.size();
    expect_key = false;
  }
  if (steps.empty()) {
    why = "empty path";
    return false;
  }
  return true;
}

// Applies one override to `root`; returns false with an Issue when the path cannot be
// followed. `root` is a copy, so a failed override leaves no half-made keys behind.
bool apply_one(json &root, const std::vector<Step> &steps, const json &value, const std::string &value_text,
               std::vector<Issue> &issues) {
  json *node = &root;
  std::string at;  // normalised path of `node`
  for (const Step &s : steps) {
    if (node->is_array() && s.digits) {
      const std::optional<std::size_t> parsed = detail::parse_index(s.key);
      if (!parsed) {  // more digits than size_t holds: past the end of any array
        issues.push_back({at + "[" + s.key + "]", value_text,
                          "--set: index " + s.key + " is past the end of " + at + " (" +
                              std::to_string(node->size()) + " elements)"});
        return false;
      }
      const std::size_t idx = *parsed;
      const std::string next = detail::path_index(at, idx);
      if (idx == node->size()) node->push_back(nullptr);  // one past the end appends
      if (idx >= node->size()) {
        issues.push_back({next, value_text,
                          "--set: index " + s.key + " is past the end of " + at + " (" +
                              std::to_string(node->size()) + " elements; index " +
                              std::to_string(node->size()) + " appends)"});
        return false;
      }
      node = &(*node)[idx];
      at = next;
      continue;
    }
    const std::string next = s.bracket ? at + "[" + s.key + "]" : detail::path_key(at, s.key);
    if (s.bracket) {
      issues.push_back({next, value_text,
                        "--set: " + at + " is " +
                            (node->is_null() ? std::string("missing") : detail::type_name(*node)) +
                            ", not an array"});
      return false;
    }
    if (node->is_null()) *node = json::object();  // a missing key on the way: create it
    if (!node->is_object()) {
      std::string msg =
          "--set: cannot go into " + at + ": it is " + detail::type_name(*node) + ", not an object";
      if (node->is_array()) msg += "; address an element by index, e.g. " + detail::path_index(at, 0);
      issues.push_back({next, value_text, msg});
      return false;
    }
    node = &(*node)[s.key];
    at = next;
  }
  *node = value;
  return true;
}

}  // namespace

std::size_t json_nesting_past(const std::string &text, std::size_t limit) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\')
        ++k;  // the escaped character cannot end the string
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return k;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string::npos;
}

json read_json_file(const std::string &path) {
  // A folder opens as a stream on Linux and fails only when read, with a message that
  // does not name it; a FIFO or device would block or never end.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::is_directory(status)) throw InputError(path + ": is a folder, not a JSON file");
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(path + ": is not a regular file (a scene is a JSON file)");
  if (!ec && std::filesystem::is_regular_file(status)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxJsonFileBytes)
      throw InputError(path + ": " + std::to_string(size) + " bytes; a JSON input file may hold at most " +
                       std::to_string(kMaxJsonFileBytes >> 20) + " MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::exception &e) {
    throw InputError(path + ": cannot read: " + e.what());
  }
  if (in.bad()) throw InputError(path + ": cannot read: " + std::strerror(errno));
  // nesting thousands deep is no scene, and every recursive walk over it (printing a
  // value in an error, comparing, destroying) would overflow the stack
  if (const auto at = json_nesting_past(text, kMaxJsonDepth); at != std::string::npos) {
    const auto [line, column] = line_column(text, at + 1);
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     ": arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth) +
                     " levels; a scene needs a handful");
  }
  // JSON lets an object repeat a key and nlohmann keeps the last value silently; a
  // repeated "dt" is almost always an editing slip, so it is an error here.
  std::vector<std::set<std::string>> open_objects;
  std::vector<std::string> repeated;
  auto watch = [&](int, json::parse_event_t event, json &parsed) {
    if (event == json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      if (!open_objects.empty()) open_objects.pop_back();
    } else if (event == json::parse_event_t::key && !open_objects.empty()) {
      if (!open_objects.back().insert(parsed.get<std::string>()).second)
        repeated.push_back(parsed.get<std::string>());
    }
    return true;
  };
  try {
    json j = json::parse(text, watch);
    if (!repeated.empty()) {
      std::vector<Issue> issues;
      for (const auto &k : repeated)
        issues.push_back(
            {"", "",
             path + ": key '" + k + "' appears twice in one object; JSON would keep only the last value"});
      throw InputError(std::move(issues));
    }
    return j;
  } catch (const json::parse_error &e) {
    const auto [line, column] = line_column(text, e.byte);
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                     parse_reason(e.what()));
  } catch (const json::out_of_range &e) {  // found by fuzz_scene (there through --set)
    std::string number;
    const std::string reason = overflow_reason(e.what(), number);
    const auto at = number.empty() ? std::string::npos : text.find(number);
    if (at == std::string::npos) throw InputError(path + ": " + reason);
    const auto [line, column] = line_column(text, at + 1);
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + reason);
  }
}

void apply_overrides(json &scene, const std::vector<std::string> &sets, std::vector<Issue> &issues) {
  for (const std::string &set : sets) {
    // Command-line bytes are not checked by any JSON parser: a string that is not UTF-8
    // would make every later dump (this message, resolved.json) throw.
    try {
      (void)json(set).dump();
    } catch (const json::type_error &) {
      issues.push_back({"", json(set).dump(-1, ' ', false, json::error_handler_t::replace),
                        "--set: not valid UTF-8 text"});
      continue;
    }
    const auto eq = set.find('=');
    if (eq == std::string::npos) {
      issues.push_back({"", json(set).dump(),
                        "--set: expected PATH=VALUE (e.g. time.end=0.5 or "
                        "particles[0].count=100)"});
      continue;
    }
    const std::string path = set.substr(0, eq), text = set.substr(eq + 1);
    std::vector<Step> steps;
    std::string why;
    if (!split_path(path, steps, why)) {
      issues.push_back({path, json(set).dump(), "--set: malformed path: " + why});
      continue;
    }
    if (!scene.is_object()) {
      issues.push_back({"", "", "--set: the scene is not a JSON object"});
      return;
    }
    // JSON when it parses (numbers, true, [1,2], {"k":1}), else the text as a string.
    json value;
    if (json_nesting_past(text, kMaxJsonDepth) != std::string::npos) {
      issues.push_back({path, "",
                        "--set: the value nests arrays and objects deeper than " +
                            std::to_string(kMaxJsonDepth) + " levels"});
      continue;
    }
    try {
      value = json::parse(text);
    } catch (const json::parse_error &) {
      value = text;
    } catch (const json::out_of_range &e) {
      std::string number;
      issues.push_back({path, json(text).dump(), "--set: " + overflow_reason(e.what(), number)});
      continue;
    }
    json trial = scene;
    if (apply_one(trial, steps, value, value.dump(), issues)) scene = std::move(trial);
  }
}

Scene resolve_scene(const json &scene, const PluginRegistry &registry) {
  return detail::resolve_with(scene, registry, {});
}

Scene load_scene(const std::string &path, const std::vector<std::string> &sets, PluginRegistry &registry) {
  json scene = read_json_file(path);
  std::vector<Issue> issues;
  apply_overrides(scene, sets, issues);
  return load_scene_json(scene, path, registry, std::move(issues));
}

void load_plugin_folders(const std::vector<std::string> &dirs, bool override_builtin,
                         const std::string &where, PluginRegistry &registry, std::vector<Issue> &issues,
                         std::vector<Issue> &warnings) {
  namespace fs = std::filesystem;
  const std::vector<std::string> trusted = PluginRegistry::default_search_paths();
  registry.load_directories(trusted);
  auto same_folder = [](const std::string &a, const std::string &b) {
    std::error_code ec;
    return fs::equivalent(a, b, ec) && !ec;
  };
  std::vector<std::string> untrusted;
  std::vector<std::size_t> index;  // of each untrusted folder in `dirs`
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    if (std::any_of(trusted.begin(), trusted.end(), [&](const auto &t) { return same_folder(dirs[i], t); }))
      continue;  // a trusted folder named again: loaded above
    untrusted.push_back(dirs[i]);
    index.push_back(i);
  }
  if (untrusted.empty()) return;
  auto at = [&](std::size_t k) { return "plugins.search_paths[" + std::to_string(index[k]) + "]"; };
  if (!PluginRegistry::scene_plugins_allowed()) {
    for (std::size_t k = 0; k < untrusted.size(); ++k)
      issues.push_back({at(k), json(untrusted[k]).dump(),
                        where + " names a plugin folder, and a plugin is code that runs with your rights: "
                                "it is loaded only with --allow-scene-plugins (or list the folder in "
                                "WETBED_PLUGIN_PATH)"});
    return;
  }
  const std::size_t before = registry.conflicts().size();
  for (std::size_t k = 0; k < untrusted.size(); ++k) {
    registry.load_untrusted_directories({untrusted[k]}, override_builtin);
    std::vector<std::string> names;
    for (const LoadedModel *m : registry.models())
      if (!m->trusted && m->library_path.rfind(fs::weakly_canonical(untrusted[k]).string() + "/", 0) == 0)
        names.push_back(std::string(m->desc->name) + "@" + m->desc->version);
    warnings.push_back({at(k), json(untrusted[k]).dump(),
                        "plugin code loaded from " + where + "'s folder (--allow-scene-plugins): " +
                            (names.empty() ? std::string("no models") : detail::join(names, ", "))});
  }
  for (std::size_t c = before; c < registry.conflicts().size(); ++c)
    issues.push_back({"plugins.search_paths", "",
                      registry.conflicts()[c].path + ": " + registry.conflicts()[c].reason +
                          ": a scene's plugin may not replace a trusted model silently; set "
                          "plugins.override_builtin: true to let it"});
}

Scene load_scene_json(json &scene, const std::string &origin, PluginRegistry &registry,
                      std::vector<Issue> issues) {
  namespace fs = std::filesystem;
  // Relative plugin folders are relative to the scene file; made absolute here so the
  // resolved scene (written beside the outputs) still points at them. Wrong types are
  // left for validation to report.
  std::vector<std::string> dirs;
  bool override_builtin = false;
  const fs::path folder = fs::absolute(fs::path(origin)).parent_path();
  if (scene.is_object() && scene.contains("plugins") && scene["plugins"].is_object()) {
    json &plugins = scene["plugins"];
    if (plugins.contains("search_paths") && plugins["search_paths"].is_array())
      for (json &p : plugins["search_paths"]) {
        if (!p.is_string() || p.get<std::string>().empty()) continue;
        fs::path dir(p.get<std::string>());
        if (dir.is_relative()) dir = (folder / dir).lexically_normal();
        p = dir.string();
        dirs.push_back(dir.string());
      }
    override_builtin = plugins.value("override_builtin", json(false)) == json(true);
  }
  std::vector<Issue> warnings;
  load_plugin_folders(dirs, override_builtin, "the scene", registry, issues, warnings);
  Scene s = detail::resolve_with(scene, registry, std::move(issues));
  s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());
  return s;
}

}  // namespace wetbed
