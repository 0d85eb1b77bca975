// velocity_profiles, mass_flux and granular_temperature on particles with prescribed
// positions and velocities: every output value is computed here from its definition.
// The granular-temperature grid is read back by the real VTK reader (python3-vtk9).
#include "test_particle_diag_support.hpp"

using namespace diag_test;

namespace {

constexpr double kRho = 2500;

// n particles, all radius r, density kRho, in the Tang-like box 0.15 x 0.02 x 0.5 m.
State bed(size_t n, double r = 1e-3) {
  State s(n);
  uniform_spheres(s, r, kRho);
  set_domain(s, {0, 0, 0}, {0.15, 0.02, 0.5});
  s.sync();
  return s;
}

}  // namespace

TEST(AnalysisVelocityProfiles, BinMeansStdAndCountsFromTheDefinition) {
  // 3 bins of 0.05 m; heights 0.05 and 0.10 with a 0.01 m band
  State s = bed(8);
  const double xs[8] = {0.01, 0.02, 0.07, 0.12, 0.13, 0.06, 0.01, 0.149};
  const double zs[8] = {0.052, 0.047, 0.0549, 0.101, 0.098, 0.30, 0.0999, 0.05};
  for (size_t k = 0; k < 8; ++k) s.x[k] = xs[k], s.z[k] = zs[k], s.y[k] = 0.001 * static_cast<double>(k);
  Diag d("velocity_profiles",
         {{"heights", {0.05, 0.10}}, {"band", 0.01}, {"bins", 3}, {"average_start", 0.01}});
  // sample 0 at t = 0 is before average_start: it must not count
  for (size_t k = 0; k < 8; ++k) s.vz[k] = 1e3, s.vx[k] = 1e3;
  d.analyze(s.sync());
  // two averaged samples with prescribed velocities
  auto vz_at = [](size_t k, int call) { return 0.5 * static_cast<double>(k) - 1.0 + 0.25 * call; };
  auto vx_at = [](size_t k, int call) { return -0.1 * static_cast<double>(k * k) + 0.3 * call; };
  for (int call = 1; call <= 2; ++call) {
    s.v.step = static_cast<uint64_t>(1000 * call), s.v.time = 0.01 * call;
    for (size_t k = 0; k < 8; ++k) s.vz[k] = vz_at(k, call), s.vx[k] = vx_at(k, call);
    d.analyze(s.sync());
  }
  s.v.step = 5000, s.v.time = 0.05;
  const auto obs = d.finish(s.sync());
  EXPECT_EQ(obs.at("samples").get<int>(), 2);

  // expected: members of (height, bin)
  const std::vector<std::vector<size_t>> members = {{0, 1}, {2}, {7},      // z = 0.05: bins 0, 1, 2
                                                    {6},    {},  {3, 4}};  // z = 0.10
  const Csv c(d.dir() / "velocity_profiles_profile.csv");
  EXPECT_EQ(c.header, (std::vector<std::string>{"height [m]", "x [m]", "vz_mean [m/s]", "vz_std [m/s]",
                                                "vx_mean [m/s]", "vx_std [m/s]", "samples [1]"}));
  ASSERT_EQ(c.rows, 6u);
  for (size_t row = 0; row < 6; ++row) {
    SCOPED_TRACE(row);
    EXPECT_DOUBLE_EQ(c["height [m]"][row], row < 3 ? 0.05 : 0.10);
    EXPECT_NEAR(c["x [m]"][row], 0.025 + 0.05 * static_cast<double>(row % 3), 1e-15);
    std::vector<double> vz, vx;
    for (int call = 1; call <= 2; ++call)
      for (size_t k : members[row]) vz.push_back(vz_at(k, call)), vx.push_back(vx_at(k, call));
    EXPECT_EQ(c["samples [1]"][row], static_cast<double>(vz.size()));
    if (vz.empty()) {
      EXPECT_TRUE(std::isnan(c["vz_mean [m/s]"][row]));
      continue;
    }
    auto mean = [](const std::vector<double> &a) {
      double m = 0;
      for (double x : a) m += x;
      return m / static_cast<double>(a.size());
    };
    auto sd = [&](const std::vector<double> &a) {
      const double m = mean(a);
      double q = 0;
      for (double x : a) q += (x - m) * (x - m);
      return std::sqrt(q / static_cast<double>(a.size()));
    };
    EXPECT_NEAR(c["vz_mean [m/s]"][row], mean(vz), 1e-13);
    EXPECT_NEAR(c["vz_std [m/s]"][row], sd(vz), 1e-7);
    EXPECT_NEAR(c["vx_mean [m/s]"][row], mean(vx), 1e-13);
    EXPECT_NEAR(c["vx_std [m/s]"][row], sd(vx), 1e-7);
  }
  const auto &p0 = obs.at("profiles")[0];
  EXPECT_DOUBLE_EQ(p0.at("particle_samples").get<double>(), 8.0);
  EXPECT_NEAR(p0.at("vz_max").get<double>(), (vz_at(7, 1) + vz_at(7, 2)) / 2, 1e-13);
}

TEST(AnalysisMassFlux, CellFluxIsSumOfMomentaOverCellVolume) {
  // grid 3 x 1 x 2 over 0.15 x 0.02 x 0.1: cells 0.05 x 0.02 x 0.05 (V = 5e-5 m^3)
  State s = bed(6);
  set_domain(s, {0, 0, 0}, {0.15, 0.02, 0.1});
  const double px[6] = {0.01, 0.02, 0.06, 0.11, 0.03, 0.14};
  const double pz[6] = {0.01, 0.04, 0.02, 0.03, 0.07, 0.09};
  for (size_t k = 0; k < 6; ++k) {
    s.x[k] = px[k], s.z[k] = pz[k], s.y[k] = 0.01;
    s.radius[k] = 1e-3 * (1 + 0.2 * static_cast<double>(k));  // mixed sizes and masses
    s.mass[k] = kRho * (1 + 0.1 * static_cast<double>(k)) * 4.0 / 3.0 * M_PI * std::pow(s.radius[k], 3);
  }
  Diag d("mass_flux", {{"cells", {3, 1, 2}}, {"heights", {0.02, 0.07}}});
  auto vel = [](size_t k, int call, int axis) {
    return std::sin(1.0 + static_cast<double>(k) + 0.7 * call + 2.0 * axis);
  };
  for (int call = 0; call < 3; ++call) {
    s.v.step = static_cast<uint64_t>(call * 10), s.v.time = 1e-4 * call;
    for (size_t k = 0; k < 6; ++k)
      s.vx[k] = vel(k, call, 0), s.vy[k] = vel(k, call, 1), s.vz[k] = vel(k, call, 2);
    d.analyze(s.sync());
  }
  s.v.step = 100, s.v.time = 1e-3;
  const auto obs = d.finish(s.sync());
  const double vc = 0.05 * 0.02 * 0.05;
  auto cell_of = [&](size_t k) {
    return static_cast<size_t>(px[k] / 0.05) + 3 * static_cast<size_t>(pz[k] / 0.05);
  };
  std::vector<double> eps(6, 0), fx(6, 0), fz(6, 0);
  for (size_t k = 0; k < 6; ++k) {
    eps[cell_of(k)] += 4.0 / 3.0 * M_PI * std::pow(s.radius[k], 3) / vc;
    for (int call = 0; call < 3; ++call) {
      fx[cell_of(k)] += s.mass[k] * vel(k, call, 0) / vc / 3;
      fz[cell_of(k)] += s.mass[k] * vel(k, call, 2) / vc / 3;
    }
  }
  const Csv c(d.dir() / "mass_flux_cells.csv");
  ASSERT_EQ(c.rows, 6u);
  for (size_t cell = 0; cell < 6; ++cell) {
    SCOPED_TRACE(cell);
    EXPECT_NEAR(c["x [m]"][cell], 0.025 + 0.05 * static_cast<double>(cell % 3), 1e-15);
    EXPECT_NEAR(c["z [m]"][cell], 0.025 + 0.05 * static_cast<double>(cell / 3), 1e-15);
    EXPECT_NEAR(c["eps_s [1]"][cell], eps[cell], 1e-14);
    EXPECT_NEAR(c["flux_x [kg/(m^2 s)]"][cell], fx[cell], 1e-12);
    EXPECT_NEAR(c["flux_z [kg/(m^2 s)]"][cell], fz[cell], 1e-12);
  }
  const Csv pr(d.dir() / "mass_flux_profile.csv");
  ASSERT_EQ(pr.rows, 6u);
  for (size_t row = 0; row < 6; ++row) {
    EXPECT_DOUBLE_EQ(pr["height [m]"][row], row < 3 ? 0.02 : 0.07);
    EXPECT_NEAR(pr["flux_z [kg/(m^2 s)]"][row], fz[row], 1e-12);  // one cell in depth
  }
  // layer flows: sum of positive / negative flux_z times the cell's cross-section
  for (size_t layer = 0; layer < 2; ++layer) {
    double up = 0, down = 0;
    for (size_t ix = 0; ix < 3; ++ix)
      (fz[ix + 3 * layer] > 0 ? up : down) += fz[ix + 3 * layer] * 0.05 * 0.02;
    const auto &o = obs.at("profiles")[layer];
    EXPECT_NEAR(o.at("up_flow").get<double>(), up, 1e-15);
    EXPECT_NEAR(o.at("down_flow").get<double>(), down, 1e-15);
    EXPECT_NEAR(o.at("net_flow").get<double>(), up + down, 1e-15);
  }
}

namespace {

// Cell 0 of a 2 x 1 x 1 grid over [0,0.1]x[0,0.02]x[0,0.05] holds 4 particles moving at
// U + (+-a, 0, 0), U + (0, +-b, 0); cell 1 holds one particle (no fluctuation defined).
State four_plus_one(double ux, double uz, double a, double b) {
  State s = bed(5);
  set_domain(s, {0, 0, 0}, {0.1, 0.02, 0.05});
  const double px[5] = {0.01, 0.02, 0.03, 0.04, 0.07};
  const double cx[5] = {a, -a, 0, 0, 0}, cy[5] = {0, 0, b, -b, 0};
  for (size_t k = 0; k < 5; ++k) {
    s.x[k] = px[k], s.y[k] = 0.01, s.z[k] = 0.02;
    s.vx[k] = ux + cx[k], s.vy[k] = cy[k], s.vz[k] = uz;
  }
  s.sync();
  return s;
}

}  // namespace

TEST(AnalysisGranularTemperature, ExactFluctuationEnergyAboutTheCellMean) {
  Diag d("granular_temperature", {{"cells", {2, 1, 1}}, {"phi_bins", 5}, {"phi_max", 0.01}, {"vtr", true}});
  // a fast mean flow (40 m/s) must not cost digits: theta = (2a^2 + 2b^2) / (3 * 4)
  const double a1 = 0.3, b1 = 0.1, a2 = 0.05, b2 = 0.2;
  State s = four_plus_one(40.0, -12.0, a1, b1);
  d.analyze(s.sync());
  State s2 = four_plus_one(40.0, -12.0, a2, b2);
  s2.v.step = 10, s2.v.time = 1e-4;
  d.analyze(s2.sync());
  s2.v.step = 20, s2.v.time = 2e-4;
  const auto obs = d.finish(s2.sync());
  const double th1 = (2 * a1 * a1 + 2 * b1 * b1) / 12, th2 = (2 * a2 * a2 + 2 * b2 * b2) / 12;

  const Csv ts(d.dir() / "granular_temperature.csv");
  ASSERT_EQ(ts.rows, 2u);
  EXPECT_NEAR(ts["theta_mean [m^2/s^2]"][0], th1, 1e-13);
  EXPECT_NEAR(ts["theta_mean [m^2/s^2]"][1], th2, 1e-13);
  EXPECT_EQ(ts["cells [1]"][0], 1.0);

  const Csv cells(d.dir() / "granular_temperature_cells.csv");
  ASSERT_EQ(cells.rows, 2u);
  EXPECT_NEAR(cells["theta [m^2/s^2]"][0], (th1 + th2) / 2, 1e-13);
  EXPECT_TRUE(std::isnan(cells["theta [m^2/s^2]"][1]));  // one particle: never a value
  EXPECT_EQ(cells["samples [1]"][0], 2.0);
  EXPECT_EQ(cells["samples [1]"][1], 0.0);
  const double vcell = 0.05 * 0.02 * 0.05, vp = 4.0 / 3.0 * M_PI * 1e-9;
  EXPECT_NEAR(cells["eps_s [1]"][0], 4 * vp / vcell, 1e-15);
  EXPECT_NEAR(cells["eps_s [1]"][1], vp / vcell, 1e-15);

  // cell 0 has eps_s = 4 vp / vcell = 3.35e-4: bin 0 of 5 over [0, 0.01]
  const Csv phi(d.dir() / "granular_temperature_phi.csv");
  ASSERT_EQ(phi.rows, 5u);
  EXPECT_NEAR(phi["eps_s [1]"][0], 0.001, 1e-15);
  EXPECT_NEAR(phi["theta [m^2/s^2]"][0], (th1 + th2) / 2, 1e-13);
  EXPECT_EQ(phi["samples [1]"][0], 2.0);
  for (size_t b = 1; b < 5; ++b) EXPECT_EQ(phi["samples [1]"][b], 0.0);

  EXPECT_NEAR(obs.at("theta_max").get<double>(), (th1 + th2) / 2, 1e-13);
  EXPECT_NEAR(obs.at("eps_s_at_peak").get<double>(), 0.001, 1e-15);

  // the grid through the real VTK reader
  const std::string script = std::string(WETBED_SOURCE_DIR) + "/tools/read_vtr_check.py";
  const auto [rc, text] = run_command(system_python() + " '" + script + "' '" +
                                      (d.dir() / "granular_temperature.vtr").string() + "'");
  ASSERT_EQ(rc, 0) << "read_vtr_check.py failed (exit 3 = python3-vtk9 missing): " << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("dimensions"), nlohmann::json::array({3, 2, 2}));
  EXPECT_EQ(j.at("cells").get<int>(), 2);
  EXPECT_EQ(j.at("bounds"), nlohmann::json::array({0.0, 0.1, 0.0, 0.02, 0.0, 0.05}));
  EXPECT_DOUBLE_EQ(j.at("time").get<double>(), 2e-4);
  const auto &theta = j.at("cell_arrays").at("theta").at("values");
  EXPECT_NEAR(theta[0][0].get<double>(), (th1 + th2) / 2, 1e-13);
  EXPECT_EQ(theta[1][0].get<double>(), 0.0);
  const auto &vel = j.at("cell_arrays").at("mean_velocity");
  EXPECT_EQ(vel.at("components").get<int>(), 3);
  EXPECT_NEAR(vel.at("values")[0][0].get<double>(), 40.0, 1e-12);
  EXPECT_NEAR(vel.at("values")[0][2].get<double>(), -12.0, 1e-12);
  EXPECT_EQ(j.at("cell_arrays").at("samples").at("values")[0][0].get<double>(), 2.0);
}

TEST(AnalysisGranularTemperature, AverageStartAndBadGrid) {
  Diag d("granular_temperature", {{"cells", {2, 1, 1}}, {"average_start", 1.0}, {"vtr", false}});
  State s = four_plus_one(1.0, 0.0, 0.3, 0.1);
  d.analyze(s.sync());  // before average_start: a time-series row, no average
  s.v.step = 10, s.v.time = 0.5;
  const auto obs = d.finish(s.sync());
  EXPECT_EQ(obs.at("samples").get<int>(), 0);
  EXPECT_TRUE(obs.at("theta_max").is_null());
  EXPECT_EQ(Csv(d.dir() / "granular_temperature.csv").rows, 1u);
  EXPECT_FALSE(fs::exists(d.dir() / "granular_temperature.vtr"));
  EXPECT_NE(create_error("granular_temperature", {{"cells", {2, 1}}}).find("three cell counts"),
            std::string::npos);
}
