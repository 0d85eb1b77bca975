// Validation of one model's parameters against the wb_param table of its plugin.
#include "scene/scene_check.hpp"

#include <algorithm>

namespace wetbed {

using detail::Bound;
using detail::Checker;
using detail::json;
using detail::path_index;
using detail::path_key;

namespace {

Bound param_bound(const wb_param &p) {
  Bound b;
  if (!std::isnan(p.min)) b.lo = p.min;
  if (!std::isnan(p.max)) b.hi = p.max;
  b.lo_open = p.min_exclusive != 0;
  b.hi_open = p.max_exclusive != 0;
  return b;
}

std::vector<std::string> split_choices(const char *choices) {
  std::vector<std::string> out;
  if (!choices) return out;
  std::string_view s(choices);
  while (true) {
    const auto bar = s.find('|');
    out.emplace_back(s.substr(0, bar));
    if (bar == std::string_view::npos) break;
    s.remove_prefix(bar + 1);
  }
  return out;
}

std::string with_unit(const std::string &msg, const wb_param &p) {
  if (!p.unit || !*p.unit || std::string_view(p.unit) == "1") return msg;
  return msg + " " + p.unit;
}

// One element of a number or integer parameter (also each element of a list).
std::optional<json> check_scalar(const wb_param &p, bool integral, const json &v, const std::string &path,
                                 Checker &c) {
  const Bound b = param_bound(p);
  // Type first without the bound, so the range message can carry the unit.
  if (integral) {
    auto n = c.integer(v, path);
    if (!n) return std::nullopt;
    if (!b.contains(static_cast<double>(*n))) {
      c.error(path, &v, with_unit(b.describe(), p));
      return std::nullopt;
    }
    return json(*n);
  }
  auto x = c.number(v, path);
  if (!x) return std::nullopt;
  if (!b.contains(*x)) {
    c.error(path, &v, with_unit(b.describe(), p));
    return std::nullopt;
  }
  return v;
}

std::optional<json> check_param(const wb_param &p, const json &v, const std::string &path, Checker &c) {
  // A default of null means "unset" (e.g. wall_friction: the same as friction); null is
  // then also accepted when given, so a resolved scene reads back unchanged.
  if (v.is_null() && p.default_json && json::parse(p.default_json, nullptr, false).is_null()) return v;
  switch (p.type) {
    case WB_PARAM_NUMBER:
      return check_scalar(p, false, v, path, c);
    case WB_PARAM_INTEGER:
      return check_scalar(p, true, v, path, c);
    case WB_PARAM_BOOL:
      if (!v.is_boolean()) {
        c.error(path, &v, "expected true or false, got " + detail::type_name(v));
        return std::nullopt;
      }
      return v;
    case WB_PARAM_STRING: {
      if (!v.is_string()) {
        c.error(path, &v, "expected a string, got " + detail::type_name(v));
        return std::nullopt;
      }
      const auto choices = split_choices(p.choices);
      const auto s = v.get<std::string>();
      if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
        c.error(path, &v, "must be one of " + detail::join(choices) + detail::suggestion(s, choices));
        return std::nullopt;
      }
      return v;
    }
    case WB_PARAM_NUMBER_LIST:
    case WB_PARAM_INTEGER_LIST: {
      const bool integral = p.type == WB_PARAM_INTEGER_LIST;
      if (!v.is_array()) {
        c.error(path, &v,
                std::string("expected an array of ") + (integral ? "integers" : "numbers") + ", got " +
                    detail::type_name(v));
        return std::nullopt;
      }
      json out = json::array();
      bool ok = true;
      for (std::size_t i = 0; i < v.size(); ++i) {
        auto e = check_scalar(p, integral, v[i], path_index(path, i), c);
        if (e) out.push_back(*e);
        ok = ok && e.has_value();
      }
      if (!ok) return std::nullopt;
      return out;
    }
  }
  c.error(path, &v,
          "the plugin declares an unknown parameter type " + std::to_string(static_cast<int>(p.type)));
  return std::nullopt;
}

}  // namespace

json validate_model_params(const wb_model_desc &desc, const json &given, const std::string &path,
                           std::vector<Issue> &issues, const std::vector<std::string> &host_keys) {
  Checker c(issues);
  json out = json::object();
  const std::string model = desc.name ? desc.name : "?";
  if (!given.is_object()) {
    c.error(path, &given, "expected an object: {\"model\": NAME, parameters...}");
    return out;
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < desc.n_params; ++i) names.emplace_back(desc.params[i].name);

  for (auto it = given.begin(); it != given.end(); ++it) {
    const std::string &key = it.key();
    if (std::find(host_keys.begin(), host_keys.end(), key) != host_keys.end()) continue;
    if (std::find(names.begin(), names.end(), key) != names.end()) continue;
    std::string msg = "unknown parameter '" + key + "' for model '" + model + "'";
    const std::string hint = detail::suggestion(key, names);
    if (names.empty())
      msg += "; this model takes no parameters";
    else
      msg += hint + (hint.empty() ? "; " : " ") + "Parameters: " + detail::join(names);
    c.error(path_key(path, key), &it.value(), msg);
  }

  for (std::size_t i = 0; i < desc.n_params; ++i) {
    const wb_param &p = desc.params[i];
    const std::string ppath = path_key(path, p.name);
    auto it = given.find(p.name);
    if (it != given.end()) {
      if (auto v = check_param(p, *it, ppath, c)) out[p.name] = *v;
      continue;
    }
    if (p.required || !p.default_json) {
      if (p.required) {
        std::string msg = "missing required parameter '" + std::string(p.name) + "'";
        if (p.unit && *p.unit && std::string_view(p.unit) != "1") msg += std::string(" (") + p.unit + ")";
        msg += " of model '" + model + "'";
        if (p.doc && *p.doc) msg += std::string(": ") + p.doc;
        c.error(ppath, nullptr, msg);
      }
      continue;  // optional without a default: left out, the model handles absence
    }
    // The default comes from the plugin; check it as if given, so a plugin bug shows
    // as an issue instead of reaching create().
    json def;
    try {
      def = json::parse(p.default_json);
    } catch (const json::exception &) {  // parse_error, or out_of_range for 1e400
      c.error(ppath, nullptr, "model '" + model + "' declares a default that is not JSON: " + p.default_json);
      continue;
    }
    std::vector<Issue> bad;
    Checker cd(bad);
    auto v = check_param(p, def, ppath, cd);
    for (Issue &b : bad) {
      b.message = "the default of model '" + model + "' is invalid: " + b.message;
      issues.push_back(std::move(b));
    }
    if (v) out[p.name] = *v;
  }
  return out;
}

}  // namespace wetbed
