// The bridge loop's own elementary functions (plugins/cohesion/pair_math.hpp) against
// libm over the ranges the lubrication update and the rupture criterion use, and at
// their edges: 1 - exp(-x) (x = 0, tiny, the Taylor/doubling seam, the cap at 40,
// NaN), ln y (powers of two, the sqrt(2) seam of the mantissa reduction, +inf), and the
// cube root (bridge volumes, powers of eight).
#include <pair_math.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

using wb::cohesion::cbrt_positive;
using wb::cohesion::kExpm1SeriesRange;
using wb::cohesion::log_positive;
using wb::cohesion::one_minus_exp_neg;
using wb::cohesion::one_minus_exp_neg_small;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// |a - b| <= ulps * eps * |b|
::testing::AssertionResult within_ulps(double a, double b, double ulps) {
  if (std::fabs(a - b) <= ulps * kEps * std::fabs(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a << " vs " << b << ": " << std::fabs(a - b) / (kEps * std::fabs(b)) << " ulp";
}

// log-uniform samples in [10^lo, 10^hi]
std::vector<double> samples(double lo, double hi, int n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(std::pow(10.0, u(g)));
  return v;
}

TEST(CohesionMath, OneMinusExpNegAgainstExpm1) {
  for (double x : samples(-15, std::log10(40.0), 200000, 1))
    ASSERT_TRUE(within_ulps(one_minus_exp_neg(x), -std::expm1(-x), 8)) << x;
  // the seam of the Taylor part (x / 256 at its bound 40 / 256) and plain values
  for (double x : {1e-300, 1e-20, 1e-8, 0.1, 0.15625, 1.0, 2.0, 39.999, 40.0})
    EXPECT_TRUE(within_ulps(one_minus_exp_neg(x), -std::expm1(-x), 8)) << x;
  EXPECT_EQ(one_minus_exp_neg(0.0), 0.0);
  EXPECT_EQ(one_minus_exp_neg(41.0), 1.0);  // 1 - e^-41 rounds to 1
  EXPECT_EQ(one_minus_exp_neg(1e300), 1.0);
  EXPECT_EQ(one_minus_exp_neg(HUGE_VAL), 1.0);
  EXPECT_TRUE(std::isnan(one_minus_exp_neg(std::nan(""))));
  // never above 1 (the update must never reverse the pair's velocity) and monotone to
  // round-off on a fine grid (near saturation the doublings may round an ulp down)
  double prev = 0;
  for (int k = 1; k <= 100000; ++k) {
    const double v = one_minus_exp_neg(k * 4e-4);
    ASSERT_LE(v, 1.0) << k;
    ASSERT_GE(v, prev - 2 * kEps) << k;
    prev = v;
  }
}

// The series alone (the lubrication step of a chunk whose x are all <= 40/256): the same
// accuracy as the doubling path over its range, and the two agree to a few ulp.
TEST(CohesionMath, OneMinusExpNegSmallAgainstExpm1) {
  EXPECT_EQ(kExpm1SeriesRange, 40.0 / 256.0);
  for (double x : samples(-15, std::log10(kExpm1SeriesRange), 200000, 4)) {
    ASSERT_TRUE(within_ulps(one_minus_exp_neg_small(x), -std::expm1(-x), 4)) << x;
    ASSERT_TRUE(within_ulps(one_minus_exp_neg_small(x), one_minus_exp_neg(x), 8)) << x;
  }
  for (double x : {1e-300, 1e-20, 1e-8, 1e-3, 0.1, kExpm1SeriesRange})
    EXPECT_TRUE(within_ulps(one_minus_exp_neg_small(x), -std::expm1(-x), 4)) << x;
  EXPECT_EQ(one_minus_exp_neg_small(0.0), 0.0);
  EXPECT_TRUE(std::isnan(one_minus_exp_neg_small(std::nan(""))));
  double prev = 0;  // monotone, below 1
  for (int k = 1; k <= 100000; ++k) {
    const double v = one_minus_exp_neg_small(k * (kExpm1SeriesRange / 100000));
    ASSERT_LT(v, 1.0) << k;
    ASSERT_GE(v, prev) << k;
    prev = v;
  }
}

TEST(CohesionMath, LogPositiveAgainstLibm) {
  for (double y : samples(-300, 300, 200000, 2)) {
    const double ref = std::log(y);
    // near y = 1 the relative error of any log grows; compare absolutely there
    if (std::fabs(ref) < 1e-3)
      ASSERT_NEAR(log_positive(y), ref, 4 * kEps) << y;
    else
      ASSERT_TRUE(within_ulps(log_positive(y), ref, 4)) << y;
  }
  for (int e = -1000; e <= 1000; e += 7)
    EXPECT_TRUE(within_ulps(log_positive(std::ldexp(1.0, e)), e * std::log(2.0), 4)) << e;
  const double s2 = std::sqrt(2.0);
  for (double y : {std::nextafter(s2, 0.0), s2, std::nextafter(s2, 2.0), 2 * s2, 1e-5 * s2})
    EXPECT_TRUE(within_ulps(log_positive(y), std::log(y), 4)) << y;
  EXPECT_EQ(log_positive(1.0), 0.0);
  const double at_inf = log_positive(HUGE_VAL);
  EXPECT_TRUE(std::isfinite(at_inf));
  EXPECT_NEAR(at_inf, std::log(std::numeric_limits<double>::max()), 1e-12 * at_inf);
}

TEST(CohesionMath, CubeRootAgainstCbrt) {
  for (double V : samples(-37, 37, 200000, 3))
    ASSERT_TRUE(within_ulps(cbrt_positive(V), std::cbrt(V), 4)) << V;
  // bridge volumes of the source study's 3 mm beads (1e-17 ... 1e-9 m^3)
  for (double V : samples(-17, -9, 20000, 4))
    ASSERT_TRUE(within_ulps(cbrt_positive(V), std::cbrt(V), 4)) << V;
  for (int e = -36; e <= 36; e += 3)
    EXPECT_TRUE(within_ulps(cbrt_positive(std::pow(10.0, e)), std::pow(10.0, e / 3), 4)) << e;
  EXPECT_TRUE(within_ulps(cbrt_positive(8.0), 2.0, 2));
  EXPECT_TRUE(within_ulps(cbrt_positive(0.125), 0.5, 2));
}

}  // namespace
