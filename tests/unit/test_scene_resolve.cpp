// Scene resolution: defaults filled, walls as point/normal, the resolved scene and its
// round trip; --set overrides; malformed JSON with file:line:column; load_scene.
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <gtest/gtest.h>

#include "run_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using nlohmann::json;
using namespace wetbed;
namespace fs = std::filesystem;

namespace {

// the build's plugins, loaded once (tests/common/run_helpers.hpp)
using wbtest::registry;

json base_scene() {
  return json::parse(R"({
    "schema_version": 1,
    "description": "two materials, a list set and a random pack",
    "domain": {"lo": [0, 0, 0], "hi": [0.1, 0.05, 0.2]},
    "time": {"dt": 1e-5, "end": 0.01},
    "materials": {"big": {"density": 2500, "diameter": 0.004},
                  "small": {"density": 2500, "diameter": 0.001}},
    "particles": [
      {"material": "big", "insert": "random_pack", "count": 50,
       "region": {"lo": [0, 0, 0.1], "hi": [0.1, 0.05, 0.2]}},
      {"material": "big", "insert": "list", "positions": [[0.05, 0.025, 0.05], [0.05, 0.025, 0.06]],
       "diameters": [0.004, 0.003]},
      {"material": "big", "insert": "lattice", "count": 10}
    ],
    "walls": "box",
    "effects": {"contact": {"normal": {"model": "linear_spring_dashpot", "k": 1000,
                                       "restitution": 0.9},
                            "tangential": {"model": "coulomb_history", "k": 286,
                                           "friction": 0.3}}}
  })");
}

std::string dump(const std::vector<Issue> &issues) {
  std::string s;
  for (const auto &i : issues) s += "  " + i.str() + "\n";
  return s;
}

Scene resolve_ok(const json &scene) {
  try {
    return resolve_scene(scene, registry());
  } catch (const InputError &e) {
    ADD_FAILURE() << "unexpected issues:\n" << e.what();
    throw;
  }
}

void expect_vec(const Vec3 &a, const Vec3 &b) {
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a[k], b[k]) << "component " << k;
}

// Every field of two scenes, compared exactly (a round trip must not move a bit).
void expect_same(const Scene &a, const Scene &b) {
  EXPECT_EQ(a.schema_version, b.schema_version);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.plugin_search_paths, b.plugin_search_paths);
  expect_vec(a.domain.lo, b.domain.lo);
  expect_vec(a.domain.hi, b.domain.hi);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.end, b.end);
  expect_vec(a.gravity, b.gravity);
  EXPECT_EQ(a.skin, b.skin);
  EXPECT_EQ(a.sort_every, b.sort_every);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t k = 0; k < a.materials.size(); ++k) {
    EXPECT_EQ(a.materials[k].name, b.materials[k].name);
    EXPECT_EQ(a.materials[k].density, b.materials[k].density);
    EXPECT_EQ(a.materials[k].diameter, b.materials[k].diameter);
  }
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t k = 0; k < a.particles.size(); ++k) {
    const ParticleSet &p = a.particles[k], &q = b.particles[k];
    EXPECT_EQ(p.material, q.material);
    EXPECT_EQ(p.insert, q.insert);
    EXPECT_EQ(p.count, q.count);
    expect_vec(p.region.lo, q.region.lo);
    expect_vec(p.region.hi, q.region.hi);
    EXPECT_EQ(p.seed, q.seed);
    EXPECT_EQ(p.spacing, q.spacing);
    EXPECT_EQ(p.jitter, q.jitter);
    expect_vec(p.velocity, q.velocity);
    EXPECT_EQ(p.positions, q.positions);
    EXPECT_EQ(p.velocities, q.velocities);
    EXPECT_EQ(p.angular_velocities, q.angular_velocities);
    EXPECT_EQ(p.diameters, q.diameters);
  }
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    EXPECT_EQ(a.walls[k].name, b.walls[k].name);
    expect_vec(a.walls[k].point, b.walls[k].point);
    expect_vec(a.walls[k].normal, b.walls[k].normal);
    EXPECT_EQ(a.walls[k].friction, b.walls[k].friction);
    EXPECT_EQ(a.walls[k].outlet, b.walls[k].outlet);
  }
  ASSERT_EQ(a.body_forces.size(), b.body_forces.size());
  for (std::size_t k = 0; k < a.body_forces.size(); ++k) {
    expect_vec(a.body_forces[k].region.lo, b.body_forces[k].region.lo);
    expect_vec(a.body_forces[k].region.hi, b.body_forces[k].region.hi);
    expect_vec(a.body_forces[k].acceleration, b.body_forces[k].acceleration);
  }
  auto same_model = [](const std::optional<ModelChoice> &x, const std::optional<ModelChoice> &y) {
    ASSERT_EQ(x.has_value(), y.has_value());
    if (!x) return;
    EXPECT_EQ(x->path, y->path);
    EXPECT_EQ(x->name, y->name);
    EXPECT_EQ(x->model, y->model);
    EXPECT_EQ(x->params, y->params);
    EXPECT_EQ(x->every, y->every);
    EXPECT_EQ(x->start, y->start);
  };
  same_model(a.contact_normal, b.contact_normal);
  same_model(a.contact_tangential, b.contact_tangential);
  same_model(a.rolling, b.rolling);
  ASSERT_EQ(a.analysis.size(), b.analysis.size());
  for (std::size_t k = 0; k < a.analysis.size(); ++k) same_model(a.analysis[k], b.analysis[k]);
  EXPECT_EQ(a.resolved, b.resolved);
}

// A fresh folder below the build tree for files a test writes.
fs::path scratch(const std::string &name) {
  fs::path dir = fs::path(WETBED_BINARY_DIR) / "test_scene_scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path &file, const std::string &text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

}  // namespace

TEST(SceneResolve, DefaultsFilled) {
  const Scene s = resolve_ok(base_scene());
  expect_vec(s.gravity, {0, 0, -9.81});
  // 0.2 * the smallest diameter in use: 'small' is defined but unused; the list has 0.003
  EXPECT_DOUBLE_EQ(s.skin, 0.2 * 0.003);
  EXPECT_EQ(s.sort_every, 1000);
  ASSERT_EQ(s.particles.size(), 3u);
  const ParticleSet &pack = s.particles[0];
  EXPECT_EQ(pack.insert, ParticleSet::Insert::RandomPack);
  EXPECT_EQ(pack.count, 50u);
  EXPECT_EQ(pack.seed, 1u);
  expect_vec(pack.velocity, {0, 0, 0});
  expect_vec(pack.region.lo, {0, 0, 0.1});
  const ParticleSet &list = s.particles[1];
  EXPECT_EQ(list.insert, ParticleSet::Insert::List);
  ASSERT_EQ(list.positions.size(), 2u);
  expect_vec(list.positions[1], {0.05, 0.025, 0.06});
  EXPECT_TRUE(list.velocities.empty());
  EXPECT_EQ(list.diameters, (std::vector<double>{0.004, 0.003}));
  const ParticleSet &lat = s.particles[2];
  EXPECT_EQ(lat.insert, ParticleSet::Insert::Lattice);
  expect_vec(lat.region.lo, s.domain.lo);  // region defaults to the domain
  expect_vec(lat.region.hi, s.domain.hi);
  EXPECT_DOUBLE_EQ(lat.spacing, 0.004 * 1.0001);  // spacing 0: diameter * 1.0001
  EXPECT_EQ(lat.jitter, 0.0);

  ASSERT_TRUE(s.contact_normal);
  EXPECT_EQ(s.contact_normal->path, "effects.contact.normal");
  EXPECT_EQ(s.contact_normal->name, "linear_spring_dashpot");
  ASSERT_NE(s.contact_normal->model, nullptr);
  EXPECT_EQ(s.contact_normal->model, registry().find("linear_spring_dashpot"));
  EXPECT_FALSE(s.contact_normal->params.contains("model"));
  EXPECT_EQ(s.contact_normal->params["k"], 1000);
  EXPECT_EQ(s.contact_normal->params["tensile_clip"], true);  // the plugin's default
  ASSERT_TRUE(s.contact_tangential);
  EXPECT_EQ(s.contact_tangential->params["damping_ratio"], 0);
  EXPECT_TRUE(s.contact_tangential->params["wall_friction"].is_null());
  EXPECT_FALSE(s.rolling);

  // the same defaults appear in the resolved scene
  EXPECT_EQ(s.resolved["gravity"], json::array({0, 0, -9.81}));
  EXPECT_DOUBLE_EQ(s.resolved["neighbour"]["skin"].get<double>(), 0.2 * 0.003);
  EXPECT_EQ(s.resolved["particles"][0]["seed"], 1);
  EXPECT_EQ(s.resolved["effects"]["contact"]["normal"]["tensile_clip"], true);
  EXPECT_EQ(s.resolved["effects"]["contact"]["normal"]["model"], "linear_spring_dashpot");
}

TEST(SceneResolve, SkinOverListDiametersAndGivenSkin) {
  json j = base_scene();
  j["particles"][1]["diameters"] = json::array({0.004, 0.0005});
  EXPECT_DOUBLE_EQ(resolve_ok(j).skin, 0.2 * 0.0005);
  j["neighbour"] = {{"skin", 2e-4}, {"sort_every", 0}};
  const Scene s = resolve_ok(j);
  EXPECT_EQ(s.skin, 2e-4);
  EXPECT_EQ(s.sort_every, 0);
  j["particles"] = json::array();  // no sets: the smallest material
  j.erase("neighbour");
  EXPECT_DOUBLE_EQ(resolve_ok(j).skin, 0.2 * 0.001);
}

TEST(SceneResolve, BoxWallsPointIntoTheDomain) {
  const Scene s = resolve_ok(base_scene());
  ASSERT_EQ(s.walls.size(), 6u);
  const char *names[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  for (int k = 0; k < 6; ++k) {
    const Wall &w = s.walls[k];
    EXPECT_EQ(w.name, names[k]);
    const int axis = k / 2;
    const bool lo = k % 2 == 0;
    expect_vec(w.point, lo ? s.domain.lo : s.domain.hi);
    Vec3 n{};
    n[axis] = lo ? 1 : -1;
    expect_vec(w.normal, n);
    EXPECT_FALSE(w.friction);
    EXPECT_FALSE(w.outlet);
  }
}

TEST(SceneResolve, WallListNormalisedWithFrictionAndOutlet) {
  json j = base_scene();
  j["walls"] = json::parse(R"([
    {"name": "floor", "plane": "z_min", "friction": 0.5},
    {"name": "top", "plane": "z_max", "outlet": true},
    {"name": "ramp", "point": [0, 0, 0.02], "normal": [1, 0, 1]},
    {"name": "up", "point": [0, 0, 0.01], "normal": [0, 0, 2]}
  ])");
  const Scene s = resolve_ok(j);
  ASSERT_EQ(s.walls.size(), 4u);
  EXPECT_EQ(s.walls[0].friction, 0.5);
  expect_vec(s.walls[0].normal, {0, 0, 1});
  expect_vec(s.walls[1].point, {0.1, 0.05, 0.2});
  expect_vec(s.walls[1].normal, {0, 0, -1});
  EXPECT_TRUE(s.walls[1].outlet);
  EXPECT_DOUBLE_EQ(s.walls[2].normal[0], 1 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(s.walls[2].normal[2], 1 / std::sqrt(2.0));
  expect_vec(s.walls[3].normal, {0, 0, 1});
  expect_vec(s.walls[3].point, {0, 0, 0.01});
}

TEST(SceneResolve, ResolvedNamesTheModels) {
  const Scene s = resolve_ok(base_scene());
  const json &models = s.resolved["models"];
  ASSERT_EQ(models.size(), 2u) << models.dump();
  EXPECT_EQ(models[0]["path"], "effects.contact.normal");
  EXPECT_EQ(models[0]["model"],
            std::string("linear_spring_dashpot@") + registry().find("linear_spring_dashpot")->desc->version);
  EXPECT_EQ(models[0]["library"], registry().find("linear_spring_dashpot")->library_path);
  EXPECT_NE(models[0]["library"].get<std::string>().find("libwetbed_contact"), std::string::npos);
  EXPECT_EQ(models[1]["path"], "effects.contact.tangential");
}

TEST(SceneResolve, ResolvedRoundTrip) {
  json j = base_scene();
  j["gravity"] = json::array({0.1, 0, -9.8});
  j["walls"] = json::parse(R"([{"name": "floor", "plane": "z_min", "friction": 0.5},
                               {"name": "ramp", "point": [0, 0, 0.02], "normal": [1, 0.3, 1]}])");
  j["body_forces"] = json::parse(R"([{"region": {"lo": [0.04, 0, 0], "hi": [0.06, 0.05, 0.05]},
                                      "acceleration": [0, 0, 30]}, {"acceleration": [1, 0, 0]}])");
  j["particles"][1]["velocities"] = json::parse("[[0, 0, -1], [0, 0, 1]]");
  j["particles"][1]["angular_velocities"] = json::parse("[[0, 10, 0], [0, 0, 0]]");
  j["particles"][2]["spacing"] = 0.0045;
  j["particles"][2]["jitter"] = 0.0001;
  j["particles"][2]["seed"] = 7;
  j["particles"][2]["velocity"] = json::array({0, 0, -0.5});
  if (registry().find("energy"))
    j["effects"]["analysis"] = json::parse(R"([{"model": "energy", "every": 0.001}])");
  const Scene a = resolve_ok(j);
  json again = a.resolved;
  again.erase("models");
  const Scene b = resolve_ok(again);
  expect_same(a, b);
  // and once more through text, as resolved.json is written and read
  json text = json::parse(a.resolved.dump(2));
  text.erase("models");
  expect_same(a, resolve_ok(text));
}

TEST(SceneResolve, AnalysisScheduleDefaults) {
  if (!registry().find("energy")) GTEST_SKIP() << "analysis plugin not built";
  json j = base_scene();
  j["effects"]["analysis"] = json::parse(R"([{"model": "energy"},
                                             {"model": "energy", "every": 0.5, "start": 1}])");
  const Scene s = resolve_ok(j);
  ASSERT_EQ(s.analysis.size(), 2u);
  EXPECT_EQ(s.analysis[0].path, "effects.analysis[0]");
  EXPECT_EQ(s.analysis[0].every, 0);
  EXPECT_EQ(s.analysis[0].start, 0);
  EXPECT_EQ(s.analysis[1].every, 0.5);
  EXPECT_EQ(s.analysis[1].start, 1);
  EXPECT_FALSE(s.analysis[1].params.contains("every"));
  EXPECT_EQ(s.resolved["effects"]["analysis"][0]["every"], 0);
  EXPECT_EQ(s.resolved["models"][2]["path"], "effects.analysis[0]");
}

// ---- --set -----------------------------------------------------------------------------
TEST(SceneOverrides, NestedPathsAndIndices) {
  json j = base_scene();
  std::vector<Issue> issues;
  apply_overrides(
      j,
      {"time.end=0.5", "particles[0].count=7", "particles.2.count=3", "particles[1].positions[0][2]=0.07",
       "neighbour.skin=1e-4", "particles[0].material=small", "description=a b=c",
       R"(effects.contact.normal={"model": "linear_spring_dashpot", "k": 5, "restitution": 0.5})",
       "gravity=[0,0,-1]", "walls.0=x"},
      issues);
  // the last one: walls is the string "box", not an object
  ASSERT_EQ(issues.size(), 1u) << dump(issues);
  EXPECT_EQ(issues[0].path, "walls.0");
  EXPECT_TRUE(issues[0].message.find("not an object") != std::string::npos) << issues[0].str();
  EXPECT_EQ(j["time"]["end"], 0.5);
  EXPECT_EQ(j["particles"][0]["count"], 7);
  EXPECT_EQ(j["particles"][2]["count"], 3);
  EXPECT_EQ(j["particles"][1]["positions"][0][2], 0.07);
  EXPECT_EQ(j["neighbour"]["skin"], 1e-4);            // created
  EXPECT_EQ(j["particles"][0]["material"], "small");  // not JSON: a string
  EXPECT_EQ(j["description"], "a b=c");               // split at the first '='
  EXPECT_EQ(j["effects"]["contact"]["normal"]["k"], 5);
  EXPECT_EQ(j["gravity"], json::array({0, 0, -1}));
  const Scene s = resolve_ok(j);
  EXPECT_EQ(s.end, 0.5);
  EXPECT_EQ(s.skin, 1e-4);
}

// An index one past the end appends, so a study variant can add a diagnostic to the
// base scene's list without repeating the list.
TEST(SceneOverrides, IndexOnePastTheEndAppends) {
  json j = base_scene();
  const std::size_t n = j["particles"].size();
  std::vector<Issue> issues;
  apply_overrides(j,
                  {"particles[" + std::to_string(n) + "]={\"material\": \"glass\", \"count\": 2}",
                   "particles[" + std::to_string(n + 1) + "].count=5"},
                  issues);
  ASSERT_TRUE(issues.empty()) << dump(issues);
  ASSERT_EQ(j["particles"].size(), n + 2);
  EXPECT_EQ(j["particles"][n]["count"], 2);
  EXPECT_EQ(j["particles"][n + 1], json({{"count", 5}}));  // appended, then filled
}

TEST(SceneOverrides, BadPathsAreIssues) {
  const json original = base_scene();
  json j = original;
  std::vector<Issue> issues;
  apply_overrides(j,
                  {"particles[4].count=1", "time.dt.x=1", "time[0]=1", "time.end", "a..b=1",
                   "materials.glass.density[=1", "new.deep.key[0]=1"},
                  issues);
  ASSERT_EQ(issues.size(), 7u) << dump(issues);
  EXPECT_EQ(issues[0].path, "particles[4]");
  EXPECT_TRUE(issues[0].message.find("past the end of particles (3 elements; index 3 appends)") !=
              std::string::npos)
      << issues[0].str();
  EXPECT_EQ(issues[1].path, "time.dt.x");
  EXPECT_TRUE(issues[1].message.find("time.dt: it is a number, not an object") != std::string::npos)
      << issues[1].str();
  EXPECT_EQ(issues[2].path, "time[0]");
  EXPECT_TRUE(issues[2].message.find("not an array") != std::string::npos) << issues[2].str();
  EXPECT_TRUE(issues[3].message.find("expected PATH=VALUE") != std::string::npos) << issues[3].str();
  EXPECT_EQ(issues[3].value, "\"time.end\"");
  EXPECT_TRUE(issues[4].message.find("malformed path") != std::string::npos) << issues[4].str();
  EXPECT_TRUE(issues[5].message.find("malformed path") != std::string::npos) << issues[5].str();
  EXPECT_EQ(issues[6].path, "new.deep.key[0]");
  EXPECT_TRUE(issues[6].message.find("new.deep.key is missing, not an array") != std::string::npos)
      << issues[6].str();
  // a key into an array: the message shows how to index it
  std::vector<Issue> more;
  apply_overrides(j, {"particles.count=1"}, more);
  ASSERT_EQ(more.size(), 1u);
  EXPECT_TRUE(more[0].message.find("e.g. particles[0]") != std::string::npos) << more[0].str();
  // a failed override leaves nothing behind (no half-created "new" object)
  EXPECT_EQ(j, original);
}

// Found by fuzz_scene: a --set whose bytes are not UTF-8 made the issue's own dump()
// throw nlohmann's type_error (no InputError, no path). It is an issue now, and the scene
// stays as it was; UTF-8 text other than ASCII is still taken.
TEST(SceneOverrides, TextThatIsNotUtf8IsAnIssue) {
  const json original = base_scene();
  json j = original;
  std::vector<Issue> issues;
  apply_overrides(j, {"description=bad \xfc byte", "time.\xc3=1", "description=D\xc3\xbcse"}, issues);
  ASSERT_EQ(issues.size(), 2u) << dump(issues);
  for (const Issue &i : issues) {
    EXPECT_TRUE(i.message.find("not valid UTF-8") != std::string::npos) << i.str();
    EXPECT_NO_THROW((void)json(i.str()).dump());  // the message itself prints
  }
  EXPECT_EQ(j["description"], "D\xc3\xbcse");
  j["description"] = original["description"];
  EXPECT_EQ(j, original);
}

// Found by fuzz_scene: an index with more digits than size_t holds threw std::stoul's
// out_of_range out of apply_overrides; it is past the end of any array.
TEST(SceneOverrides, IndexTooLargeForSizeTIsAnIssue) {
  const json original = base_scene();
  json j = original;
  std::vector<Issue> issues;
  apply_overrides(j, {"particles[99999999999999999999999].count=1", "particles.18446744073709551616=1"},
                  issues);
  ASSERT_EQ(issues.size(), 2u) << dump(issues);
  EXPECT_EQ(issues[0].path, "particles[99999999999999999999999]");
  for (const Issue &i : issues)
    EXPECT_TRUE(i.message.find("past the end of particles (3 elements)") != std::string::npos) << i.str();
  EXPECT_EQ(j, original);
}

// Found by fuzz_scene: a --set number past DBL_MAX threw nlohmann's out_of_range (only
// parse_error was caught, to take the text as a string).
TEST(SceneOverrides, NumberPastDoubleIsAnIssue) {
  const json original = base_scene();
  json j = original;
  std::vector<Issue> issues;
  apply_overrides(j, {"time.end=1e1910", "time.dt=[1, -1e400]"}, issues);
  ASSERT_EQ(issues.size(), 2u) << dump(issues);
  EXPECT_EQ(issues[0].path, "time.end");
  EXPECT_TRUE(issues[0].message.find("the number 1e1910 is larger than a double holds") != std::string::npos)
      << issues[0].str();
  EXPECT_TRUE(issues[1].message.find("the number -1e400 is larger") != std::string::npos) << issues[1].str();
  EXPECT_EQ(j, original);
}

TEST(SceneOverrides, LoadSceneReportsOverrideAndSceneIssuesTogether) {
  const fs::path dir = scratch("overrides");
  write(dir / "scene.json", base_scene().dump(2));
  PluginRegistry reg;
  try {
    load_scene((dir / "scene.json").string(), {"time.dt=-1", "particles[9].count=1"}, reg);
    FAIL() << "expected InputError";
  } catch (const InputError &e) {
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    EXPECT_EQ(e.issues()[0].path, "particles[9]");
    EXPECT_EQ(e.issues()[1].path, "time.dt");
  }
}

// ---- files -----------------------------------------------------------------------------
TEST(SceneFiles, MalformedJsonGivesLineAndColumn) {
  const fs::path dir = scratch("malformed");
  const fs::path f = dir / "bad.json";
  write(f, "{\n  \"a\": 1,\n  \"b\": @\n}\n");  // '@' is on line 3, column 8
  try {
    read_json_file(f.string());
    FAIL() << "expected InputError";
  } catch (const InputError &e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(f.string() + ":3:8: ", 0), 0u) << what;
    EXPECT_EQ(what.find("[json.exception"), std::string::npos) << what;
  }
  write(f, "{\"a\": [1, 2,\n\n");  // ends early: position is the end of the text
  try {
    read_json_file(f.string());
    FAIL() << "expected InputError";
  } catch (const InputError &e) {
    EXPECT_EQ(std::string(e.what()).rfind(f.string() + ":3:1: ", 0), 0u) << e.what();
  }
  write(f, "{\"time\": {\"dt\": 1e-5, \"end\": 1, \"dt\": 1e-4}, \"a\": [{\"x\": 1}, {\"x\": 2}]}");
  try {
    read_json_file(f.string());
    FAIL() << "expected InputError: 'dt' given twice";
  } catch (const InputError &e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();  // "x" in two different objects is fine
    EXPECT_NE(std::string(e.what()).find("key 'dt' appears twice"), std::string::npos) << e.what();
  }
  // a number past DBL_MAX: nlohmann throws out_of_range, not parse_error (found by fuzz_scene)
  write(f, "{\n  \"time\": {\"end\": 1e400}\n}\n");
  try {
    read_json_file(f.string());
    FAIL() << "expected InputError";
  } catch (const InputError &e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(f.string() + ":2:19: the number 1e400 is larger than a double holds", 0), 0u)
        << what;
  }
  try {
    read_json_file((dir / "missing.json").string());
    FAIL() << "expected InputError";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

// The user's consent to load a scene's plugin folders, for one test.
struct AllowScenePlugins {
  AllowScenePlugins() { PluginRegistry::set_scene_plugins_allowed(true); }
  ~AllowScenePlugins() { PluginRegistry::set_scene_plugins_allowed(false); }
};

// A private copy of the contact plugin in `dir`/myplugins and a scene in `dir`/scenes
// naming it relatively.
fs::path scene_with_private_plugins(const std::string &tag, bool override_builtin) {
  const fs::path dir = scratch(tag);
  fs::create_directories(dir / "scenes");
  fs::create_directories(dir / "myplugins");
  fs::copy_file(fs::path(WETBED_TEST_PLUGIN_DIR) / "libwetbed_contact.so",
                dir / "myplugins" / "libwetbed_contact.so");
  json j = base_scene();
  j["plugins"] = {{"search_paths", {"../myplugins"}}};
  if (override_builtin) j["plugins"]["override_builtin"] = true;
  write(dir / "scenes" / "scene.json", j.dump(2));
  return dir;
}

TEST(SceneFiles, LoadSceneResolvesSearchPathsAgainstTheSceneFolder) {
  const AllowScenePlugins consent;
  const fs::path dir = scene_with_private_plugins("load", true);
  PluginRegistry reg;
  const Scene s = load_scene((dir / "scenes" / "scene.json").string(), {"time.end=0.02"}, reg);
  const std::string want = (fs::absolute(dir) / "myplugins").lexically_normal().string();
  ASSERT_EQ(s.plugin_search_paths.size(), 1u);
  EXPECT_EQ(s.plugin_search_paths[0], want);
  EXPECT_EQ(s.resolved["plugins"]["search_paths"][0], want);
  EXPECT_EQ(s.resolved["plugins"]["override_builtin"], true);
  EXPECT_EQ(s.end, 0.02);
  ASSERT_TRUE(s.contact_normal);
  const std::string canon = fs::canonical(want).string();
  ASSERT_FALSE(reg.searched().empty());
  EXPECT_EQ(reg.searched().back(), canon);  // the scene's folders come after the trusted ones
  // plugins.override_builtin: the model came from the scene's own folder, and says so
  EXPECT_EQ(fs::path(s.contact_normal->model->library_path).parent_path().string(), canon);
  EXPECT_FALSE(s.contact_normal->model->trusted);
  bool reported = false;
  for (const auto &m : s.resolved["models"])
    if (m["path"] == "effects.contact.normal") reported = m.value("from_scene_folder", false);
  EXPECT_TRUE(reported) << s.resolved["models"].dump();
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_EQ(s.warnings[0].path, "plugins.search_paths[0]");
  EXPECT_NE(s.warnings[0].message.find("--allow-scene-plugins"), std::string::npos);
}

// A scene's plugin folder is code: without the user's consent it is not loaded (an
// error naming the key and the flag), and with it a model of the same name as a trusted
// one is an error unless the scene sets plugins.override_builtin.
TEST(SceneFiles, SceneFolderPluginsNeedConsentAndNeverShadowABuiltInSilently) {
  const fs::path dir = scene_with_private_plugins("untrusted", false);
  const std::string file = (dir / "scenes" / "scene.json").string();
  {
    PluginRegistry reg;
    try {
      (void)load_scene(file, {}, reg);
      ADD_FAILURE() << "a scene's plugin folder loaded without consent";
    } catch (const InputError &e) {
      ASSERT_EQ(e.issues().size(), 1u) << e.what();
      EXPECT_EQ(e.issues()[0].path, "plugins.search_paths[0]");
      EXPECT_NE(e.issues()[0].message.find("--allow-scene-plugins"), std::string::npos) << e.what();
    }
    for (const LoadedModel *m : reg.models()) EXPECT_TRUE(m->trusted) << m->library_path;
    EXPECT_EQ(
        std::count(reg.searched().begin(), reg.searched().end(), fs::canonical(dir / "myplugins").string()),
        0);
  }
  const AllowScenePlugins consent;
  PluginRegistry reg;
  try {
    (void)load_scene(file, {}, reg);
    ADD_FAILURE() << "a scene's model replaced a built-in one without plugins.override_builtin";
  } catch (const InputError &e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("plugins.override_builtin"), std::string::npos) << what;
    EXPECT_NE(what.find("already defined by"), std::string::npos) << what;
  }
}
