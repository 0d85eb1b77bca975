// Checks of what a plugin hands the host, before any model is used: the ABI stamp and
// build fingerprint, the plugin's table (wb_plugin_desc), and each wb_model_desc with
// its parameters and their defaults. Every problem is a one-line reason.
#include "host/descriptor_check.hpp"

#include "host/schema.hpp"
#include "host/strings.hpp"

#include <wetbed/kernel/registry.hpp>

#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <set>
#include <sstream>
#include <utility>

namespace wetbed::host {

namespace {

bool valid_stage(int s) {
  return s == WB_STAGE_CONTACT_NORMAL || s == WB_STAGE_COHESION || s == WB_STAGE_CONTACT_TANGENTIAL ||
         s == WB_STAGE_ROLLING || s == WB_STAGE_DRAG || s == WB_STAGE_ANALYSIS;
}

bool is_pair_stage(wb_stage s) {
  return s == WB_STAGE_CONTACT_NORMAL || s == WB_STAGE_COHESION || s == WB_STAGE_CONTACT_TANGENTIAL ||
         s == WB_STAGE_ROLLING;
}

// ---- the build fingerprint -------------------------------------------------------------
std::string hard_part(const std::string &fp) { return fp.substr(0, fp.find('|')); }
std::string soft_part(const std::string &fp) {
  const auto bar = fp.find('|');
  return bar == std::string::npos ? std::string() : fp.substr(bar + 1);
}
// The informational fields agree when every key both sides report has the same value.
// "na" means the side could not tell: plugin_abi.h tests _GLIBCXX_USE_CXX11_ABI, which
// is only defined once a C++ standard header has been included, so a plugin that
// includes plugin_abi.h first reports "glibcxx11abi=na" while its ABI is the same.
bool soft_parts_agree(const std::string &a, const std::string &b) {
  auto fields = [](const std::string &s) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto &kv : split(s, ';')) {
      const auto eq = kv.find('=');
      out.emplace_back(kv.substr(0, eq), eq == std::string::npos ? "" : kv.substr(eq + 1));
    }
    return out;
  };
  const auto fa = fields(a), fb = fields(b);
  for (const auto &[ka, va] : fa)
    for (const auto &[kb, vb] : fb)
      if (ka == kb && va != vb && va != "na" && vb != "na") return false;
  return true;
}

// ---- one model descriptor ----------------------------------------------------------------
// A range bound may be infinite (open-ended), never NaN.
bool finite_or_inf(double v) { return !std::isnan(v); }

// Checks one default value against its parameter's type, range and choices.
std::string check_value(const wb_param &p, const nlohmann::json &v) {
  auto in_range = [&](double x) {
    if (std::isnan(x)) return false;
    if (p.min_exclusive ? !(x > p.min) : !(x >= p.min)) return false;
    if (p.max_exclusive ? !(x < p.max) : !(x <= p.max)) return false;
    return true;
  };
  auto range_text = [&] {
    std::ostringstream s;
    s << (p.min_exclusive ? "(" : "[") << p.min << ", " << p.max << (p.max_exclusive ? ")" : "]");
    return s.str();
  };
  auto check_number = [&](const nlohmann::json &x, bool integer) -> std::string {
    if (integer ? !x.is_number_integer() : !x.is_number()) return integer ? "not an integer" : "not a number";
    const double val = x.get<double>();
    if (!in_range(val)) return "outside " + range_text();
    return "";
  };
  switch (p.type) {
    case WB_PARAM_NUMBER:
      return check_number(v, false);
    case WB_PARAM_INTEGER:
      return check_number(v, true);
    case WB_PARAM_BOOL:
      return v.is_boolean() ? "" : "not a bool";
    case WB_PARAM_STRING: {
      if (!v.is_string()) return "not a string";
      if (p.choices) {
        const auto allowed = split(p.choices, '|');
        if (std::find(allowed.begin(), allowed.end(), v.get<std::string>()) == allowed.end())
          return "not one of " + std::string(p.choices);
      }
      return "";
    }
    case WB_PARAM_NUMBER_LIST:
    case WB_PARAM_INTEGER_LIST: {
      if (!v.is_array()) return "not an array";
      for (const auto &x : v)
        if (auto r = check_number(x, p.type == WB_PARAM_INTEGER_LIST); !r.empty())
          return "element " + x.dump() + " " + r;
      return "";
    }
  }
  return "unknown type";
}

std::string check_params(const wb_model_desc &m) {
  if (m.n_params > 0 && !m.params) return "n_params is " + std::to_string(m.n_params) + " but params is NULL";
  std::set<std::string> seen;
  for (std::size_t k = 0; k < m.n_params; ++k) {
    const wb_param &p = m.params[k];
    const std::string where = "parameter #" + std::to_string(k);
    if (!p.name || !*p.name) return where + " has no name";
    const std::string pn = "parameter '" + std::string(p.name) + "'";
    if (!seen.insert(p.name).second) return pn + " is declared twice";
    if (!param_type_name(p.type)) return pn + " has invalid type " + std::to_string(static_cast<int>(p.type));
    if (is_numeric_type(p.type)) {
      if (!finite_or_inf(p.min) || !finite_or_inf(p.max) || p.min > p.max)
        return pn + " has an empty or invalid range";
    }
    if (p.choices && p.type != WB_PARAM_STRING) return pn + " has choices but is not a string";
    if (p.required && p.default_json) return pn + " is required but has a default";
    if (!p.required && !p.default_json) return pn + " is optional but has no default";
    if (p.default_json) {
      const auto v = nlohmann::json::parse(p.default_json, nullptr, false);
      if (v.is_discarded()) return pn + " default '" + std::string(p.default_json) + "' is not valid JSON";
      // a null default means "not set": the model falls back to another value (documented)
      if (!v.is_null())
        if (auto r = check_value(p, v); !r.empty()) return pn + " default " + v.dump() + " is " + r;
    }
  }
  return "";
}

std::string check_model(const wb_model_desc &m, std::size_t index) {
  if (!m.name || !*m.name) return "model #" + std::to_string(index) + " has no name";
  const std::string mn = "model '" + std::string(m.name) + "'";
  if (!m.version || !*m.version) return mn + " has no version";
  if (!valid_stage(static_cast<int>(m.stage)))
    return mn + " has invalid stage " + std::to_string(static_cast<int>(m.stage));
  if (!m.create || !m.destroy) return mn + " lacks create/destroy";
  if (is_pair_stage(m.stage) && !m.compute_pairs)
    return mn + " is a " + stage_name(m.stage) + " model without compute_pairs";
  if (m.stage == WB_STAGE_COHESION && !(m.fields_read & WB_FIELD_BRIDGE))
    return mn + " is a cohesion model that does not declare WB_FIELD_BRIDGE (it could not see its bridges)";
  if (m.stage == WB_STAGE_ANALYSIS && !m.analyze) return mn + " is an analysis model without analyze";
  if (m.stage == WB_STAGE_DRAG && !m.compute_particles)
    return mn + " is a drag model without compute_particles";
  if ((m.get_state == nullptr) != (m.set_state == nullptr))
    return mn + " has only one of get_state/set_state";
  if (m.n_knobs > 0 && !m.knobs) return mn + ": n_knobs is set but knobs is NULL";
  for (std::size_t k = 0; k < m.n_knobs; ++k)
    if (!m.knobs[k].param || !*m.knobs[k].param)
      return mn + ": knob #" + std::to_string(k) + " names no parameter";
  if (auto r = check_params(m); !r.empty()) return mn + ": " + r;
  return "";
}

}  // namespace

std::string check_stamp(const wb_abi_stamp &stamp, const std::string &file) {
  const std::string fp(stamp.fingerprint, strnlen(stamp.fingerprint, sizeof stamp.fingerprint));
  if (stamp.abi_major != WB_ABI_MAJOR)
    return "ABI major version " + std::to_string(stamp.abi_major) + " does not match the host's " +
           std::to_string(WB_ABI_MAJOR) + " (rebuild the plugin against this wetbed)";
  if (stamp.abi_minor > WB_ABI_MINOR)
    return "ABI version " + std::to_string(stamp.abi_major) + "." + std::to_string(stamp.abi_minor) +
           " is newer than the host's " + std::to_string(WB_ABI_MAJOR) + "." + std::to_string(WB_ABI_MINOR) +
           " (update wetbed)";
  const std::string host_fp = WB_BUILD_FINGERPRINT;
  if (hard_part(fp) != hard_part(host_fp))
    return "build fingerprint mismatch: plugin '" + hard_part(fp) + "', host '" + hard_part(host_fp) + "'";
  if (!soft_parts_agree(soft_part(fp), soft_part(host_fp)))
    spdlog::warn(
        "plugin {} was built with '{}', the host with '{}' (informational: only C crosses "
        "the boundary)",
        file, soft_part(fp), soft_part(host_fp));
  return "";
}

std::string check_plugin_desc(const wb_plugin_desc *desc, const wb_abi_stamp &stamp) {
  if (!desc) return "entry point returned no descriptor";
  if (desc->abi_major != stamp.abi_major || desc->abi_minor != stamp.abi_minor)
    return "descriptor ABI " + std::to_string(desc->abi_major) + "." + std::to_string(desc->abi_minor) +
           " differs from the stamp's " + std::to_string(stamp.abi_major) + "." +
           std::to_string(stamp.abi_minor);
  if (!desc->library || !*desc->library) return "descriptor has no family name";
  if (desc->n_models == 0 || !desc->models) return "library declares no models";
  // The descriptors are read with the plugin's own stride: a plugin built against an
  // older minor has a shorter wb_model_desc, whose missing fields read as zero here.
  constexpr std::size_t kMinDescSize = offsetof(wb_model_desc, analyze) + sizeof(void *);
  if (desc->model_desc_size < kMinDescSize)
    return "descriptor states a model descriptor size of " + std::to_string(desc->model_desc_size) +
           " bytes, less than the " + std::to_string(kMinDescSize) + " of ABI " +
           std::to_string(WB_ABI_MAJOR) + ".0";
  return "";
}

std::string check_models(const std::vector<std::shared_ptr<const wb_model_desc>> &models) {
  std::set<std::string> names;
  for (std::size_t k = 0; k < models.size(); ++k) {
    if (auto r = check_model(*models[k], k); !r.empty()) return r;
    if (!names.insert(models[k]->name).second)
      return "model '" + std::string(models[k]->name) + "' is defined twice in this library";
  }
  return "";
}

}  // namespace wetbed::host
