// The DEM-knobs accuracy-cost study of docs/results/dem_knobs.md (configs/studies/
// dem_knobs.json: 15 runs of the column collapse, minutes on one core; label long):
// every variant completes, the reference's errors are zero, every setting stays within a
// few per cent of it (the flow is chaotic: see the seed axis), and tools/accuracy_cost.py
// turns the table into one plot per observable.
#include "run_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

namespace fs = std::filesystem;

TEST(StudyDemKnobs, RunsEveryVariantAndPlotsCostAgainstError) {
  const fs::path out = wbtest::fresh_dir("study_dem_knobs");
  const auto r =
      wbtest::run_wetbed({"study", std::string(WETBED_SOURCE_DIR) + "/configs/studies/dem_knobs.json",
                          "--out", out.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto s = wbtest::read_json(out / "study.json");
  ASSERT_EQ(s["reference"], "dt-2.5e-06");
  std::map<std::string, nlohmann::json> by_name;
  for (const auto &v : s["variants"]) {
    EXPECT_EQ(v["status"], "completed") << v["name"] << ": " << v["error"];
    by_name[v["name"].get<std::string>()] = v;
  }
  const std::string obs = "energy.final_total";
  EXPECT_EQ(by_name.at("dt-2.5e-06")["errors"][obs].get<double>(), 0.0);
  // the collapse is chaotic: no knob setting moves the deposit's energy by more than a few
  // per cent, and physically equivalent starts (seed) scatter by a non-zero amount
  for (const auto &[name, v] : by_name) EXPECT_LT(std::fabs(v["errors"][obs].get<double>()), 0.1) << name;
  EXPECT_GT(std::fabs(by_name.at("seed-12")["errors"][obs].get<double>()), 0.0);
  // the cost axis: eight times the steps at an eighth of the step
  EXPECT_EQ(by_name.at("dt-2.5e-06")["cost"]["steps"].get<double>(),
            8 * by_name.at("base")["cost"]["steps"].get<double>());
  const std::string plots = (out / "plots").string();
  const std::string cmd = "/usr/bin/python3 " + std::string(WETBED_SOURCE_DIR) + "/tools/accuracy_cost.py " +
                          wbtest::shell_quote(out.string()) + " --out " + wbtest::shell_quote(plots);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(fs::exists(fs::path(plots) / "energy.final_total.png"));
}
