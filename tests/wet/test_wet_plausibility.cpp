// Plausibility checks of wet scenes (framework/src/scene/wet_checks.cpp): each warning
// names its JSON path and value for a suspect scene and stays silent for a plausible one;
// the values no scene can mean are errors with the path; `wetbed check`, `wetbed run` (log
// and stderr) and `wetbed study --print` show the warnings; the shipped wet scenes give
// exactly the warnings listed here.
#include "wet_helpers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Two touching glass beads of diameter d in a walled box, Rabinovich law, water.
json bead_pair(double d = wbwet::kD, double fraction = 0.01) {
  const double h = 0.5 * d;
  json s = wbwet::list_scene(json::array({{-h, 0, 0.01}, {h, 0, 0.01}}), json::array({{0, 0, 0}, {0, 0, 0}}));
  s["materials"]["glass"]["diameter"] = d;
  s["effects"]["cohesion"] = wbwet::cohesion(fraction, 0, json::object(), "rabinovich");
  s["effects"]["cohesion"]["min_gap"] = 1e-7;
  return s;
}

std::string warnings_of(const json &s) {
  std::string all;
  for (const wetbed::Issue &w : wbwet::resolve(s).warnings) all += w.str() + "\n";
  return all;
}

std::string errors_of(const json &s) {
  try {
    wbwet::resolve(s);
  } catch (const wetbed::InputError &e) {
    return e.what();
  }
  return "";
}

std::string g3(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

bool has(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

TEST(WetPlausibility, PlausibleScenesGiveNoWarning) {
  EXPECT_EQ(warnings_of(bead_pair()), "");
  json s = bead_pair();
  s["effects"]["cohesion"]["liquid"]["reading"] = "v_over_r3";
  s["effects"]["cohesion"]["liquid"]["fraction"] = 0.3;  // 0.072 of the particle volume
  EXPECT_EQ(warnings_of(s), "");
}

TEST(WetPlausibility, LiquidBeyondPendularWarnsWithPathAndValue) {
  json s = bead_pair(wbwet::kD, 0.2);
  std::string w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.liquid.fraction:")) << w;
  EXPECT_TRUE(has(w, "(got 0.2)")) << w;
  EXPECT_TRUE(has(w, "pendular")) << w;
  s["effects"]["cohesion"]["liquid"]["fraction"] = 0.01;
  s["effects"]["cohesion"]["liquid"]["sets"] = {0.15};
  w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.liquid.sets[0]:")) << w;
  EXPECT_TRUE(has(w, "(got 0.15)")) << w;
  EXPECT_FALSE(has(w, "liquid.fraction")) << w;
  s["effects"]["cohesion"]["liquid"].erase("sets");
  s["effects"]["cohesion"]["liquid"]["reading"] = "v_over_r3";
  s["effects"]["cohesion"]["liquid"]["fraction"] = 0.5;  // 0.119 of the particle volume
  w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.liquid.fraction:")) << w;
  EXPECT_TRUE(has(w, "0.119 of the particle volume")) << w;
}

TEST(WetPlausibility, LiquidOfTheParticleVolumeOrMoreIsAnError) {
  json s = bead_pair(wbwet::kD, 1.0);
  std::string e = errors_of(s);
  EXPECT_TRUE(has(e, "effects.cohesion.liquid.fraction:")) << e;
  EXPECT_TRUE(has(e, "(got 1)")) << e;
  s["effects"]["cohesion"]["liquid"]["reading"] = "v_over_r3";
  s["effects"]["cohesion"]["liquid"]["fraction"] = 4.0;  // 0.95 of the particle volume: a warning
  EXPECT_EQ(errors_of(s), "");
  s["effects"]["cohesion"]["liquid"]["fraction"] = 4.2;  // 1.003
  e = errors_of(s);
  EXPECT_TRUE(has(e, "effects.cohesion.liquid.fraction:")) << e;
  EXPECT_TRUE(has(e, "(got 4.2)")) << e;
}

TEST(WetPlausibility, SurfaceTensionInMilliNewtonPerMetre) {
  json s = bead_pair();
  s["effects"]["cohesion"]["surface_tension"] = 1.5;
  const std::string w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.surface_tension:")) << w;
  EXPECT_TRUE(has(w, "(got 1.5)")) << w;
  EXPECT_TRUE(has(w, "mN/m")) << w;
  s["effects"]["cohesion"]["surface_tension"] = 72.1;  // water typed in mN/m
  const std::string e = errors_of(s);
  EXPECT_TRUE(has(e, "effects.cohesion.surface_tension:")) << e;
  EXPECT_TRUE(has(e, "(got 72.1)")) << e;
  s["effects"]["cohesion"]["surface_tension"] = 0.9;
  EXPECT_EQ(warnings_of(s), "");
}

TEST(WetPlausibility, ContactAngleNearNinetyWarns) {
  json s = bead_pair();
  s["effects"]["cohesion"]["contact_angle_deg"] = 85;
  const std::string w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.contact_angle_deg:")) << w;
  EXPECT_TRUE(has(w, "(got 85)")) << w;
  s["effects"]["cohesion"]["contact_angle_deg"] = 75;
  EXPECT_EQ(warnings_of(s), "");
}

// 38 um beads, 1 % liquid: the smallest bridge is the wall bridge of share * L0 =
// 2.87e-17 m^3, S_c = (1 + theta/2) V^(1/3) = 3.86e-6 m (Lian, theta = 30 deg), below the
// default min_gap 1e-5 m; without walls the pair bridge of twice the volume, 4.86e-6 m.
TEST(WetPlausibility, MinGapAtOrAboveTheRuptureDistanceOfTheSmallestBridge) {
  const double d = 38e-6;
  json s = bead_pair(d);
  s["effects"]["cohesion"]["min_gap"] = 1e-5;
  std::string w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.min_gap:")) << w;
  EXPECT_TRUE(has(w, "(got 1e-05)")) << w;
  EXPECT_TRUE(has(w, "at or above the rupture distance")) << w;
  EXPECT_TRUE(has(w, "and a wall")) << w;
  const double sc_wall = wbwet::lian(0.1 * wbwet::film(0.01, d));
  EXPECT_TRUE(has(w, "distance " + g3(sc_wall) + " m")) << w;
  s["walls"] = json::array();
  w = warnings_of(s);
  EXPECT_TRUE(has(w, "between particles of radius 1.9e-05 m and 1.9e-05 m")) << w;
  EXPECT_TRUE(has(w, "distance " + g3(wbwet::lian(0.2 * wbwet::film(0.01, d))) + " m")) << w;
  s["effects"]["cohesion"]["min_gap"] = 1e-8;
  EXPECT_EQ(warnings_of(s), "");
}

// Tang et al.'s 0.01 % bed (3 mm, min_gap 1e-5 m): S_c ~ 6.6e-5 m, yet the Rabinovich
// force at the clamp is ~1/8 of its contact value for the wall bridge.
TEST(WetPlausibility, MinGapThatCostsMostOfTheContactForceWarns) {
  json s = bead_pair(wbwet::kD, 1e-4);
  s["effects"]["cohesion"]["min_gap"] = 1e-5;
  std::string w = warnings_of(s);
  EXPECT_TRUE(has(w, "effects.cohesion.min_gap:")) << w;
  EXPECT_TRUE(has(w, "(got 1e-05)")) << w;
  EXPECT_TRUE(has(w, "below its S -> 0 value")) << w;
  EXPECT_FALSE(has(w, "at or above the rupture distance")) << w;
  EXPECT_TRUE(has(w, "keeps it within 10 %")) << w;
  s["effects"]["cohesion"]["min_gap"] = 1e-7;
  EXPECT_EQ(warnings_of(s), "");
}

TEST(WetPlausibility, CheckAndRunShowTheWarningErrorsExitWithThePath) {
  json s = bead_pair();
  s["effects"]["cohesion"]["surface_tension"] = 1.5;
  s["time"]["end"] = 1e-5;
  const fs::path scene = wbtest::write_scene("plausibility_check", s);
  const auto c = wbtest::run_wetbed({"check", scene.string()});
  EXPECT_EQ(c.exit_code, 0) << c.output;
  EXPECT_TRUE(has(c.output, "[warning] effects.cohesion.surface_tension:")) << c.output;
  const fs::path out = scene.parent_path() / "out";
  const auto r = wbtest::run_wetbed({"run", scene.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "[warning] effects.cohesion.surface_tension:")) << r.output;
  std::ifstream log(out / "wetbed.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(has(text, "effects.cohesion.surface_tension:")) << text;

  s["effects"]["cohesion"]["surface_tension"] = 72;
  const auto e = wbtest::run_wetbed({"check", wbtest::write_scene("plausibility_error", s).string()});
  EXPECT_NE(e.exit_code, 0) << e.output;
  EXPECT_TRUE(has(e.output, "effects.cohesion.surface_tension:")) << e.output;
  EXPECT_TRUE(has(e.output, "(got 72)")) << e.output;
}

// The shipped wet scenes and studies: the warnings each gives (variant -> paths). A new
// warning on a shipped scene fails here; so does a listed one that is gone.
TEST(WetPlausibility, ShippedWetScenesGiveTheListedWarnings) {
  const fs::path cfg = fs::path(WETBED_SOURCE_DIR) / "configs";
  const std::map<std::string, std::set<std::string>> expected = {
      // 0.01 % water on 3 mm beads with Tang's min_gap 1e-5 m: at contact the wall bridge
      // pulls with 13 % of its S -> 0 force, the pair bridge with 34 % (right: the clamp
      // costs most of the capillary force). wet0.1 stays just under the line (wall bridge
      // 51 % of its S -> 0 force), wet1 well under (83 %).
      {"tang2017/single_spout_liquid.json wet0.01", {"effects.cohesion.min_gap"}},
  };
  auto warned = [](const std::string &output) {
    std::map<std::string, std::set<std::string>> by;  // variant -> paths
    std::size_t at = 0;
    while ((at = output.find("[warning] ", at)) != std::string::npos) {
      const std::size_t end = output.find('\n', at);
      const std::string line = output.substr(at + 10, end - at - 10);
      at = end;
      std::string variant;
      std::size_t p = 0;
      if (line.rfind("variant '", 0) == 0) {
        const std::size_t q = line.find('\'', 9);
        variant = line.substr(9, q - 9);
        p = line.find("): ", q) + 3;
      }
      by[variant].insert(line.substr(p, line.find(": ", p) - p));
    }
    return by;
  };
  std::map<std::string, std::set<std::string>> got;
  const auto check = wbtest::run_wetbed({"check", (cfg / "bench/settled_bed_wet.json").string()});
  ASSERT_EQ(check.exit_code, 0) << check.output;
  for (const auto &[v, paths] : warned(check.output)) got["bench/settled_bed_wet.json" + v] = paths;
  for (const char *study : {"tang2017/single_spout_liquid.json", "thin_spouted_pdms/dry_wet.json"}) {
    const auto r = wbtest::run_wetbed({"study", (cfg / study).string(), "--print"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const auto &[v, paths] : warned(r.output)) got[std::string(study) + " " + v] = paths;
  }
  EXPECT_EQ(got, expected);
}

}  // namespace
