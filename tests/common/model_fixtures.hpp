// Registry-driven invariant suites: the models of a stage as the loaded plugin lists them,
// and the lookup of each model's test fixture, so that a model without a fixture FAILS
// (named) instead of being skipped by a hand-written list.
//
//   const std::map<std::string, MyFixture> kFixtures{{"beetstra", {...}}, ...};
//   INSTANTIATE_TEST_SUITE_P(Registry, EveryX, ::testing::ValuesIn(
//       wbtest::stage_models_or_empty([] { return &drag::registry(); }, {WB_STAGE_DRAG})),
//       wbtest::model_param_name);
//   TEST_P(EveryX, Y) { const MyFixture *f = wbtest::fixture_for(kFixtures, GetParam());
//                       ASSERT_NE(f, nullptr) << wbtest::no_fixture_message(...); ... }
//
// The parameter list is taken when the test binary starts (ctest lists it at build time),
// so each suite also has a plain test that asks the registry again at run time
// (wbtest::missing_fixtures): a model added to a plugin without relinking the test binary
// still fails that test.
#pragma once

#include <wetbed/kernel/registry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace wbtest {

// Names of the registry's models whose stage is one of `stages`, in the registry's order.
inline std::vector<std::string> stage_models(const wetbed::PluginRegistry &reg,
                                             std::initializer_list<wb_stage> stages) {
  std::vector<std::string> names;
  for (const wetbed::LoadedModel *m : reg.models())
    if (std::find(stages.begin(), stages.end(), m->desc->stage) != stages.end())
      names.emplace_back(m->desc->name);
  return names;
}

// As stage_models, for INSTANTIATE_TEST_SUITE_P: a library that fails to load gives no
// parameters here (gtest then reports the suite as uninstantiated) instead of aborting
// the listing; the suite's run-time coverage test loads it again and fails with the reason.
inline std::vector<std::string> stage_models_or_empty(
    const std::function<const wetbed::PluginRegistry *()> &registry, std::initializer_list<wb_stage> stages) {
  try {
    return stage_models(*registry(), stages);
  } catch (const std::exception &) {
    return {};
  }
}

// The fixture of `name`, or nullptr when the table has none.
template <class Fixture>
const Fixture *fixture_for(const std::map<std::string, Fixture> &table, const std::string &name) {
  const auto it = table.find(name);
  return it == table.end() ? nullptr : &it->second;
}

// Models without a fixture in the table.
template <class Fixture>
std::vector<std::string> missing_fixtures(const std::vector<std::string> &models,
                                          const std::map<std::string, Fixture> &table) {
  std::vector<std::string> missing;
  for (const auto &m : models)
    if (!table.count(m)) missing.push_back(m);
  return missing;
}

// Fixtures whose model is not in the list (renamed or removed models: a stale table entry
// would otherwise test nothing without anyone noticing).
template <class Fixture>
std::vector<std::string> stale_fixtures(const std::vector<std::string> &models,
                                        const std::map<std::string, Fixture> &table) {
  std::vector<std::string> stale;
  for (const auto &[name, f] : table)
    if (std::find(models.begin(), models.end(), name) == models.end()) stale.push_back(name);
  return stale;
}

// "drag model 'x' (libwetbed_drag.so) has no fixture: add one to kFixtures in FILE (WHAT)"
inline std::string no_fixture_message(const std::string &family, const std::string &model,
                                      const std::string &library, const std::string &where,
                                      const std::string &what) {
  return family + " model '" + model + "' (" + library + ") has no fixture: add one to " + where + " (" +
         what + ")";
}

inline std::string joined(const std::vector<std::string> &v) {
  std::string s;
  for (const auto &x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// gtest parameter names must be [A-Za-z0-9_]: model names are mapped onto that.
inline std::string model_param_name(const ::testing::TestParamInfo<std::string> &info) {
  std::string s = info.param;
  for (char &c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
  return s;
}

}  // namespace wbtest
