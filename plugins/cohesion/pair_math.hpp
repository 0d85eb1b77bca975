// Branch-free elementary functions for the bridge loop (bridge_pair.hpp). The libm calls
// they replace (expm1 twice and log once per bridge and step: two thirds of the
// lubrication's cost) are opaque to the vectoriser; these are plain arithmetic and bit
// operations, so the loop over a batch's bridges vectorises, and they are accurate to a
// few ulp over the ranges the lubrication update uses (tests/unit/test_cohesion_math.cpp
// checks them against libm).
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <numbers>

// The bridge loop's helpers must be inlined into both clones of the loop (a call would
// leave the loop scalar).
#define WB_BRIDGE_INLINE [[gnu::always_inline]] inline

namespace wb::cohesion {

// expm1(y) for -40/256 <= y <= 0 by its Taylor series to y^11 (truncation below 3e-18
// relative), in Estrin's scheme (a short dependency chain).
inline constexpr double kExpm1SeriesRange = 40.0 / 256.0;
WB_BRIDGE_INLINE double expm1_series(double y) {
  constexpr double c2 = 1.0 / 2, c3 = 1.0 / 6, c4 = 1.0 / 24, c5 = 1.0 / 120, c6 = 1.0 / 720, c7 = 1.0 / 5040,
                   c8 = 1.0 / 40320, c9 = 1.0 / 362880, c10 = 1.0 / 3628800, c11 = 1.0 / 39916800;
  const double y2 = y * y, y4 = y2 * y2, y8 = y4 * y4;
  return y * ((1.0 + c2 * y) + y2 * (c3 + c4 * y) + y4 * ((c5 + c6 * y) + y2 * (c7 + c8 * y)) +
              y8 * ((c9 + c10 * y) + y2 * c11));
}

// 1 - exp(-x) for x >= 0, without the cancellation of 1 - exp(-x) at small x.
// y = x / 2^8, expm1(-y) by expm1_series (|y| <= 40/256), then eight doublings
// expm1(2t) = expm1(t) (expm1(t) + 2), which are well conditioned for t < 0 (relative
// error multiplied by 2(1 + e)/(2 + e) <= 1 each).
// x is capped at 40 (1 - e^-40 = 1 in double); a NaN stays NaN.
WB_BRIDGE_INLINE double one_minus_exp_neg(double x) {
  double e = expm1_series(-std::min(x, 40.0) * (1.0 / 256.0));
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  e = e * (e + 2.0);
  return -e;
}

// 1 - exp(-x) for 0 <= x <= kExpm1SeriesRange only: the series at x itself, no doublings
// (the usual lubrication update, x = c dt / m_cap well below 1, without the eight
// doublings). Same truncation bound; the two differ in the last bits.
WB_BRIDGE_INLINE double one_minus_exp_neg_small(double x) { return -expm1_series(-x); }

// ln(y) for finite y > 0 (the lubrication bracket's ln(R/S) >= ln(1e-300)). y = 2^e m with
// m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(f) = 2 (f + f^3/3 + ... + f^23/23),
// f = (m - 1)/(m + 1), |f| <= 0.172 (truncation below 1e-18); ln 2 in two parts so e ln 2
// is exact to the last bit. +inf gives ln(DBL_MAX) ~ 709.8 (finite); NaN is not detected
// here (the callers' other terms carry it).
WB_BRIDGE_INLINE double log_positive(double y) {
  const auto bits = std::bit_cast<std::uint64_t>(y);
  double m = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
  // the biased exponent as a double, without an integer-to-double conversion
  double e = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ull) - (4503599627370496.0 + 1023.0);
  const bool high = m > std::numbers::sqrt2;
  m = high ? 0.5 * m : m;
  e = high ? e + 1.0 : e;
  const double f = (m - 1.0) / (m + 1.0), f2 = f * f;
  const double f4 = f2 * f2, f8 = f4 * f4;
  constexpr double a3 = 1.0 / 3, a5 = 1.0 / 5, a7 = 1.0 / 7, a9 = 1.0 / 9, a11 = 1.0 / 11, a13 = 1.0 / 13,
                   a15 = 1.0 / 15, a17 = 1.0 / 17, a19 = 1.0 / 19, a21 = 1.0 / 21, a23 = 1.0 / 23;
  const double p = ((1.0 + a3 * f2) + f4 * (a5 + a7 * f2)) + f8 * ((a9 + a11 * f2) + f4 * (a13 + a15 * f2)) +
                   f8 * f8 * ((a17 + a19 * f2) + f4 * (a21 + a23 * f2));
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 32 significant bits: e ln2_hi exact
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  return e * ln2_hi + (e * ln2_lo + 2.0 * f * p);
}

// V^(1/3) for 1e-37 <= V <= 1e37 (a bridge volume in m^3; the seed is taken in single
// precision). The seed: the float bits of V divided by 3 plus Kahan's constant, within
// 4 % of the root (32-bit integer arithmetic: it vectorises, a 64-bit division would
// not); then two Halley steps y <- y (y^3 + 2V)/(2 y^3 + V) (cubic convergence:
// 4e-2 -> 1e-5 -> 1e-15) and a Newton step y <- y - (y^3 - V)/(3 y^2), which lands
// within an ulp or two of cbrt(V).
WB_BRIDGE_INLINE double cbrt_positive(double V) {
  constexpr std::uint32_t kKahan = 709921077u;  // (127 - 127/3) 2^23, tuned
  const std::uint32_t seed = std::bit_cast<std::uint32_t>(static_cast<float>(V)) / 3 + kKahan;
  double y = static_cast<double>(std::bit_cast<float>(seed));
  double t = y * y * y;
  y = y * (t + 2.0 * V) / (2.0 * t + V);
  t = y * y * y;
  y = y * (t + 2.0 * V) / (2.0 * t + V);
  return y - (y * y * y - V) / (3.0 * y * y);
}

}  // namespace wb::cohesion
