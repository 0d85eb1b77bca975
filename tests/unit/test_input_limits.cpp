// Input that is no scene, or a scene no machine can run, is refused at `check` (and so
// at `run`) with a message that names the file or the key and what is allowed: JSON
// nested 70,000 deep, a folder given as the scene, a grid of 1e15 cells or a lattice fill
// of billions of particles (more memory than the machine has, with the estimate), a
// subnormal time step, a step count past any run. And `check` runs every start-up check
// that `run` makes: a scene that check passes is one that run starts.
#include "run_helpers.hpp"

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/scene.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

bool contains(const std::string &text, const std::string &what) {
  return text.find(what) != std::string::npos;
}

wbtest::CommandResult check(const std::string &scene, const std::vector<std::string> &sets) {
  std::vector<std::string> args{"check", (fs::path(WETBED_SOURCE_DIR) / scene).string()};
  for (const auto &s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return wbtest::run_wetbed(args);
}

void expect_refused(const wbtest::CommandResult &r, const std::vector<std::string> &words) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const auto &w : words) EXPECT_TRUE(contains(r.output, w)) << "missing '" << w << "':\n" << r.output;
}

}  // namespace

TEST(InputLimits, JsonNested70000DeepIsRefusedWithItsPosition) {
  const fs::path dir = wbtest::fresh_dir("deep_json");
  fs::create_directories(dir);
  const fs::path file = dir / "deep.json";
  std::ofstream(file) << std::string(70000, '[') << std::string(70000, ']');
  const auto r = wbtest::run_wetbed({"check", file.string()});
  expect_refused(r, {file.string() + ":1:257:", "nested deeper than 256"});
  // and through --set (20,000 deep: one command-line word holds at most 128 KiB)
  const auto s = check("configs/verify/normal_collision.json",
                       {"gravity=" + std::string(20000, '[') + std::string(20000, ']')});
  expect_refused(s, {"gravity", "deeper than 256"});
}

// A value that reaches validation without the file reader's depth limit (the scene of a
// checkpoint, a scene built in memory): the message shows its first characters only,
// without walking it whole (which overflowed the stack 70,000 deep).
TEST(InputLimits, ADeepOrHugeValueInAnErrorIsPrintedShort) {
  nlohmann::json deep = 1;
  for (int k = 0; k < 100000; ++k) deep = nlohmann::json::array({std::move(deep)});
  nlohmann::json big = nlohmann::json::array();
  for (int k = 0; k < 100000; ++k) big.push_back(k);
  nlohmann::json scene =
      wbtest::read_json(fs::path(WETBED_SOURCE_DIR) / "configs/verify/normal_collision.json");
  scene["time"]["dt"] = std::move(deep);
  scene["gravity"] = std::move(big);
  try {
    (void)wbtest::resolve(scene);
    ADD_FAILURE() << "accepted";
  } catch (const wetbed::InputError &e) {
    ASSERT_EQ(e.issues().size(), 2u) << e.what();
    for (const auto &i : e.issues()) EXPECT_LE(i.value.size(), 120u) << i.path;
    EXPECT_EQ(e.issues()[0].value.substr(0, 4), "[[[[");
  }
}

TEST(InputLimits, AFolderGivenAsTheSceneIsNamed) {
  const auto r = wbtest::run_wetbed({"check", (fs::path(WETBED_SOURCE_DIR) / "configs").string()});
  expect_refused(r, {(fs::path(WETBED_SOURCE_DIR) / "configs").string(), "is a folder, not a JSON file"});
}

TEST(InputLimits, AGridOf1e15CellsIsRefusedWithTheMemoryEstimate) {
  const auto r = check("configs/demo/spout_demo.json",
                       {"fluid.cells=[100000,100000,100000]", "time.allow_unstable=true"});
  expect_refused(r, {"fluid.cells", "1e+15 gas cells", "MemAvailable"});
}

TEST(InputLimits, ALatticeFillOfBillionsOfParticlesIsRefusedWithTheMemoryEstimate) {
  const auto r = check("configs/demo/column_collapse.json",
                       {"domain.hi=[4,4,4]", "particles[0]={\"material\":\"glass\",\"insert\":\"lattice\"}"});
  expect_refused(r, {"particles: the scene needs at least", "2.369e+09 particles", "MemAvailable"});
}

TEST(InputLimits, ASubnormalTimeStepIsRefusedNamingTimeDt) {
  const auto r = check("configs/demo/spout_demo.json", {"time.dt=5e-324"});
  expect_refused(r, {"time.dt: must be at least", "smallest normal double"});
}

TEST(InputLimits, AStepCountPastAnyRunIsRefusedNamingTimeEnd) {
  const auto r = check("configs/verify/normal_collision.json", {"time.end=1e300"});
  expect_refused(r, {"time.end: time.end / time.dt", "at most 1000000000000 steps"});
}

// `run` refuses a time step above the models' stable limit at start-up: so does check.
TEST(InputLimits, CheckRefusesATimeStepPastTheStepLimitAsRunDoes) {
  const auto r = check("configs/verify/normal_collision.json", {"time.dt=1e-4"});
  expect_refused(r, {"time.dt", "exceeds the step limit", "linear_spring_dashpot"});
}

// The gas solver needs a pressure outlet even without inflow; run refuses a closed box.
TEST(InputLimits, CheckRefusesAGasWithoutOutletAsRunDoes) {
  const auto r = check("configs/demo/spout_demo.json",
                       {"fluid.boundaries={\"z_min\":\"no_slip\",\"z_max\":\"no_slip\"}"});
  expect_refused(r, {"pressure_outlet"});
  const auto run = wbtest::run_scene("configs/demo/spout_demo.json", "closed_gas_run",
                                     {"fluid.boundaries={\"z_min\":\"no_slip\",\"z_max\":\"no_slip\"}"});
  EXPECT_EQ(run.exit_code, 2) << run.output;
}

// A second set packed into the region a lattice already fills: each set fits on its own
// (what the scene check sees), the insertion finds no room.
TEST(InputLimits, CheckRefusesAPackingThatRunCannotPlace) {
  const auto r = check("configs/demo/column_collapse.json",
                       {"particles[1]={\"material\":\"glass\",\"insert\":\"random_pack\",\"count\":300,"
                        "\"region\":{\"lo\":[0,0,0],\"hi\":[0.032,0.02,0.12]}}"});
  expect_refused(r, {"particles[1].count", "placed only"});
}

TEST(InputLimits, JsonNestingScanSkipsStringsAndEscapes) {
  EXPECT_EQ(wetbed::json_nesting_past("[[1]]", 2), std::string::npos);
  EXPECT_EQ(wetbed::json_nesting_past("[[[1]]]", 2), 2u);
  EXPECT_EQ(wetbed::json_nesting_past("[\"[[[\\\"[[[\"]", 1), std::string::npos);
}

// `check` prints what each set inserts, a lattice's count included (known only once it
// is filled): the column-collapse demo's lattice and a listed pair added to it.
TEST(InputLimits, CheckPrintsTheParticleCountOfEverySet) {
  const auto r = check("configs/demo/column_collapse.json",
                       {"particles[1]={\"material\":\"glass\",\"insert\":\"list\",\"positions\":"
                        "[[0.1,0.01,0.1],[0.11,0.01,0.1]]}"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "2 particle set(s), 2002 particles")) << r.output;
  EXPECT_TRUE(contains(r.output, "particles[0]: 2000 particles (lattice, glass)")) << r.output;
  EXPECT_TRUE(contains(r.output, "particles[1]: 2 particles (list, glass)")) << r.output;
}

// Two particles at one point have no contact normal: refused at start-up naming both
// (before: check said ok and the run stopped at its first step on a NaN force).
TEST(InputLimits, CoincidentParticlesAreRefusedNamingBoth) {
  const auto r = check("configs/demo/column_collapse.json",
                       {"particles[1]={\"material\":\"glass\",\"insert\":\"list\",\"positions\":"
                        "[[0.1,0.01,0.1],[0.12,0.01,0.1],[0.1,0.01,0.1]]}"});
  expect_refused(r, {"particles[1].positions[2]", "particles[1].positions[0]", "may not coincide"});
}
