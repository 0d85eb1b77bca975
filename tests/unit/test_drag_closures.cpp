// Drag closures of libwetbed_drag.so against their papers' formulas (written here in the
// papers' own beta or force form and converted with f_hat = beta d^2/(18 mu eps phi) or
// f_hat = F/(3 pi mu d eps W)), their limits (Re -> 0, eps -> 1), finiteness over a dense
// (eps, Re) grid including Re = 0, Gidaspow's jump and Tang's as-printed Beetstra. The
// per-closure suite (EveryDragClosure) runs for every drag model the registry lists; a
// model without an entry in kFixtures fails, named.
#include "drag_harness.hpp"
#include "model_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

namespace {

constexpr double kD = 3e-3, kRho = 1.2, kMu = 1.8e-5;  // as in drag_harness.hpp
constexpr double kPi = std::numbers::pi;

double slip_of(double eps, double re) { return re * kMu / (kRho * eps * kD); }
double f_from_beta(double beta, double eps) { return beta * kD * kD / (18 * kMu * eps * (1 - eps)); }
double f_from_force(double force, double eps, double re) {
  return force / (3 * kPi * kMu * kD * eps * slip_of(eps, re));
}

// ---- the papers' formulas, in their own form ---------------------------------------------
double beetstra_2007(double eps, double re) {  // Beetstra et al. 2007, normalised force
  const double phi = 1 - eps;
  return 10 * phi / (eps * eps) + eps * eps * (1 + 1.5 * std::sqrt(phi)) +
         0.413 * re / (24 * eps * eps) * (1 / eps + 3 * eps * phi + 8.4 * std::pow(re, -0.343)) /
             (1 + std::pow(10, 3 * phi) * std::pow(re, -(1 + 4 * phi) / 2));
}
double tang_eq15_beta(double eps, double re) {  // Tang 2017 Eq. 15-17 literally
  const double phi = 1 - eps;
  const double k1 = 180 + 18 * std::pow(eps, 4) / phi * (1 + 1.5 * std::sqrt(phi));
  const double k2 = 0.31 * (1 / eps + 3 * eps * phi + 8.4 * std::pow(re, -0.343)) /
                    (1 + std::pow(10, 3 * phi) * std::pow(re, 2 * eps - 2.5));
  return k1 * kMu * phi * phi / (kD * kD * eps) + k2 * kMu * phi * re / (kD * kD);
}
double koch_hill_beta(double eps, double re) {  // Tang Eq. 19-21
  const double phi = 1 - eps;
  const double f0 = phi < 0.4
                        ? (1 + 3 * std::sqrt(phi / 2) + 135.0 / 64 * phi * std::log(phi) + 16.14 * phi) /
                              (1 + 0.681 * phi - 8.48 * phi * phi + 8.16 * std::pow(phi, 3))
                        : 10 * phi / std::pow(eps, 3);
  const double f3 = 0.0673 + 0.212 * phi + 0.0232 / std::pow(eps, 5);
  return 18 * kMu * eps * eps * phi / (kD * kD) * (f0 + 0.5 * f3 * re);
}
double cd_schiller_naumann(double re) {
  return re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
}
double ergun_beta(double eps, double re) {  // Tang Eq. 22, dense branch
  const double phi = 1 - eps, w = slip_of(eps, re);
  return 150 * phi * phi * kMu / (eps * kD * kD) + 1.75 * kRho * phi * w / kD;
}
double wen_yu_beta(double eps, double re) {  // Tang Eq. 22-23, dilute branch
  const double phi = 1 - eps, w = slip_of(eps, re);
  return 0.75 * cd_schiller_naumann(re) * kRho * phi * std::pow(eps, -1.65) * w / kD;
}
double di_felice_force(double eps, double re) {  // Di Felice 1994
  const double w = slip_of(eps, re);
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
  return 0.5 * cd * kRho * (kPi * kD * kD / 4) * std::pow(eps, 2 - chi) * w * w;
}
double tenneti_2011(double eps, double re) {
  const double phi = 1 - eps;
  return (1 + 0.15 * std::pow(re, 0.687)) / std::pow(eps, 3) + 5.81 * phi / std::pow(eps, 3) +
         0.48 * std::cbrt(phi) / std::pow(eps, 4) +
         std::pow(phi, 3) * re * (0.95 + 0.61 * std::pow(phi, 3) / (eps * eps));
}
double schiller_naumann_force(double eps, double re) {  // isolated sphere at slip W
  const double w = slip_of(eps, re), re_p = kRho * kD * w / kMu;
  return 0.5 * cd_schiller_naumann(re_p) * kRho * (kPi * kD * kD / 4) * w * w;
}

struct Point {
  double eps, re;
};
const Point kPoints[] = {{0.4, 10},   {0.45, 1000}, {0.55, 200}, {0.7, 50},
                         {0.85, 500}, {0.9, 3},     {0.95, 2000}};

void expect_rel(double got, double want, double tol, const std::string &what) {
  EXPECT_NEAR(got, want, tol * std::abs(want)) << what;
}
std::string where(const std::string &m, Point p) {
  return m + " at eps = " + std::to_string(p.eps) + ", Re = " + std::to_string(p.re);
}

// ---- every drag model of the registry ------------------------------------------------------

// What the per-closure invariants need of a model: its paper's f_hat, and its Stokes limit
// (f_hat at Re -> 0, eps -> 1; 1 unless the closure's own form says otherwise).
struct DragFixture {
  double (*reference)(double eps, double re);
  double stokes_limit = 1.0;
};

// One entry per drag closure. A new closure must add its paper's formula here: without one
// every EveryDragClosure test of that model fails, and so does EveryRegisteredModelHasAFixture.
const std::map<std::string, DragFixture> kFixtures{
    {"beetstra", {beetstra_2007}},
    {"beetstra_tang2017_as_printed",
     {[](double e, double r) { return f_from_beta(tang_eq15_beta(e, r), e); }}},
    {"koch_hill", {[](double e, double r) { return f_from_beta(koch_hill_beta(e, r), e); }}},
    {"ergun", {[](double e, double r) { return f_from_beta(ergun_beta(e, r), e); }, 0.0}},
    {"wen_yu", {[](double e, double r) { return f_from_beta(wen_yu_beta(e, r), e); }}},
    {"gidaspow",
     {[](double e, double r) { return f_from_beta(e <= 0.8 ? ergun_beta(e, r) : wen_yu_beta(e, r), e); }}},
    {"di_felice",
     {[](double e, double r) { return f_from_force(di_felice_force(e, r), e, r); }, 4.8 * 4.8 / 24}},
    {"tenneti", {tenneti_2011}},
    {"schiller_naumann",
     {[](double e, double r) { return f_from_force(schiller_naumann_force(e, r), e, r); }}},
    {"stokes", {[](double e, double r) { return f_from_force(3 * kPi * kMu * kD * slip_of(e, r), e, r); }}},
};

const char *const kFixtureWhere = "kFixtures in tests/unit/test_drag_closures.cpp";
const char *const kFixtureWhat = "the paper's f_hat(eps, Re) and the Stokes limit";

class EveryDragClosure : public ::testing::TestWithParam<std::string> {
 protected:
  // The model's fixture; the test fails (naming the model) when it has none.
  const DragFixture *fixture() const {
    const DragFixture *f = wbtest::fixture_for(kFixtures, GetParam());
    if (!f)
      ADD_FAILURE() << wbtest::no_fixture_message("drag", GetParam(), "libwetbed_drag.so", kFixtureWhere,
                                                  kFixtureWhat);
    return f;
  }
};

TEST_P(EveryDragClosure, MatchesItsPublishedFormula) {
  const DragFixture *f = fixture();
  if (!f) return;
  const std::string &m = GetParam();
  for (const Point p : kPoints)
    expect_rel(drag::f_hat(m, p.eps, p.re), f->reference(p.eps, p.re), 1e-12, where(m, p));
}

TEST_P(EveryDragClosure, StokesLimitAtReZeroAndEpsOne) {
  // f_hat -> 1 as Re -> 0, eps -> 1, except where the closure's own form says otherwise
  const DragFixture *f = fixture();
  if (!f) return;
  const std::string &m = GetParam();
  const double want = f->stokes_limit;
  EXPECT_DOUBLE_EQ(drag::f_hat(m, 1.0, 0.0), want) << m;
  // (some closures approach their limit like sqrt(Re) or phi^(1/3): small steps)
  EXPECT_NEAR(drag::f_hat(m, 1.0, 1e-14), want, 1e-5) << m << ": Re = 0 is not the Re -> 0 limit";
  EXPECT_NEAR(drag::f_hat(m, 1 - 1e-15, 0.0), want, 1e-5) << m << ": eps = 1 is not the eps -> 1 limit";
}

TEST_P(EveryDragClosure, ReZeroIsTheLimitOfSmallRe) {
  const std::string &m = GetParam();
  for (double eps : {0.3, 0.4, 0.6, 0.8, 0.81, 0.95}) {
    const double at0 = drag::f_hat(m, eps, 0.0);
    EXPECT_NEAR(drag::f_hat(m, eps, 1e-14), at0, 1e-6 * at0) << m << " eps = " << eps;
  }
}

TEST_P(EveryDragClosure, FiniteAndPositiveOnADenseGridIncludingReZero) {
  const DragFixture *f = fixture();
  if (!f) return;
  const std::string &m = GetParam();
  std::vector<double> eps, re;
  for (int i = 0; i <= 140; ++i)
    for (int j = -1; j <= 100; ++j) {
      eps.push_back(0.3 + 0.7 * i / 140.0);
      // Re = 0 (W = 0), then 1e-12 .. 1e4 geometric, and the Cd switch at 1000 exactly
      re.push_back(j < 0 ? 0.0 : j == 100 ? 1000.0 : std::pow(10.0, -12 + 16.0 * j / 99.0));
    }
  eps.back() = 1.0;
  const drag::Result r = drag::run(drag::instance(m), eps, re);
  ASSERT_EQ(r.rc, 0) << m << ": " << r.error;
  for (std::size_t k = 0; k < eps.size(); ++k) {
    ASSERT_TRUE(std::isfinite(r.f_hat[k])) << m << " eps = " << eps[k] << " Re = " << re[k];
    if (f->stokes_limit == 0.0 && eps[k] == 1.0 && re[k] == 0.0) {
      EXPECT_EQ(r.f_hat[k], 0.0) << m << " has no single-particle limit (documented)";
      continue;
    }
    ASSERT_GT(r.f_hat[k], 0.0) << m << " eps = " << eps[k] << " Re = " << re[k];
  }
}

TEST_P(EveryDragClosure, InvalidInputIsReportedWithTheParticle) {
  const std::string &m = GetParam();
  for (Point bad :
       {Point{0.0, 1}, Point{1.5, 1}, Point{std::nan(""), 1}, Point{0.5, -1}, Point{0.5, HUGE_VAL}}) {
    const drag::Result r = drag::run(drag::instance(m), {0.5, 0.6, bad.eps}, {1, 2, bad.re});
    EXPECT_NE(r.rc, 0) << m;
    EXPECT_NE(r.error.find("particle 2"), std::string::npos) << m << ": " << r.error;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryDragClosure,
                         ::testing::ValuesIn(wbtest::stage_models_or_empty([] { return &drag::registry(); },
                                                                           {WB_STAGE_DRAG})),
                         wbtest::model_param_name);

TEST(DragClosures, EveryRegisteredModelHasAFixture) {
  // Asks the registry at run time: a closure added to the plugin after this binary was
  // built (so not yet among the EveryDragClosure instances ctest lists) still fails here.
  const std::vector<std::string> models = drag::models();
  ASSERT_FALSE(models.empty()) << "libwetbed_drag.so lists no drag model";
  for (const auto &m : wbtest::missing_fixtures(models, kFixtures))
    ADD_FAILURE() << wbtest::no_fixture_message("drag", m, "libwetbed_drag.so", kFixtureWhere, kFixtureWhat);
  for (const auto &m : wbtest::stale_fixtures(models, kFixtures))
    ADD_FAILURE() << "kFixtures names '" << m
                  << "', which libwetbed_drag.so does not list (renamed or removed?)";
}

TEST(DragClosures, AModelWithoutFixtureIsReportedByName) {
  // The detection itself: a drag model unknown to the table is found missing and named.
  std::vector<std::string> models = drag::models();
  models.push_back("made_up_closure");
  EXPECT_EQ(wbtest::fixture_for(kFixtures, "made_up_closure"), nullptr);
  EXPECT_NE(wbtest::fixture_for(kFixtures, "beetstra"), nullptr);
  EXPECT_EQ(wbtest::missing_fixtures(models, kFixtures), std::vector<std::string>{"made_up_closure"});
  models.erase(std::find(models.begin(), models.end(), "stokes"));
  EXPECT_EQ(wbtest::stale_fixtures(models, kFixtures), std::vector<std::string>{"stokes"});
  const std::string msg =
      wbtest::no_fixture_message("drag", "made_up_closure", "libwetbed_drag.so", kFixtureWhere, kFixtureWhat);
  EXPECT_NE(msg.find("'made_up_closure'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("kFixtures"), std::string::npos) << msg;
}

TEST(DragClosures, TangsBeetstraWithTheOneOverEpsRestoredIsBeetstra) {
  // Eq. 15 with K2 mu phi Re/(d^2 eps) and 0.413*18/24 for 0.31 is Beetstra's closure
  for (const Point p : kPoints) {
    const double e = p.eps, r = p.re, phi = 1 - e;
    const double k1 = 180 + 18 * std::pow(e, 4) / phi * (1 + 1.5 * std::sqrt(phi));
    const double k2 = 0.413 * 18 / 24 * (1 / e + 3 * e * phi + 8.4 * std::pow(r, -0.343)) /
                      (1 + std::pow(10, 3 * phi) * std::pow(r, 2 * e - 2.5));
    const double beta = k1 * kMu * phi * phi / (kD * kD * e) + k2 * kMu * phi * r / (kD * kD * e);
    expect_rel(drag::f_hat("beetstra", e, r), f_from_beta(beta, e), 1e-12,
               where("beetstra vs Tang+1/eps", p));
  }
}

TEST(DragClosures, GidaspowJumpsAtEpsPointEight) {
  const double below = 0.8, above = std::nextafter(0.8, 1.0);
  for (double re : {0.0, 1.0, 100.0, 1000.0}) {
    const double ergun = f_from_beta(ergun_beta(below, std::max(re, 1e-300)), below);
    const double wen_yu = re > 0 ? f_from_beta(wen_yu_beta(above, re), above) : std::pow(above, -3.65);
    const double lo = drag::f_hat("gidaspow", below, re), hi = drag::f_hat("gidaspow", above, re);
    expect_rel(lo, ergun, 1e-12, "Ergun side");
    expect_rel(hi, wen_yu, 1e-12, "Wen-Yu side");
    std::printf("gidaspow at eps = 0.8, Re = %g: Ergun f_hat = %.6g, Wen-Yu f_hat = %.6g, jump x%.4f\n", re,
                lo, hi, lo / hi);
    // the jump is real: 15 % at Re = 0, 6 % at Re = 1 (smallest), a factor 3.7 at Re = 1000
    EXPECT_GT(lo / hi, 1.05) << "Re = " << re;
  }
  EXPECT_NEAR(drag::f_hat("gidaspow", 0.8, 0) / drag::f_hat("gidaspow", above, 0),
              (150.0 / 18 * 0.2 / 0.64) / std::pow(0.8, -3.65), 1e-9);
  EXPECT_NEAR(drag::f_hat("gidaspow", 0.8, 1000) / drag::f_hat("gidaspow", above, 1000), 3.73, 0.01);
}

TEST(DragClosures, TangAsPrintedBeetstraGives45PercentAtEps04Re1000) {
  const double printed = drag::f_hat("beetstra_tang2017_as_printed", 0.4, 1000);
  const double beetstra = drag::f_hat("beetstra", 0.4, 1000);
  std::printf("as-printed / Beetstra at eps = 0.4, Re = 1000: %.4f\n", printed / beetstra);
  expect_rel(printed / beetstra, f_from_beta(tang_eq15_beta(0.4, 1000), 0.4) / beetstra_2007(0.4, 1000),
             1e-12, "ratio");
  EXPECT_NEAR(printed / beetstra, 0.45, 0.005);
  // the viscous parts agree: same drag at Re = 0
  EXPECT_DOUBLE_EQ(drag::f_hat("beetstra_tang2017_as_printed", 0.4, 0), drag::f_hat("beetstra", 0.4, 0));
}

TEST(DragClosures, KochHillBranchesMeetWithinOnePercentAtPhiPointFour) {
  const double lo = drag::f_hat("koch_hill", std::nextafter(0.6, 1.0), 0),
               hi = drag::f_hat("koch_hill", 0.6, 0);
  EXPECT_NEAR(lo / hi, 1.0, 0.012);
  EXPECT_NEAR(hi, 0.6 * 10 * 0.4 / std::pow(0.6, 3), 1e-12);
}

TEST(DragClosures, TerminalVelocityOfTheSourceStudysParticles) {
  // docs/closures.md: d = 3 mm, rho_p = 2505 in air fall at about 13.6 m/s (Cd = 0.44 regime).
  // Solve F_d(W) = (rho_p - rho_g) V g with each single-particle limit (eps = 1).
  const double rho_p = 2505, g = 9.81, weight = (rho_p - kRho) * kPi * kD * kD * kD / 6 * g;
  for (const std::string m : {"schiller_naumann", "wen_yu", "gidaspow"}) {
    double lo = 0.01, hi = 100;
    for (int it = 0; it < 200; ++it) {
      const double w = 0.5 * (lo + hi), re = kRho * kD * w / kMu;
      (3 * kPi * kMu * kD * w * drag::f_hat(m, 1.0, re) > weight ? hi : lo) = w;
    }
    const double closed_form = std::sqrt(4 * g * kD * (rho_p - kRho) / (3 * 0.44 * kRho));
    EXPECT_NEAR(lo, closed_form, 1e-9) << m;
    EXPECT_NEAR(lo, 13.6, 0.05) << m;
  }
}

}  // namespace
