// Model schemas: the names of stages and parameter types, parameter defaults, and the
// JSON of each model that `wetbed plugins --json` and `wetbed describe MODEL` print.
#include "host/schema.hpp"

#include "host/strings.hpp"

#include <wetbed/kernel/registry.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wetbed {

const char *stage_name(wb_stage stage) {
  switch (stage) {
    case WB_STAGE_CONTACT_NORMAL:
      return "contact.normal";
    case WB_STAGE_COHESION:
      return "cohesion";
    case WB_STAGE_CONTACT_TANGENTIAL:
      return "contact.tangential";
    case WB_STAGE_ROLLING:
      return "rolling";
    case WB_STAGE_DRAG:
      return "drag";
    case WB_STAGE_ANALYSIS:
      return "analysis";
  }
  return "unknown";
}

nlohmann::json param_default(const wb_param &p) {
  if (!p.default_json) return nullptr;
  auto v = nlohmann::json::parse(p.default_json, nullptr, false);
  return v.is_discarded() ? nlohmann::json(nullptr) : v;
}

namespace host {

const char *param_type_name(int t) {
  switch (t) {
    case WB_PARAM_NUMBER:
      return "number";
    case WB_PARAM_INTEGER:
      return "integer";
    case WB_PARAM_BOOL:
      return "bool";
    case WB_PARAM_STRING:
      return "string";
    case WB_PARAM_NUMBER_LIST:
      return "number_list";
    case WB_PARAM_INTEGER_LIST:
      return "integer_list";
  }
  return nullptr;
}

bool is_numeric_type(wb_param_type t) {
  return t == WB_PARAM_NUMBER || t == WB_PARAM_INTEGER || t == WB_PARAM_NUMBER_LIST ||
         t == WB_PARAM_INTEGER_LIST;
}

namespace {

nlohmann::json param_json(const wb_param &p) {
  nlohmann::json j;
  j["name"] = p.name;
  j["type"] = param_type_name(p.type) ? param_type_name(p.type) : "unknown";
  j["unit"] = p.unit ? p.unit : "";
  if (is_numeric_type(p.type)) {
    if (std::isfinite(p.min)) j["min"] = p.min;
    if (std::isfinite(p.max)) j["max"] = p.max;
    j["min_exclusive"] = p.min_exclusive != 0;
    j["max_exclusive"] = p.max_exclusive != 0;
  }
  j["required"] = p.required != 0;
  j["default"] = param_default(p);
  if (p.choices) j["choices"] = split(p.choices, '|');
  j["doc"] = p.doc ? p.doc : "";
  return j;
}

// The model's descriptor as JSON: name, version, stage, family, library, doc, params, ...
nlohmann::json model_json(const LoadedModel &lm) {
  const wb_model_desc &m = *lm.desc;
  nlohmann::json j;
  j["name"] = m.name;
  j["version"] = m.version;
  j["stage"] = stage_name(m.stage);
  j["family"] = lm.family;
  j["library"] = lm.library_path;
  j["doc"] = m.doc ? m.doc : "";
  j["params"] = nlohmann::json::array();
  for (std::size_t k = 0; k < m.n_params; ++k) j["params"].push_back(param_json(m.params[k]));
  nlohmann::json fields = nlohmann::json::array();
  for (unsigned bit = 0; bit < 32; ++bit) {
    const std::uint32_t mask = 1u << bit;
    if (!(m.fields_read & mask)) continue;
    if (mask == WB_FIELD_ROLLING_VELOCITY)
      fields.push_back("rolling_velocity");
    else if (mask == WB_FIELD_LIQUID)
      fields.push_back("liquid");
    else if (mask == WB_FIELD_LIQUID_UNBRIDGED)
      fields.push_back("liquid_unbridged");
    else
      fields.push_back("bit" + std::to_string(bit));
  }
  j["fields_read"] = fields;
  j["history_slots"] = m.history_slots;
  j["knobs"] = nlohmann::json::array();
  for (std::size_t k = 0; k < m.n_knobs; ++k)
    j["knobs"].push_back({{"param", m.knobs[k].param}, {"doc", m.knobs[k].doc ? m.knobs[k].doc : ""}});
  return j;
}

}  // namespace
}  // namespace host

nlohmann::json PluginRegistry::to_json() const {
  nlohmann::json j;
  j["host"] = {
      {"abi_major", WB_ABI_MAJOR}, {"abi_minor", WB_ABI_MINOR}, {"fingerprint", WB_BUILD_FINGERPRINT}};
  std::vector<const LoadedModel *> sorted = models();
  std::stable_sort(sorted.begin(), sorted.end(), [](const LoadedModel *a, const LoadedModel *b) {
    if (a->desc->stage != b->desc->stage) return a->desc->stage < b->desc->stage;
    return std::strcmp(a->desc->name, b->desc->name) < 0;
  });
  j["models"] = nlohmann::json::array();
  for (const auto *m : sorted) j["models"].push_back(host::model_json(*m));
  j["failures"] = nlohmann::json::array();
  for (const auto &f : failures_) j["failures"].push_back({{"path", f.path}, {"reason", f.reason}});
  j["searched"] = searched_;
  return j;
}

std::optional<nlohmann::json> PluginRegistry::describe(std::string_view name) const {
  const LoadedModel *m = find(name);
  if (!m) return std::nullopt;
  return host::model_json(*m);
}

}  // namespace wetbed
