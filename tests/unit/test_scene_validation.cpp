// Scene validation: every class of error gives an Issue with the right JSON path, the
// offending value and a helpful message; all issues are collected at once.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <gtest/gtest.h>

#include "run_helpers.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using nlohmann::json;
using namespace wetbed;

namespace {

// the build's plugins, loaded once (tests/common/run_helpers.hpp)
using wbtest::registry;

// A small valid scene; each test breaks one thing.
json base_scene() {
  return json::parse(R"({
    "schema_version": 1,
    "domain": {"lo": [0, 0, 0], "hi": [0.1, 0.1, 0.2]},
    "time": {"dt": 1e-5, "end": 0.01},
    "materials": {"glass": {"density": 2500, "diameter": 0.002},
                  "steel": {"density": 7800, "diameter": 0.003}},
    "particles": [{"material": "glass", "insert": "random_pack", "count": 100}],
    "walls": "box",
    "effects": {"contact": {"normal": {"model": "linear_spring_dashpot", "k": 1000,
                                       "restitution": 0.9}}}
  })");
}

std::vector<Issue> issues_of(const json &scene) {
  try {
    resolve_scene(scene, registry());
  } catch (const InputError &e) {
    return e.issues();
  }
  return {};
}

std::string dump(const std::vector<Issue> &issues) {
  std::string s;
  for (const auto &i : issues) s += "  " + i.str() + "\n";
  return s;
}

// The issue at `path`; fails the test when there is none.
Issue issue_at(const std::vector<Issue> &issues, const std::string &path) {
  for (const auto &i : issues)
    if (i.path == path) return i;
  ADD_FAILURE() << "no issue at '" << path << "'; issues:\n" << dump(issues);
  return {};
}

bool contains(const std::string &s, const std::string &part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(SceneValidation, PluginsAreAvailable) {
  ASSERT_NE(registry().find("linear_spring_dashpot"), nullptr)
      << "contact plugin not found in " << WETBED_TEST_PLUGIN_DIR;
  ASSERT_NE(registry().find("coulomb_history"), nullptr);
}

TEST(SceneValidation, BaseSceneIsValid) {
  const auto issues = issues_of(base_scene());
  EXPECT_TRUE(issues.empty()) << dump(issues);
}

TEST(SceneValidation, WrongTypeNumber) {
  json s = base_scene();
  s["time"]["dt"] = "fast";
  const Issue i = issue_at(issues_of(s), "time.dt");
  EXPECT_TRUE(contains(i.message, "expected a number")) << i.str();
  EXPECT_EQ(i.value, "\"fast\"");
}

TEST(SceneValidation, WrongTypeVector) {
  json s = base_scene();
  s["domain"]["lo"] = json::array({0, 0});
  s["gravity"] = "down";
  const auto issues = issues_of(s);
  EXPECT_TRUE(contains(issue_at(issues, "domain.lo").message, "expected an array of 3 numbers"));
  EXPECT_EQ(issue_at(issues, "domain.lo").value, "[0,0]");
  EXPECT_TRUE(contains(issue_at(issues, "gravity").message, "expected an array of 3 numbers"));
}

TEST(SceneValidation, WrongTypeInteger) {
  json s = base_scene();
  s["particles"][0]["count"] = 10.5;
  const Issue i = issue_at(issues_of(s), "particles[0].count");
  EXPECT_TRUE(contains(i.message, "expected an integer")) << i.str();
  EXPECT_EQ(i.value, "10.5");
}

TEST(SceneValidation, OutOfRange) {
  json s = base_scene();
  s["time"]["dt"] = -1e-5;
  s["materials"]["glass"]["density"] = 0;
  s["effects"]["contact"]["normal"]["restitution"] = 1.5;
  s["particles"][0]["seed"] = -3;
  const auto issues = issues_of(s);
  EXPECT_EQ(issue_at(issues, "time.dt").message, "must be > 0");
  EXPECT_EQ(issue_at(issues, "time.dt").value, "-1e-05");
  EXPECT_EQ(issue_at(issues, "materials.glass.density").message, "must be > 0");
  EXPECT_EQ(issue_at(issues, "particles[0].seed").message, "must be >= 0");
  // restitution is declared in (0, 1] by the plugin
  const Issue e = issue_at(issues, "effects.contact.normal.restitution");
  EXPECT_TRUE(contains(e.message, "must be in (0, 1]")) << e.str();
  EXPECT_EQ(e.value, "1.5");
}

TEST(SceneValidation, EndBeforeDt) {
  json s = base_scene();
  s["time"]["end"] = 1e-6;
  const Issue i = issue_at(issues_of(s), "time.end");
  EXPECT_TRUE(contains(i.message, "must be >= time.dt")) << i.str();
}

TEST(SceneValidation, SchemaVersion) {
  json s = base_scene();
  s["schema_version"] = 2;
  EXPECT_TRUE(contains(issue_at(issues_of(s), "schema_version").message, "must be 1"));
}

TEST(SceneValidation, UnknownKeySuggestsAllowedKey) {
  json s = base_scene();
  s["neighbour"] = {{"skn", 1e-4}};
  s["domain"]["high"] = json::array({1, 1, 1});
  s["particles"][0]["cuont"] = 3;
  const auto issues = issues_of(s);
  Issue i = issue_at(issues, "neighbour.skn");
  EXPECT_TRUE(contains(i.message, "unknown key 'skn'")) << i.str();
  EXPECT_TRUE(contains(i.message, "did you mean 'skin'?")) << i.str();
  EXPECT_TRUE(contains(i.message, "skin, sort_every")) << i.str();
  EXPECT_TRUE(contains(issue_at(issues, "domain.high").message, "did you mean 'hi'?"));
  i = issue_at(issues, "particles[0].cuont");
  EXPECT_TRUE(contains(i.message, "did you mean 'count'?")) << i.str();
  EXPECT_TRUE(contains(i.message, "for insert 'random_pack'")) << i.str();
}

TEST(SceneValidation, KeyOfAnotherInsertModeIsUnknown) {
  json s = base_scene();
  s["particles"][0]["spacing"] = 0.003;  // a lattice key
  const Issue i = issue_at(issues_of(s), "particles[0].spacing");
  EXPECT_TRUE(contains(i.message, "unknown key 'spacing' for insert 'random_pack'")) << i.str();
}

TEST(SceneValidation, MisspelledTopLevelKey) {
  json s = base_scene();
  s["materals"] = s["materials"];
  s.erase("materials");
  const auto issues = issues_of(s);
  EXPECT_TRUE(contains(issue_at(issues, "materals").message, "did you mean 'materials'?"));
  EXPECT_TRUE(contains(issue_at(issues, "materials").message, "missing required key 'materials'"));
  // the particle set's material cannot be found either
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].material").message, "unknown material"));
}

TEST(SceneValidation, MissingRequiredFields) {
  json s = base_scene();
  s["time"].erase("dt");
  s.erase("effects");
  s["particles"][0].erase("count");
  const auto issues = issues_of(s);
  EXPECT_EQ(issue_at(issues, "time.dt").message, "missing required key 'dt'");
  EXPECT_EQ(issue_at(issues, "time.dt").value, "");
  EXPECT_EQ(issue_at(issues, "effects").message, "missing required key 'effects'");
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].count").message, "missing required key"));
}

TEST(SceneValidation, UnknownModelSuggestsName) {
  json s = base_scene();
  s["effects"]["contact"]["normal"]["model"] = "linear_spring_dashpt";
  const Issue i = issue_at(issues_of(s), "effects.contact.normal.model");
  EXPECT_TRUE(contains(i.message, "did you mean 'linear_spring_dashpot'?")) << i.str();
  EXPECT_EQ(i.value, "\"linear_spring_dashpt\"");
}

TEST(SceneValidation, ModelOfWrongStageNamesItsStage) {
  json s = base_scene();
  s["effects"]["contact"]["normal"] = {{"model", "coulomb_history"}, {"k", 1}, {"friction", 0.3}};
  const Issue i = issue_at(issues_of(s), "effects.contact.normal.model");
  EXPECT_TRUE(contains(i.message, "contact.tangential")) << i.str();
}

TEST(SceneValidation, ModelParametersCheckedAgainstPluginSchema) {
  json s = base_scene();
  json &n = s["effects"]["contact"]["normal"];
  n.erase("restitution");
  n["restitutoin"] = 0.9;
  n["tensile_clip"] = "yes";
  const auto issues = issues_of(s);
  Issue i = issue_at(issues, "effects.contact.normal.restitutoin");
  EXPECT_TRUE(contains(i.message, "unknown parameter 'restitutoin'")) << i.str();
  EXPECT_TRUE(contains(i.message, "did you mean 'restitution'?")) << i.str();
  i = issue_at(issues, "effects.contact.normal.restitution");
  EXPECT_TRUE(contains(i.message, "missing required parameter 'restitution'")) << i.str();
  i = issue_at(issues, "effects.contact.normal.tensile_clip");
  EXPECT_TRUE(contains(i.message, "expected true or false")) << i.str();
}

TEST(SceneValidation, MissingModelName) {
  json s = base_scene();
  s["effects"]["contact"]["normal"].erase("model");
  const Issue i = issue_at(issues_of(s), "effects.contact.normal.model");
  EXPECT_TRUE(contains(i.message, "missing required key 'model'")) << i.str();
  EXPECT_TRUE(contains(i.message, "linear_spring_dashpot")) << i.str();
}

TEST(SceneValidation, UnknownMaterialSuggestsDefinedOne) {
  json s = base_scene();
  s["particles"][0]["material"] = "glas";
  const Issue i = issue_at(issues_of(s), "particles[0].material");
  EXPECT_TRUE(contains(i.message, "unknown material 'glas'; did you mean 'glass'?")) << i.str();
  EXPECT_TRUE(contains(i.message, "glass, steel")) << i.str();
}

TEST(SceneValidation, UnknownInsertMode) {
  json s = base_scene();
  s["particles"][0]["insert"] = "random_pak";
  const Issue i = issue_at(issues_of(s), "particles[0].insert");
  EXPECT_TRUE(contains(i.message, "did you mean 'random_pack'?")) << i.str();
  s["particles"][0].erase("insert");
  EXPECT_TRUE(
      contains(issue_at(issues_of(s), "particles[0].insert").message, "missing required key 'insert'"));
}

TEST(SceneValidation, ListLengthsMustMatch) {
  json s = base_scene();
  s["particles"] = json::parse(R"([{"material": "glass", "insert": "list",
      "positions": [[0.05, 0.05, 0.05], [0.05, 0.05, 0.1]],
      "velocities": [[0, 0, 1]],
      "diameters": [0.002, 0.002, 0.002]}])");
  const auto issues = issues_of(s);
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].velocities").message,
                       "velocities has 1 entries but positions has 2"));
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].diameters").message,
                       "diameters has 3 entries but positions has 2"));
}

TEST(SceneValidation, ListNeedsPositionsInsideTheDomain) {
  json s = base_scene();
  s["particles"] = json::parse(R"([{"material": "glass", "insert": "list",
      "positions": [[0.05, 0.05, 0.05], [0.05, 0.05, 0.5]], "diameters": [0.002, -1]}])");
  auto issues = issues_of(s);
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].positions[1]").message, "outside the domain"));
  EXPECT_EQ(issue_at(issues, "particles[0].diameters[1]").message, "must be > 0");
  s["particles"][0]["positions"] = json::array();
  s["particles"][0].erase("diameters");
  issues = issues_of(s);
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].positions").message, "at least one"));
}

TEST(SceneValidation, RegionOutsideTheDomain) {
  json s = base_scene();
  s["particles"][0]["region"] = {{"lo", {0, 0, -0.1}}, {"hi", {0.1, 0.1, 0.3}}};
  const auto issues = issues_of(s);
  Issue i = issue_at(issues, "particles[0].region.lo");
  EXPECT_TRUE(contains(i.message, "region outside the domain: z = -0.1 < domain.lo 0")) << i.str();
  i = issue_at(issues, "particles[0].region.hi");
  EXPECT_TRUE(contains(i.message, "z = 0.3 > domain.hi 0.2")) << i.str();
}

TEST(SceneValidation, HiMustExceedLo) {
  json s = base_scene();
  s["domain"]["hi"] = json::array({0.1, 0, 0.2});
  Issue i = issue_at(issues_of(s), "domain.hi");
  EXPECT_TRUE(contains(i.message, "hi must exceed lo in every component; y: hi 0 <= lo 0")) << i.str();
  s = base_scene();
  s["body_forces"] = json::parse(R"([{"region": {"lo": [0, 0, 0.1], "hi": [0.1, 0.1, 0.05]},
                                      "acceleration": [0, 0, 20]}])");
  i = issue_at(issues_of(s), "body_forces[0].region.hi");
  EXPECT_TRUE(contains(i.message, "z: hi 0.05 <= lo 0.1")) << i.str();
}

TEST(SceneValidation, Walls) {
  json s = base_scene();
  s["walls"] = json::parse(R"([
      {"name": "floor", "plane": "z_min"},
      {"name": "floor", "plane": "z_max"},
      {"name": "side", "plane": "x_mn"},
      {"name": "slope", "point": [0, 0, 0], "normal": [0, 0, 0]},
      {"name": "both", "plane": "x_max", "point": [0, 0, 0], "normal": [1, 0, 0]},
      {"name": "half", "point": [0, 0, 0]},
      {"name": "away", "point": [0, 0, 0], "normal": [0, 0, -1]},
      {"plane": "y_min", "friction": -0.1, "outlet": 1}
  ])");
  const auto issues = issues_of(s);
  EXPECT_TRUE(
      contains(issue_at(issues, "walls[1].name").message, "duplicate wall name 'floor' (also walls[0])"));
  EXPECT_TRUE(contains(issue_at(issues, "walls[2].plane").message, "did you mean 'x_min'?"));
  EXPECT_EQ(issue_at(issues, "walls[3].normal").message, "must be non-zero");
  EXPECT_TRUE(contains(issue_at(issues, "walls[4]").message, "not both"));
  EXPECT_TRUE(contains(issue_at(issues, "walls[5].normal").message, "missing required key"));
  EXPECT_TRUE(contains(issue_at(issues, "walls[6].normal").message, "point into the domain"));
  EXPECT_EQ(issue_at(issues, "walls[7].name").message, "missing required key 'name'");
  EXPECT_EQ(issue_at(issues, "walls[7].friction").message, "must be >= 0");
  EXPECT_TRUE(contains(issue_at(issues, "walls[7].outlet").message, "expected true or false"));
  s["walls"] = "boxes";
  EXPECT_TRUE(contains(issue_at(issues_of(s), "walls").message, "\"box\""));
}

// Random pack capacity: N pi d^3 / 6 <= 0.38 prod(L_k - d), the region shrunk by one
// radius on each side.
TEST(SceneValidation, RandomPackCapacity) {
  const double d = 0.002;
  const double room = (0.1 - d) * (0.1 - d) * (0.2 - d);
  const auto max = static_cast<long long>(std::floor(0.38 * room / (std::numbers::pi / 6 * d * d * d)));
  ASSERT_GT(max, 1000);
  json s = base_scene();
  s["particles"][0]["count"] = max;
  EXPECT_TRUE(issues_of(s).empty()) << dump(issues_of(s));
  s["particles"][0]["count"] = max + 1;
  const Issue i = issue_at(issues_of(s), "particles[0].count");
  EXPECT_TRUE(contains(i.message, std::to_string(max + 1) + " particles of diameter 0.002 m do not fit"))
      << i.str();
  EXPECT_TRUE(contains(i.message, "at most " + std::to_string(max))) << i.str();
}

// Lattice sites per axis: floor((L - d) / spacing) + 1.
TEST(SceneValidation, LatticeCapacity) {
  json s = base_scene();
  s["particles"] = json::parse(R"([{"material": "glass", "insert": "lattice", "spacing": 0.0025,
      "region": {"lo": [0, 0, 0], "hi": [0.012, 0.01, 0.01]}, "count": 0}])");
  // x: floor(0.010 / 0.0025) + 1 = 5; y, z: floor(0.008 / 0.0025) + 1 = 4
  const int sites = 5 * 4 * 4;
  s["particles"][0]["count"] = sites;
  EXPECT_TRUE(issues_of(s).empty()) << dump(issues_of(s));
  s["particles"][0]["count"] = sites + 1;
  const Issue i = issue_at(issues_of(s), "particles[0].count");
  EXPECT_TRUE(contains(i.message, "exceeds the 80 lattice sites (5 x 4 x 4)")) << i.str();
  // jitter keeps centres a further jitter from the faces: floor((L - d - 2j) / s) + 1;
  // x: floor(0.0096 / 0.0025) + 1 = 4, y, z: floor(0.0076 / 0.0025) + 1 = 4
  s["particles"][0]["jitter"] = 0.0002;
  s["particles"][0]["count"] = 4 * 4 * 4 + 1;
  const Issue k = issue_at(issues_of(s), "particles[0].count");
  EXPECT_TRUE(contains(k.message, "exceeds the 64 lattice sites (4 x 4 x 4)")) << k.str();
}

TEST(SceneValidation, LatticeSpacingAndJitter) {
  json s = base_scene();
  s["particles"] = json::parse(R"([{"material": "glass", "insert": "lattice", "spacing": 0.001},
      {"material": "glass", "insert": "lattice", "spacing": 0.003, "jitter": 0.0005}])");
  const auto issues = issues_of(s);
  EXPECT_TRUE(contains(issue_at(issues, "particles[0].spacing").message, "must be >= the diameter 0.002"));
  // (0.003 - 0.002) / 2 = 0.0005: jitter must stay strictly below
  EXPECT_TRUE(contains(issue_at(issues, "particles[1].jitter").message, "must be < (spacing - diameter)/2"));
  s["particles"][1]["jitter"] = 0.0004;
  s["particles"].erase(0);
  EXPECT_TRUE(issues_of(s).empty()) << dump(issues_of(s));
}

TEST(SceneValidation, NormalContactRequiredWhenParticlesExist) {
  json s = base_scene();
  s["effects"] = json::object();
  EXPECT_TRUE(
      contains(issue_at(issues_of(s), "effects.contact.normal").message, "a normal contact law is required"));
  // nothing to collide: no contact law needed
  s["particles"] = json::array();
  EXPECT_TRUE(issues_of(s).empty()) << dump(issues_of(s));
  s["particles"] = json::parse(R"([{"material": "glass", "insert": "random_pack", "count": 0}])");
  EXPECT_TRUE(issues_of(s).empty()) << dump(issues_of(s));
  // tangential without normal
  s["effects"] = json::parse(R"({"contact": {"tangential": {"model": "coulomb_history",
                                                           "k": 300, "friction": 0.3}}})");
  EXPECT_TRUE(contains(issue_at(issues_of(s), "effects.contact.tangential").message,
                       "requires effects.contact.normal"));
}

TEST(SceneValidation, Analysis) {
  json s = base_scene();
  s["effects"]["analysis"] = json::parse(R"([{"model": "energy", "every": -1},
                                             {"model": "energee"},
                                             {"model": "energy", "evry": 0.1}])");
  const auto issues = issues_of(s);
  if (!registry().find("energy")) GTEST_SKIP() << "analysis plugin not built";
  EXPECT_EQ(issue_at(issues, "effects.analysis[0].every").message, "must be >= 0");
  EXPECT_TRUE(contains(issue_at(issues, "effects.analysis[1].model").message, "did you mean 'energy'?"));
  EXPECT_TRUE(contains(issue_at(issues, "effects.analysis[2].evry").message, "unknown parameter"));
}

TEST(SceneValidation, AllIssuesCollectedAtOnce) {
  json s = base_scene();
  s["time"]["dt"] = 0;                               // out of range
  s["neighbour"] = {{"sort_evry", 10}};              // unknown key
  s["particles"][0]["material"] = "sand";            // unknown material
  s["effects"]["contact"]["normal"]["k"] = "stiff";  // wrong type
  const auto issues = issues_of(s);
  ASSERT_EQ(issues.size(), 4u) << dump(issues);
  try {
    resolve_scene(s, registry());
    FAIL() << "expected InputError";
  } catch (const InputError &e) {
    // what() lists every issue, one per line
    const std::string what = e.what();
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 3) << what;
    for (const auto &i : issues) EXPECT_TRUE(contains(what, i.str())) << what;
  }
}

TEST(SceneValidation, NotAnObject) {
  const auto issues = issues_of(json::array({1, 2}));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_TRUE(contains(issues[0].message, "expected an object")) << issues[0].str();
}

TEST(SceneErrors, IssueText) {
  EXPECT_EQ((Issue{"time.dt", "-1", "must be > 0"}.str()), "time.dt: must be > 0 (got -1)");
  EXPECT_EQ((Issue{"time.dt", "", "missing required key 'dt'"}.str()), "time.dt: missing required key 'dt'");
  EXPECT_EQ((Issue{"", "", "scene.json:3:7: syntax error"}.str()), "scene.json:3:7: syntax error");
  InputError one("scene.json: cannot open");
  EXPECT_STREQ(one.what(), "scene.json: cannot open");
  ASSERT_EQ(one.issues().size(), 1u);
  EXPECT_EQ(one.issues()[0].message, "scene.json: cannot open");
  InputError two({Issue{"a", "1", "bad"}, Issue{"b.c[0]", "", "missing"}});
  EXPECT_STREQ(two.what(), "a: bad (got 1)\nb.c[0]: missing");
}

// ---- validate_model_params against a hand-written schema -------------------------------
namespace {
const wb_param kParams[] = {
    {"k", WB_PARAM_NUMBER, "N/m", 0, HUGE_VAL, 1, 0, 1, nullptr, nullptr, "stiffness"},
    {"e", WB_PARAM_NUMBER, "1", 0, 1, 0, 1, 0, "0.5", nullptr, "in [0, 1)"},
    {"n", WB_PARAM_INTEGER, "1", 1, 10, 0, 0, 0, "2", nullptr, "an integer in [1, 10]"},
    {"on", WB_PARAM_BOOL, "", 0, 1, 0, 0, 0, "true", nullptr, "a flag"},
    {"mode", WB_PARAM_STRING, "", 0, 0, 0, 0, 0, "\"fast\"", "fast|exact|adaptive", "a choice"},
    {"weights", WB_PARAM_NUMBER_LIST, "1", 0, 1, 0, 0, 0, "[0.5, 0.5]", nullptr, "a list"},
    {"ids", WB_PARAM_INTEGER_LIST, "1", 0, 100, 0, 0, 0, "[]", nullptr, "ids"},
    {"limit", WB_PARAM_NUMBER, "m", 0, HUGE_VAL, 0, 0, 0, "null", nullptr, "null: none"},
    {"label", WB_PARAM_STRING, "", 0, 0, 0, 0, 0, nullptr, nullptr, "optional, no default"},
};
wb_model_desc test_desc() {
  wb_model_desc d{};
  d.stage = WB_STAGE_CONTACT_NORMAL;
  d.name = "test_law";
  d.version = "0.0.1";
  d.params = kParams;
  d.n_params = sizeof kParams / sizeof kParams[0];
  return d;
}
}  // namespace

TEST(ModelParams, DefaultsFilledAndHostKeysSkipped) {
  std::vector<Issue> issues;
  const json out = validate_model_params(test_desc(), {{"model", "test_law"}, {"k", 100}},
                                         "effects.contact.normal", issues, {"model"});
  EXPECT_TRUE(issues.empty()) << dump(issues);
  const json want = {{"k", 100},
                     {"e", 0.5},
                     {"n", 2},
                     {"on", true},
                     {"mode", "fast"},
                     {"weights", {0.5, 0.5}},
                     {"ids", json::array()},
                     {"limit", nullptr}};
  EXPECT_EQ(out, want) << out.dump();
}

TEST(ModelParams, TypesRangesAndChoices) {
  std::vector<Issue> issues;
  const json given = {{"k", 0},          {"e", 1.0},        {"n", 2.5},
                      {"on", 1},         {"mode", "exakt"}, {"weights", {0.2, 1.5}},
                      {"ids", {1, 2.5}}, {"label", 3},      {"stiffnes", 1}};
  validate_model_params(test_desc(), given, "p", issues);
  EXPECT_EQ(issue_at(issues, "p.k").message, "must be > 0 N/m");    // exclusive minimum
  EXPECT_EQ(issue_at(issues, "p.e").message, "must be in [0, 1)");  // exclusive maximum
  EXPECT_TRUE(contains(issue_at(issues, "p.n").message, "expected an integer"));
  EXPECT_TRUE(contains(issue_at(issues, "p.on").message, "expected true or false"));
  const Issue m = issue_at(issues, "p.mode");
  EXPECT_TRUE(contains(m.message, "must be one of fast, exact, adaptive; did you mean 'exact'?")) << m.str();
  EXPECT_EQ(issue_at(issues, "p.weights[1]").message, "must be in [0, 1]");
  EXPECT_TRUE(contains(issue_at(issues, "p.ids[1]").message, "expected an integer"));
  EXPECT_TRUE(contains(issue_at(issues, "p.label").message, "expected a string"));
  const Issue u = issue_at(issues, "p.stiffnes");
  EXPECT_TRUE(contains(u.message, "unknown parameter 'stiffnes' for model 'test_law'")) << u.str();
  EXPECT_EQ(issues.size(), 9u) << dump(issues);
}

TEST(ModelParams, BoundsInclusiveAndIntegralFloats) {
  std::vector<Issue> issues;
  const json out = validate_model_params(
      test_desc(), {{"k", 1e-9}, {"e", 0.0}, {"n", 10.0}, {"ids", {0, 100}}, {"label", "x"}}, "p", issues);
  EXPECT_TRUE(issues.empty()) << dump(issues);
  EXPECT_TRUE(out["n"].is_number_integer());  // 10.0 is accepted as the integer 10
  EXPECT_EQ(out["n"], 10);
  EXPECT_EQ(out["label"], "x");
}

TEST(ModelParams, RequiredMissingAndNotAnObject) {
  std::vector<Issue> issues;
  validate_model_params(test_desc(), json::object(), "p", issues);
  ASSERT_EQ(issues.size(), 1u) << dump(issues);
  EXPECT_EQ(issues[0].path, "p.k");
  EXPECT_TRUE(
      contains(issues[0].message, "missing required parameter 'k' (N/m) of model 'test_law': stiffness"))
      << issues[0].str();
  issues.clear();
  validate_model_params(test_desc(), json::array(), "p", issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_TRUE(contains(issues[0].message, "expected an object"));
}

TEST(ModelParams, InvalidPluginDefaultIsReported) {
  const wb_param bad[] = {
      {"x", WB_PARAM_NUMBER, "1", 0, 1, 0, 0, 0, "2", nullptr, "default out of range"},
      {"y", WB_PARAM_NUMBER, "1", 0, 1, 0, 0, 0, "not json", nullptr, "default not JSON"},
  };
  wb_model_desc d = test_desc();
  d.params = bad;
  d.n_params = 2;
  std::vector<Issue> issues;
  validate_model_params(d, json::object(), "p", issues);
  EXPECT_TRUE(contains(issue_at(issues, "p.x").message, "the default of model 'test_law' is invalid"));
  EXPECT_TRUE(contains(issue_at(issues, "p.y").message, "not JSON"));
}
