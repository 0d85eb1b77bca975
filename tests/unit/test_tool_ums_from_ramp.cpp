// tools/ums_from_ramp.py on synthetic ramp runs: a Mathur-Epstein-like ramp-down curve
// (spouting plateau above U_ms, packed-bed branch rising to a jump below it, with noise)
// gives U_ms within one velocity bin; a curve with no collapse says clear = false; a run
// without a schedule is refused with the reason.
#include "run_helpers.hpp"

#include "test_particle_diag_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

namespace {

namespace fs = std::filesystem;

// dp(v) on both branches: 800 Pa spouting above u_ms; below it the packed bed,
// 1200 - 30 (u_ms - v) Pa (a jump of 400 Pa at u_ms); Gaussian noise of 20 Pa. The spout
// inlet ramps 0 -> 20 m/s in 1 s and back to 0 by 2 s; a constant background patch too.
fs::path synthetic_run(const std::string &tag, double u_ms, bool collapse) {
  const fs::path dir = wbtest::fresh_dir(tag);
  fs::create_directories(dir);
  std::ofstream(dir / "resolved.json")
      << R"({"fluid": {"boundaries": {"z_min": {"type": "velocity_inlet", "patches": [)"
      << R"({"x": [0, 0.05], "y": [0, 0.01], "velocity": 1.0},)"
      << R"({"x": [0.05, 0.06], "y": [0, 0.01], "velocity": {"ramp": [[0, 0], [1, 20], [2, 0]]}}]},)"
      << R"("z_max": {"type": "pressure_outlet", "pressure": 0}}}})";
  std::ofstream csv(dir / "pressure_drop.csv");
  csv << "t [s],dp [Pa],p_low [Pa],p_high [Pa]\n";
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 20.0);
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 1e-3, v = t <= 1 ? 20 * t : 20 * (2 - t);
    const double dp = (!collapse || v >= u_ms ? 800.0 : 1200.0 - 30.0 * (u_ms - v)) + noise(rng);
    csv << t << "," << dp << "," << dp << ",0\n";
  }
  return dir;
}

std::pair<int, std::string> run_tool(const fs::path &dir, const std::string &extra = "") {
  return diag_test::run_command(diag_test::system_python() + " " + std::string(WETBED_SOURCE_DIR) +
                                "/tools/ums_from_ramp.py " + dir.string() + " " + extra);
}

bool have_matplotlib() {
  return diag_test::run_command(diag_test::system_python() + " -c 'import matplotlib, numpy'").first == 0;
}

}  // namespace

TEST(UmsFromRamp, FindsTheCollapseOnTheRampDownBranch) {
  if (!have_matplotlib()) GTEST_SKIP() << "no numpy/matplotlib for " << diag_test::system_python();
  for (double u_ms : {12.0}) {  // off the bin edges (every 0.83 m/s); one value: each tool run is seconds
    const fs::path dir = synthetic_run("ums_" + std::to_string(int(u_ms * 10)), u_ms, true);
    const auto [rc, text] = run_tool(dir);
    ASSERT_EQ(rc, 0) << text;
    const auto res = wbtest::read_json(dir / "ums.json");
    const double half_bin = res.at("U_ms_uncertainty").get<double>();
    EXPECT_NEAR(half_bin, 0.5 * 20.0 / 24, 1e-9);  // 24 bins over 0-20 m/s
    EXPECT_NEAR(res.at("U_ms").get<double>(), u_ms, 2 * half_bin) << text;
    EXPECT_TRUE(res.at("clear").get<bool>());
    EXPECT_NEAR(res.at("dp_spouting").get<double>(), 800.0, 15.0);
    EXPECT_EQ(res.at("patch"), "fluid.boundaries.z_min.patches[1]");  // the ramped one
    const std::string png = wbtest::read_text(dir / "ums.png");
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_GT(png.size(), 8000u);
  }
}

TEST(UmsFromRamp, NoCollapseIsNotAClearJump) {
  if (!have_matplotlib()) GTEST_SKIP() << "no numpy/matplotlib for " << diag_test::system_python();
  const fs::path dir = synthetic_run("ums_flat", 12.0, false);
  const auto [rc, text] = run_tool(dir);
  ASSERT_EQ(rc, 0) << text;
  EXPECT_FALSE(wbtest::read_json(dir / "ums.json").at("clear").get<bool>()) << text;
}

TEST(UmsFromRamp, RefusesARunWithoutASchedule) {
  if (!have_matplotlib()) GTEST_SKIP() << "no numpy/matplotlib for " << diag_test::system_python();
  const fs::path dir = synthetic_run("ums_noramp", 12.0, true);
  std::ofstream(dir / "resolved.json") << R"({"fluid": {"boundaries": {"z_min": {"type": "velocity_inlet",
      "patches": [{"x": [0, 0.06], "velocity": 3.0}]}}}})";
  const auto [rc, text] = run_tool(dir);
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("no inlet of resolved.json has a velocity schedule"), std::string::npos) << text;
  const auto [rc2, text2] = run_tool(synthetic_run("ums_face", 12.0, true), "--face x_min");
  EXPECT_EQ(rc2, 2) << text2;
  EXPECT_NE(text2.find("no ramped patch at fluid.boundaries.x_min"), std::string::npos) << text2;
}
