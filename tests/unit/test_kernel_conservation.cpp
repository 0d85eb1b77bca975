// Kernel: Newton's third law through the whole pair pipeline. A dense gas of polydisperse
// spheres with random velocities and spins, no walls, no gravity: total linear momentum
// and total angular momentum about the origin, L = sum m x × v + I w, are conserved by
// every contact-model combination.
#include "run_helpers.hpp"

#include <wetbed/kernel/simulation.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace wetbed;
using nlohmann::json;

namespace {

constexpr double kDt = 1e-6;

// 8 x 8 x 8 spheres of diameter 1.6 .. 2.0 mm on a 2.05 mm lattice (all touching their
// neighbours within a few collisions), velocities up to 1 m/s, spins up to 500 rad/s.
json gas_scene(const json &contact) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  json pos = json::array(), vel = json::array(), spin = json::array(), dia = json::array();
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) {
        pos.push_back({2.05e-3 * i, 2.05e-3 * j, 2.05e-3 * k});
        vel.push_back({u(rng), u(rng), u(rng)});
        spin.push_back({500 * u(rng), 500 * u(rng), 500 * u(rng)});
        dia.push_back(1.8e-3 + 0.2e-3 * u(rng));
      }
  return {{"schema_version", 1},
          {"domain", {{"lo", {-0.01, -0.01, -0.01}}, {"hi", {0.025, 0.025, 0.025}}}},
          {"time", {{"dt", kDt}, {"end", 1}}},
          {"gravity", {0, 0, 0}},
          {"materials", {{"glass", {{"density", 2500}, {"diameter", 2e-3}}}}},
          {"particles",
           {{{"material", "glass"},
             {"insert", "list"},
             {"positions", pos},
             {"velocities", vel},
             {"angular_velocities", spin},
             {"diameters", dia}}}},
          {"effects", {{"contact", contact}}}};
}

struct Moments {
  std::array<double, 3> p{}, l{};
  double p_scale = 0, l_scale = 0;  // sums of |m v| and |m x × v| + |I w|
};

Moments moments(const ParticleStore &s) {
  Moments m;
  for (std::size_t a = 0; a < s.size(); ++a) {
    const double ms = s.mass[a];
    const double px = ms * s.vx[a], py = ms * s.vy[a], pz = ms * s.vz[a];
    m.p[0] += px;
    m.p[1] += py;
    m.p[2] += pz;
    m.p_scale += std::sqrt(px * px + py * py + pz * pz);
    const double lx = s.y[a] * pz - s.z[a] * py, ly = s.z[a] * px - s.x[a] * pz,
                 lz = s.x[a] * py - s.y[a] * px;
    const double sx = s.inertia[a] * s.wx[a], sy = s.inertia[a] * s.wy[a], sz = s.inertia[a] * s.wz[a];
    m.l[0] += lx + sx;
    m.l[1] += ly + sy;
    m.l[2] += lz + sz;
    m.l_scale += std::sqrt(lx * lx + ly * ly + lz * lz) + std::sqrt(sx * sx + sy * sy + sz * sz);
  }
  return m;
}

struct Combination {
  std::string name;
  json contact;
};

std::vector<Combination> combinations() {
  const json linear = {{"model", "linear_spring_dashpot"}, {"k", 1e4}, {"restitution", 0.7}};
  const json coulomb = {{"model", "coulomb_history"}, {"k", 2857}, {"friction", 0.5}, {"damping_ratio", 0.1}};
  const json hertz = {
      {"model", "hertz"}, {"youngs_modulus", 5e7}, {"poisson_ratio", 0.3}, {"restitution", 0.7}};
  const json mindlin = {{"model", "mindlin"},
                        {"youngs_modulus", 5e7},
                        {"poisson_ratio", 0.3},
                        {"friction", 0.5},
                        {"restitution", 0.7}};
  const json epsd = {{"model", "rolling_epsd"}, {"friction", 0.1}, {"k_n", 1e4}, {"damping_ratio", 0.3}};
  const json rconst = {{"model", "rolling_constant"}, {"friction", 0.1}};
  return {{"linear+coulomb", {{"normal", linear}, {"tangential", coulomb}}},
          {"hertz+mindlin", {{"normal", hertz}, {"tangential", mindlin}}},
          {"hertz+mindlin+rolling_epsd", {{"normal", hertz}, {"tangential", mindlin}, {"rolling", epsd}}},
          {"linear+coulomb+rolling_constant",
           {{"normal", linear}, {"tangential", coulomb}, {"rolling", rconst}}}};
}

// Without a tangential stage: central normal forces and rolling couples only.
std::vector<Combination> central_combinations() {
  const json linear = {{"model", "linear_spring_dashpot"}, {"k", 1e4}, {"restitution", 0.7}};
  const json hertz = {
      {"model", "hertz"}, {"youngs_modulus", 5e7}, {"poisson_ratio", 0.3}, {"restitution", 0.7}};
  const json epsd = {{"model", "rolling_epsd"}, {"friction", 0.1}, {"k_n", 1e4}, {"damping_ratio", 0.3}};
  const json rconst = {{"model", "rolling_constant"}, {"friction", 0.1}};
  return {{"linear", {{"normal", linear}}},
          {"hertz+rolling_epsd", {{"normal", hertz}, {"rolling", epsd}}},
          {"linear+rolling_constant", {{"normal", linear}, {"rolling", rconst}}}};
}

// Linear momentum: each pair adds F to i and -F to j, so the sum changes only by the
// round-off of the force sums: per step about eps * sum |F| dt, far below the 1e-13 of
// sum |m v| allowed after 1000 steps.
TEST(KernelConservation, LinearMomentumToRoundOffForEveryModelCombination) {
  for (const auto &c : combinations()) {
    const Scene scene = wbtest::resolve(gas_scene(c.contact));
    RunOptions opt;
    opt.threads = 1;
    Simulation sim(scene, nullptr, opt);
    const Moments m0 = moments(sim.particles());
    double ke0 = 0;
    for (std::size_t a = 0; a < sim.particles().size(); ++a) {
      const auto &s = sim.particles();
      ke0 += s.mass[a] * (s.vx[a] * s.vx[a] + s.vy[a] * s.vy[a] + s.vz[a] * s.vz[a]);
    }
    for (int s = 0; s < 1000; ++s) {
      sim.step();
      if (s % 100 == 0) {
        const Moments m = moments(sim.particles());
        for (int d = 0; d < 3; ++d)
          ASSERT_NEAR(m.p[d], m0.p[d], 1e-13 * m0.p_scale) << c.name << " step " << s;
      }
    }
    const auto &st = sim.particles();
    double ke = 0;
    for (std::size_t a = 0; a < st.size(); ++a)
      ke += st.mass[a] * (st.vx[a] * st.vx[a] + st.vy[a] * st.vy[a] + st.vz[a] * st.vz[a]);
    EXPECT_LT(ke, 0.98 * ke0) << c.name << ": no dissipation, so hardly any collisions happened";
  }
}

double max_angular_momentum_drift(const Combination &c) {
  const Scene scene = wbtest::resolve(gas_scene(c.contact));
  RunOptions opt;
  opt.threads = 1;
  Simulation sim(scene, nullptr, opt);
  const Moments m0 = moments(sim.particles());
  double worst = 0;
  for (int s = 0; s < 1000; ++s) {
    sim.step();
    if (s % 50 == 0) {
      const Moments m = moments(sim.particles());
      for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(m.l[d] - m0.l[d]) / m0.l_scale);
    }
  }
  std::printf("  %-32s max |L - L0| / sum|L_i| = %.2e\n", c.name.c_str(), worst);
  return worst;
}

// Angular momentum about the origin, L = sum m x × v + I w. Normal forces act along the
// line of centres and rolling torques are pure couples (+M on i, -M on j): L is conserved
// to round-off (seen 6e-16 relative).
TEST(KernelConservation, AngularMomentumToRoundOffWithCentralForcesAndRollingCouples) {
  for (const auto &c : central_combinations()) EXPECT_LT(max_angular_momentum_drift(c), 1e-13) << c.name;
}

// With tangential forces L is conserved only if the lever arms of the two torques add up
// to the distance of the centres: the kernel puts the contact point midway in the overlap,
// l_i = R_i + gap/2, l_j = R_j + gap/2 (simulation.cpp), for the torques and for the
// contact-point velocity. With lever arms R_i and R_j instead (the kernel before commit
// 0982067) each tangential contact changed L by delta n × F_t: 4e-6 .. 6e-6 of sum |L_i|
// over these 1000 steps, an O(delta/R) defect that this test caught.
TEST(KernelConservation, AngularMomentumToRoundOffWithTangentialForces) {
  for (const auto &c : combinations()) EXPECT_LT(max_angular_momentum_drift(c), 1e-12) << c.name;
}

}  // namespace
