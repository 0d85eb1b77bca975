// tools/tang2017_compare.py on two synthetic run folders (summary.json observables and a
// resolved scene written here): the table holds our values, the paper's, their ratio
// computed here, the bed weight N m g / A computed here from the scene, and each of the
// paper's trends marked by whether our runs have the same sign.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

void write_run(const fs::path &dir, double mean_dp, double std_dp, double height, double lacey, double rate) {
  fs::create_directories(dir);
  const json scene = {{"domain", {{"lo", {0, 0, 0}}, {"hi", {0.15, 0.02, 0.6}}}},
                      {"materials", {{"glass", {{"density", 2505}, {"diameter", 0.003}}}}},
                      {"particles", {{{"material", "glass"}, {"count", 12000}}}}};
  std::ofstream(dir / "resolved.json") << scene.dump();
  const json summary = {{"steps", 100},
                        {"wall_seconds", 2.0},
                        {"particle_steps_per_second", 6e5},
                        {"particles_removed", 0},
                        {"observables",
                         {{"pressure_drop", {{"mean_dp", mean_dp}, {"std_dp", std_dp}}},
                          {"bed_height", {{"mean", height}, {"profile_height", height}}},
                          {"lacey_mixing", {{"equilibrium_M", lacey}}},
                          {"circulation_rate", {{"rate", rate}}}}}};
  std::ofstream(dir / "summary.json") << summary.dump();
  // a profile falling linearly from 0.5 at z = 0 to 0 at z = 2 height
  std::ofstream prof(dir / "bed_height_profile.csv");
  prof << "z [m],eps_s [1]\n";
  for (int k = 0; k <= 20; ++k) prof << 0.1 * height * k << "," << 0.5 * (1 - 0.05 * k) << "\n";
}

std::string python() {
  if (const char *p = std::getenv("WETBED_PYTHON"); p && *p) return p;
  return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

}  // namespace

TEST(Tang2017Compare, TableRatiosBedWeightAndTrends) {
  const fs::path dir = wbtest::fresh_dir("tang_compare");
  write_run(dir / "dry", 1100.0, 40.0, 0.20, 0.80, 0.05);
  write_run(dir / "wet1", 1000.0, 60.0, 0.26, 0.85, 0.03);  // Lacey rises: not the paper's trend
  const std::string cmd = python() + " " + WETBED_SOURCE_DIR +
                          "/tools/tang2017_compare.py --run dry=" + (dir / "dry").string() +
                          " --run wet1=" + (dir / "wet1").string() + " --out " + (dir / "cmp").string() +
                          " > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << wbtest::read_text(dir / "log.txt");
  const std::string md = wbtest::read_text(dir / "cmp" / "tang2017_single.md");
  auto row = [&](const std::string &start) {
    const auto at = md.find("| " + start);
    EXPECT_NE(at, std::string::npos) << start << "\n" << md;
    return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
  };
  char want[64];
  std::snprintf(want, sizeof want, "dry %.2f, wet1 %.2f", 1100.0 / 1050.47, 1000.0 / 1033.88);
  EXPECT_NE(row("mean pressure drop").find(want), std::string::npos) << row("mean pressure drop");
  std::snprintf(want, sizeof want, "dry %.2f, wet1 %.2f", 0.20 / 0.250, 0.26 / 0.325);
  EXPECT_NE(row("expanded bed height, mean").find(want), std::string::npos);
  const double weight = 12000 * 2505 * M_PI * std::pow(0.003, 3) / 6 * 9.81 / (0.15 * 0.02);
  std::snprintf(want, sizeof want, "%.1f", weight);
  EXPECT_NE(row("bed weight").find(want), std::string::npos) << row("bed weight") << " want " << want;
  // eps_s = 0.5 (1 - z / (2 height)) is 0.05 at z = 1.8 height
  std::snprintf(want, sizeof want, "| %.4g | %.4g |", 1.8 * 0.20, 1.8 * 0.26);
  EXPECT_NE(row("bed height, averaged profile below 0.05").find(want), std::string::npos)
      << row("bed height, averaged profile below 0.05") << " want " << want;
  EXPECT_NE(row("mean pressure drop falls").find("-9.1% | yes"), std::string::npos) << md;
  EXPECT_NE(row("pressure-drop fluctuation grows").find("+50.0% | yes"), std::string::npos) << md;
  EXPECT_NE(row("Lacey equilibrium falls").find("+6.2% | no"), std::string::npos) << md;
  EXPECT_NE(row("circulation rate falls").find("-40.0% | yes"), std::string::npos) << md;
}
