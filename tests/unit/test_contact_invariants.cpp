// Invariants every contact law must pass: i<->j symmetry with history, finite outputs at
// extreme admissible inputs, hist_stride and batch layout respected, e_elastic = NULL
// accepted, concurrent calls on one instance, and complete descriptors.
#include "contact_harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

namespace {

using contact::Batch;
using contact::Pair;
using contact::Vec3;

constexpr double kRho = 2505.0;

struct Law {
  std::string name;
  nlohmann::json params;
};

// Every model of the family, in several parameter corners (e = 1 and e = 0.01, clip on
// and off, damping on).
std::vector<Law> all_laws() {
  std::vector<Law> v;
  for (double e : {1.0, 0.01}) {
    for (bool clip : {true, false}) {
      v.push_back({"linear_spring_dashpot", {{"k", 1e4}, {"restitution", e}, {"tensile_clip", clip}}});
      v.push_back({"hertz", {{"youngs_modulus", 7e10}, {"poisson_ratio", 0.25},
                             {"restitution", e}, {"tensile_clip", clip}}});
    }
    v.push_back({"mindlin", {{"youngs_modulus", 7e10}, {"poisson_ratio", 0.25},
                             {"restitution", e}, {"friction", 0.3}}});
  }
  v.push_back({"coulomb_history", {{"k", 2860.0}, {"friction", 0.3}}});
  v.push_back({"coulomb_history", {{"k", 2860.0}, {"friction", 0.3}, {"damping_ratio", 0.5}}});
  v.push_back({"rolling_constant", {{"friction", 0.1}}});
  v.push_back({"rolling_epsd", {{"friction", 0.1}, {"k_n", 1e4}}});
  v.push_back({"rolling_epsd", {{"friction", 0.4}, {"k_n", 1e4}, {"damping_ratio", 0.0}}});
  return v;
}

// A pair trajectory: overlap, normal direction, velocities and spin vary step by step.
Pair trajectory(int s, double r) {
  const double a = 0.05 * s;
  Pair q;
  q.gap = -r * (0.02 + 0.01 * std::sin(0.3 * s));
  q.n = {std::sin(a) * std::cos(2 * a), std::sin(a) * std::sin(2 * a), std::cos(a)};
  q.vn = 0.3 * std::cos(0.2 * s);
  const Vec3 u{0.4 * std::cos(0.1 * s), -0.2, 0.3 * std::sin(0.15 * s)};
  const double l = contact::norm(q.n);
  const Vec3 n = contact::scaled(q.n, 1 / l);
  q.vt = {u[0] - contact::dot(u, n) * n[0], u[1] - contact::dot(u, n) * n[1],
          u[2] - contact::dot(u, n) * n[2]};
  q.wr = {20.0 * std::cos(0.07 * s), 15.0, -30.0 * std::sin(0.05 * s)};
  q.rad_i = q.rad_j = r;
  q.r_eff = r / 2;
  q.m_eff = contact::sphere_mass(r, kRho) / 2;
  return q;
}

// The same contact seen from j: n -> -n, vn and gap unchanged, vt -> -vt, wr -> -wr.
Pair swapped(Pair q) {
  q.n = contact::scaled(q.n, -1);
  q.vt = contact::scaled(q.vt, -1);
  q.wr = contact::scaled(q.wr, -1);
  std::swap(q.i, q.j);
  return q;
}

TEST(ContactInvariants, SwapSymmetryWithHistory) {
  for (const Law &law : all_laws()) {
    auto m = contact::make(law.name, law.params);
    Batch b(2);
    for (int s = 0; s < 300; ++s) {
      const Pair q = trajectory(s, 1.5e-3);
      b.set_pair(0, q);
      b.set_pair(1, swapped(q));
      b.clear_outputs();
      b.fn[0] = b.fn[1] = 0.02;  // preceding stages; small enough to reach sliding
      b.add(*m);
      const double scale = 1e-12 * (std::abs(b.fn[0]) + contact::norm(b.ft(0)) + 1e-30);
      EXPECT_NEAR(b.fn[0], b.fn[1], scale) << law.name << " step " << s;
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(b.ft(0)[c], -b.ft(1)[c], scale) << law.name << " step " << s;
        EXPECT_NEAR(b.tq(0)[c], -b.tq(1)[c], 1e-12 * (contact::norm(b.tq(0)) + 1e-30))
            << law.name << " step " << s;
      }
      EXPECT_NEAR(b.e_elastic[0], b.e_elastic[1], 1e-12 * (b.e_elastic[0] + 1e-30)) << law.name;
    }
  }
}

TEST(ContactInvariants, FiniteAtExtremeInputs) {
  for (const Law &law : all_laws()) {
    auto m = contact::make(law.name, law.params);
    for (double r : {1.5e-3, 1e-9})
      for (double frac : {0.2, 0.9})
        for (double v : {50.0, -50.0})
          for (bool wall : {false, true}) {
            Batch b(1, 3, wall);
            const double mass = contact::sphere_mass(r, kRho);
            Pair q{.gap = -frac * 2 * r, .n = {0.6, 0, 0.8}, .vn = v, .vt = {0, v, 0},
                   .wr = {v / r, 0, -v / r}, .rad_i = r, .rad_j = wall ? 0 : r,
                   .r_eff = wall ? r : r / 2, .m_eff = wall ? mass : mass / 2, .j = 0};
            b.set_pair(0, q);
            if (wall) b.wall_friction = {contact::kNaN};
            for (int s = 0; s < 5; ++s) {
              b.clear_outputs();
              b.fn[0] = 1e3 * r;  // a large compressive normal force
              b.add(*m);
              for (double x : {b.fn[0], b.ftx[0], b.fty[0], b.ftz[0], b.tqx[0], b.tqy[0],
                               b.tqz[0], b.e_elastic[0], b.hist[0], b.hist[1], b.hist[2]})
                EXPECT_TRUE(std::isfinite(x))
                    << law.name << " r " << r << " overlap " << frac << " v " << v << " wall " << wall;
            }
          }
  }
}

TEST(ContactInvariants, BatchLayoutStrideAndNullEnergy) {
  // 7 pairs in one batch with 5 slots per pair must equal 7 single-pair batches with 3,
  // and e_elastic = NULL must change nothing else.
  for (const Law &law : all_laws()) {
    auto m = contact::make(law.name, law.params);
    constexpr int kPairs = 7;
    Batch many(kPairs, 5), many_noe(kPairs, 5);
    std::vector<Batch> single(kPairs, Batch(1, 3));
    for (int s = 0; s < 40; ++s) {
      many.clear_outputs();
      many_noe.clear_outputs();
      for (int p = 0; p < kPairs; ++p) {
        Pair q = trajectory(s + 13 * p, 1e-3 * (1 + p));
        if (p == 3) q.gap = 1e-5;  // one pair in range but not touching
        many.set_pair(p, q);
        many_noe.set_pair(p, q);
        single[p].set_pair(0, q);
        single[p].clear_outputs();
        many.fn[p] = many_noe.fn[p] = single[p].fn[0] = 0.01 * (p + 1);
        single[p].add(*m);
      }
      many.add(*m);
      many_noe.add(*m, /*with_energy=*/false);
      for (int p = 0; p < kPairs; ++p) {
        EXPECT_EQ(many.fn[p], single[p].fn[0]) << law.name;
        EXPECT_EQ(many.ft(p), single[p].ft(0)) << law.name;
        EXPECT_EQ(many.tq(p), single[p].tq(0)) << law.name;
        EXPECT_EQ(many.e_elastic[p], single[p].e_elastic[0]) << law.name;
        EXPECT_EQ(many.slot3(p), single[p].slot3(0)) << law.name;
        EXPECT_EQ(many.slots(p)[3], 0.0) << law.name << ": wrote past its 3 slots";
        EXPECT_EQ(many_noe.fn[p], many.fn[p]) << law.name;
        EXPECT_EQ(many_noe.ft(p), many.ft(p)) << law.name;
        EXPECT_EQ(many_noe.tq(p), many.tq(p)) << law.name;
      }
    }
  }
}

TEST(ContactInvariants, ConcurrentCallsOnOneInstance) {
  // compute is const: two threads on disjoint batches give the serial result
  for (const Law &law : all_laws()) {
    auto m = contact::make(law.name, law.params);
    constexpr int kPairs = 2000, kSteps = 10;
    Batch a(kPairs), c(kPairs), serial_a(kPairs), serial_c(kPairs);
    auto fill = [&](Batch &b, int s, int off) {
      b.clear_outputs();
      for (int p = 0; p < kPairs; ++p) {
        b.set_pair(p, trajectory(s + p + off, 1e-3));
        b.fn[p] = 0.05;
      }
    };
    for (int s = 0; s < kSteps; ++s) {
      fill(a, s, 0);
      fill(c, s, 7);
      fill(serial_a, s, 0);
      fill(serial_c, s, 7);
      std::thread t1([&] { a.add(*m); });
      std::thread t2([&] { c.add(*m); });
      t1.join();
      t2.join();
      serial_a.add(*m);
      serial_c.add(*m);
    }
    EXPECT_EQ(a.fn, serial_a.fn) << law.name;
    EXPECT_EQ(c.ftx, serial_c.ftx) << law.name;
    EXPECT_EQ(c.tqy, serial_c.tqy) << law.name;
    EXPECT_EQ(a.hist, serial_a.hist) << law.name;
  }
}

TEST(ContactInvariants, Descriptors) {
  struct Expect {
    const char *name;
    wb_stage stage;
    size_t slots;
    uint32_t fields;
  };
  for (const Expect &e : {Expect{"linear_spring_dashpot", WB_STAGE_CONTACT_NORMAL, 0, 0},
                          Expect{"hertz", WB_STAGE_CONTACT_NORMAL, 0, 0},
                          Expect{"coulomb_history", WB_STAGE_CONTACT_TANGENTIAL, 3, 0},
                          Expect{"mindlin", WB_STAGE_CONTACT_TANGENTIAL, 3, 0},
                          Expect{"rolling_constant", WB_STAGE_ROLLING, 0, WB_FIELD_ROLLING_VELOCITY},
                          Expect{"rolling_epsd", WB_STAGE_ROLLING, 3, WB_FIELD_ROLLING_VELOCITY}}) {
    const wetbed::LoadedModel &lm = contact::model(e.name);
    const wb_model_desc &d = *lm.desc;
    EXPECT_EQ(lm.family, "contact");
    EXPECT_EQ(d.stage, e.stage) << e.name;
    EXPECT_STREQ(d.version, "1.0.0");
    EXPECT_EQ(d.history_slots, e.slots) << e.name;
    EXPECT_EQ(d.fields_read, e.fields) << e.name;
    ASSERT_NE(d.doc, nullptr);
    EXPECT_GT(std::string(d.doc).size(), 200u) << e.name << ": doc must state the formula";
    // contact laws act only in contact: no range beyond gap = 0 (NULL means 0)
    EXPECT_EQ(d.interaction_range, nullptr) << e.name;
    for (size_t k = 0; k < d.n_params; ++k) {
      const wb_param &p = d.params[k];
      EXPECT_NE(p.unit, nullptr) << e.name << "." << p.name;
      ASSERT_NE(p.doc, nullptr) << e.name << "." << p.name;
      EXPECT_GT(std::string(p.doc).size(), 10u) << e.name << "." << p.name;
      if (std::string(p.name) == "wall_friction") {
        EXPECT_FALSE(p.required);
        EXPECT_TRUE(wetbed::param_default(p).is_null()) << e.name << ": null = same as friction";
      }
    }
  }
}

}  // namespace
