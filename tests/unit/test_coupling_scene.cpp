// The `fluid` object and effects.drag in a scene: defaults, the resolved form, and every
// error with its JSON path, the value and what is allowed. No fluid: no grid at all.
#include "coupling_helpers.hpp"
#include "run_helpers.hpp"

#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace wetbed;
using nlohmann::json;

namespace {

std::vector<std::string> issues_of(const json &scene) { return wbtest::coupled_issues(scene); }

// An issue at `path` whose text contains every fragment.
::testing::AssertionResult has_issue(const std::vector<std::string> &issues, const std::string &path,
                                     const std::vector<std::string> &fragments) {
  for (const auto &i : issues) {
    if (i.rfind(path + ":", 0) != 0) continue;
    bool all = true;
    for (const auto &f : fragments) all &= i.find(f) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  std::string got;
  for (const auto &i : issues) got += "\n  " + i;
  return ::testing::AssertionFailure() << "no issue at " << path << " with the expected text; issues:" << got;
}

json with(const std::string &pointer, const json &value) {
  json s = wbtest::coupled_scene();
  s[json::json_pointer(pointer)] = value;
  return s;
}

TEST(CouplingScene, DefaultsAndResolvedForm) {
  const Scene s = wbtest::resolve_coupled(wbtest::coupled_scene());
  ASSERT_TRUE(s.fluid);
  ASSERT_TRUE(s.drag);
  const FluidScene &f = *s.fluid;
  EXPECT_EQ(f.gas.cells, (std::array<int, 3>{4, 2, 8}));
  EXPECT_EQ(f.every, 5);
  EXPECT_EQ(f.scheme, FluidScene::VoidScheme::divided);
  EXPECT_TRUE(f.semi_implicit);
  EXPECT_EQ(f.gas.model, 'A');
  EXPECT_DOUBLE_EQ(f.min_eps, 0.3);
  EXPECT_DOUBLE_EQ(f.max_drag_relaxation, 1.0);
  EXPECT_EQ(f.gas.hi, s.domain.hi);
  EXPECT_EQ(f.gas.gravity, s.gravity);
  const auto &zmin = f.gas.faces[static_cast<std::size_t>(gas::FaceId::z_min)];
  EXPECT_EQ(zmin.kind, gas::FaceKind::velocity_inlet);
  ASSERT_EQ(zmin.patches.size(), 1u);
  EXPECT_DOUBLE_EQ(zmin.patches[0].hi[0], 0.02);  // the whole face
  EXPECT_EQ(f.gas.faces[static_cast<std::size_t>(gas::FaceId::z_max)].kind, gas::FaceKind::pressure_outlet);
  EXPECT_EQ(f.gas.faces[static_cast<std::size_t>(gas::FaceId::x_min)].kind, gas::FaceKind::no_slip);
  // resolved.json reads back to the same scene
  json input = s.resolved;
  input.erase("models");  // the record of what ran, not an input key
  const Scene again = wbtest::resolve_coupled(input);
  EXPECT_EQ(again.resolved, s.resolved);
  EXPECT_EQ(s.resolved["effects"]["drag"]["model"], "test_drag");
  EXPECT_EQ(s.resolved["fluid"]["boundaries"]["z_min"]["patches"][0]["velocity"], 0.5);
}

TEST(CouplingScene, PatchesOfTheSourceStudy) {
  json s = wbtest::coupled_scene();
  s["fluid"]["boundaries"]["z_min"] = json::array({{{"x", {0, 0.009}}, {"velocity", 2.4}},
                                                   {{"x", {0.009, 0.011}}, {"velocity", 43.5}},
                                                   {{"x", {0.011, 0.02}}, {"velocity", 2.4}}});
  s["fluid"]["every"] = 1;
  const Scene r = wbtest::resolve_coupled(s);
  const auto &z = r.fluid->gas.faces[static_cast<std::size_t>(gas::FaceId::z_min)];
  ASSERT_EQ(z.patches.size(), 3u);
  EXPECT_EQ(z.rest, gas::FaceKind::no_slip);
  EXPECT_DOUBLE_EQ(z.patches[1].velocity, 43.5);
  EXPECT_DOUBLE_EQ(z.patches[1].lo[0], 0.009);
  EXPECT_DOUBLE_EQ(z.patches[1].lo[1], 0.0);  // y unbounded: the whole face
  EXPECT_DOUBLE_EQ(z.patches[1].hi[1], 0.01);
}

TEST(CouplingScene, ErrorsNamePathValueAndAllowed) {
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/void_fraction", "divded")), "fluid.void_fraction",
                        {"did you mean 'divided'", "pcm, divided, smoothed", "\"divded\""}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/void_fraction", json{{"scheme", "smoothed"}})),
                        "fluid.void_fraction.width", {"missing required key 'width'"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/void_fraction", json{{"scheme", "pcm"}, {"width", 1e-3}})),
                        "fluid.void_fraction.width", {"only to the smoothed scheme"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/coupling", "implicit")), "fluid.coupling",
                        {"semi_implicit, explicit"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/model", "C")), "fluid.model", {"A, B"}));
  EXPECT_TRUE(
      has_issue(issues_of(with("/fluid/cells", json{4, 0, 8})), "fluid.cells[1]", {"[1, ", "(got 0)"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/every", 0)), "fluid.every", {"[1, "}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/guards/min_eps", 1.5)), "fluid.guards.min_eps", {"(0, 1)"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/guards/min_ep", 0.3)), "fluid.guards.min_ep",
                        {"did you mean 'min_eps'"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/viscosity", -1)), "fluid.viscosity", {"> 0"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/boundaries/z_max", "outlet")), "fluid.boundaries.z_max",
                        {"no_slip, free_slip, pressure_outlet, velocity_inlet"}));
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/boundaries/top", "pressure_outlet")), "fluid.boundaries.top",
                        {"unknown key", "z_max"}));
  // patches: inside the face, not overlapping, on the face's own axes
  EXPECT_TRUE(has_issue(
      issues_of(with("/fluid/boundaries/z_min", json::array({{{"x", {0, 0.03}}, {"velocity", 1}}}))),
      "fluid.boundaries.z_min[0].x", {"<= lo < hi <= 0.02"}));
  EXPECT_TRUE(has_issue(
      issues_of(with("/fluid/boundaries/z_min", json::array({{{"x", {0, 0.012}}, {"velocity", 1}},
                                                             {{"x", {0.01, 0.02}}, {"velocity", 1}}}))),
      "fluid.boundaries.z_min[1]", {"overlaps fluid.boundaries.z_min[0]"}));
  EXPECT_TRUE(has_issue(
      issues_of(with("/fluid/boundaries/z_min", json::array({{{"z", {0, 0.01}}, {"velocity", 1}}}))),
      "fluid.boundaries.z_min[0].z", {"unknown key 'z'", "x, y, velocity"}));
  // an inflow needs an outlet
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/boundaries/z_max", "no_slip")), "fluid.boundaries",
                        {"no face is a pressure_outlet"}));
  // the coupling interval against the gas CFL
  EXPECT_TRUE(has_issue(issues_of(with("/fluid/every", 10000)), "fluid.every", {"CFL", "allowed every <="}));
}

TEST(CouplingScene, DragAndFluidNeedEachOther) {
  json no_fluid = wbtest::coupled_scene();
  no_fluid.erase("fluid");
  EXPECT_TRUE(has_issue(issues_of(no_fluid), "effects.drag", {"needs a top-level \"fluid\""}));
  json no_drag = wbtest::coupled_scene();
  no_drag["effects"].erase("drag");
  EXPECT_TRUE(has_issue(issues_of(no_drag), "effects.drag", {"needs a drag closure", "test_drag"}));
  EXPECT_TRUE(
      has_issue(issues_of(with("/effects/drag/model", "test_dra")), "effects.drag.model", {"test_drag"}));
  EXPECT_TRUE(has_issue(issues_of(with("/effects/drag/mode", "linear")), "effects.drag.mode", {"constant"}));
}

// Absence is the switch: no fluid, no grid, no coupling stage in the timing table.
TEST(CouplingScene, NoFluidNoGrid) {
  json s = wbtest::coupled_scene(20);
  s.erase("fluid");
  s["effects"].erase("drag");
  // this test only builds the simulation: its dt is not checked against the contact here
  s["time"]["allow_unstable"] = true;
  const Scene scene = wbtest::resolve_coupled(s);
  EXPECT_FALSE(scene.fluid);
  EXPECT_FALSE(scene.resolved.contains("fluid"));
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  for (const auto &e : sim.timers().entries())
    for (const char *name : {"gas.solve", "void_fraction", "drag", "coupling.distribute"})
      EXPECT_NE(e.name, name);
}

}  // namespace
