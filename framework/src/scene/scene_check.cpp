// Helpers for scene validation: paths, value text, bounds, typed field checks.
#include "scene/scene_check.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <limits>

namespace wetbed::detail {

std::string path_key(const std::string &base, std::string_view key) {
  if (base.empty()) return std::string(key);
  std::string p = base;
  p += '.';
  p += key;
  return p;
}

std::string path_index(const std::string &base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

std::optional<std::size_t> parse_index(std::string_view digits) {
  std::size_t i = 0;
  const char *end = digits.data() + digits.size();
  const auto [stop, ec] = std::from_chars(digits.data(), end, i);
  if (digits.empty() || ec != std::errc() || stop != end) return std::nullopt;
  return i;
}

namespace {
// Appends v's JSON text to `out` until `out` is past `max` characters: a value of a
// million elements (or nested thousands deep) is never printed whole, only its start.
void dump_prefix(const json &v, std::string &out, std::size_t max) {
  if (out.size() > max) return;
  if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const json &e : v) {
      if (out.size() > max) return;
      if (!first) out += ',';
      first = false;
      dump_prefix(e, out, max);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (out.size() > max) return;
      if (!first) out += ',';
      first = false;
      out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ':';
      dump_prefix(it.value(), out, max);
    }
    out += '}';
  } else {
    out += v.dump(-1, ' ', false, json::error_handler_t::replace);
  }
}
}  // namespace

std::string value_text(const json &v) {
  constexpr std::size_t kMax = 120;
  std::string s;
  dump_prefix(v, s, kMax);
  if (s.size() > kMax) s = s.substr(0, kMax - 3) + "...";
  return s;
}

std::string num_text(double x) {
  if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  return json(x).dump();  // shortest text that reads back as the same double
}

std::string join(const std::vector<std::string> &words, std::string_view sep) {
  std::string s;
  for (const auto &w : words) {
    if (!s.empty()) s += sep;
    s += w;
  }
  return s;
}

std::string suggestion(const std::string &word, const std::vector<std::string> &candidates) {
  std::string best = did_you_mean(word, candidates);
  return best.empty() ? std::string() : "; did you mean '" + best + "'?";
}

std::string type_name(const json &v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return "an integer";
    case json::value_t::number_float:
      return "a number";
    default:
      return "a value of another type";
  }
}

bool Bound::contains(double x) const {
  if (std::isnan(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Bound::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("must be in ") + (lo_open ? "(" : "[") + num_text(lo) + ", " + num_text(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return std::string("must be ") + (lo_open ? "> " : ">= ") + num_text(lo);
  if (has_hi) return std::string("must be ") + (hi_open ? "< " : "<= ") + num_text(hi);
  return "must be a finite number";
}

const json *Obj::get(std::string_view key) const {
  if (!j) return nullptr;
  auto it = j->find(key);
  return it == j->end() ? nullptr : &*it;
}

void Checker::error(const std::string &path, const json *value, const std::string &message) {
  issues_.push_back(Issue{path, value ? value_text(*value) : std::string(), message});
}

Obj Checker::object(const json *v, const std::string &path, const std::vector<Key> &keys,
                    std::string_view context) {
  if (!v) return {};
  if (!v->is_object()) {
    error(path, v, "expected an object, got " + type_name(*v));
    return {};
  }
  std::vector<std::string> allowed;
  allowed.reserve(keys.size());
  for (const Key &k : keys) allowed.emplace_back(k.name);
  for (auto it = v->begin(); it != v->end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    std::string msg = "unknown key '" + it.key() + "'";
    if (!context.empty()) msg += std::string(" ") + std::string(context);
    const std::string hint = suggestion(it.key(), allowed);
    msg += hint + (hint.empty() ? "; allowed keys: " : " Allowed keys: ") + join(allowed);
    error(path_key(path, it.key()), &it.value(), msg);
  }
  for (const Key &k : keys)
    if (k.required && !v->contains(k.name))
      error(path_key(path, k.name), nullptr, std::string("missing required key '") + k.name + "'");
  return Obj{v, path};
}

std::optional<double> Checker::number(const json &v, const std::string &path, Bound b) {
  if (!v.is_number()) {
    error(path, &v, "expected a number, got " + type_name(v));
    return std::nullopt;
  }
  const double x = v.get<double>();
  if (!b.contains(x)) {
    error(path, &v, b.describe());
    return std::nullopt;
  }
  return x;
}

std::optional<std::int64_t> Checker::integer(const json &v, const std::string &path, Bound b) {
  std::optional<std::int64_t> n;
  if (v.is_number_integer() && !v.is_number_unsigned()) {
    n = v.get<std::int64_t>();
  } else if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      n = static_cast<std::int64_t>(v.get<std::uint64_t>());
  } else if (v.is_number_float()) {
    // 1e4 is a float in JSON but an exact integer; accept it.
    const double x = v.get<double>();
    if (x == std::floor(x) && std::fabs(x) < 9.0e15) n = static_cast<std::int64_t>(x);
  }
  if (!n) {
    error(path, &v, "expected an integer, got " + type_name(v));
    return std::nullopt;
  }
  if (!b.contains(static_cast<double>(*n))) {
    error(path, &v, b.describe());
    return std::nullopt;
  }
  return n;
}

std::optional<Vec3> Checker::vec3(const json &v, const std::string &path) {
  bool ok = v.is_array() && v.size() == 3;
  if (ok)
    for (const auto &e : v) ok = ok && e.is_number();
  if (!ok) {
    error(path, &v, "expected an array of 3 numbers");
    return std::nullopt;
  }
  return Vec3{v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

const json *Checker::array(const json *v, const std::string &path) {
  if (!v) return nullptr;
  if (!v->is_array()) {
    error(path, v, "expected an array, got " + type_name(*v));
    return nullptr;
  }
  return v;
}

std::optional<double> Checker::number(const Obj &o, std::string_view key, Bound b) {
  const json *v = o.get(key);
  return v ? number(*v, o.at(key), b) : std::nullopt;
}

std::optional<std::int64_t> Checker::integer(const Obj &o, std::string_view key, Bound b) {
  const json *v = o.get(key);
  return v ? integer(*v, o.at(key), b) : std::nullopt;
}

std::optional<Vec3> Checker::vec3(const Obj &o, std::string_view key) {
  const json *v = o.get(key);
  return v ? vec3(*v, o.at(key)) : std::nullopt;
}

std::optional<bool> Checker::boolean(const Obj &o, std::string_view key) {
  const json *v = o.get(key);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) {
    error(o.at(key), v, "expected true or false, got " + type_name(*v));
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<std::string> Checker::string(const Obj &o, std::string_view key) {
  const json *v = o.get(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) {
    error(o.at(key), v, "expected a string, got " + type_name(*v));
    return std::nullopt;
  }
  return v->get<std::string>();
}

}  // namespace wetbed::detail
