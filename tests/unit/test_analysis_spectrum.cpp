// The FFT of the pressure_drop diagnostic (plugins/analysis/spectrum.cpp, compiled into
// this test): radix-2 and Bluestein lengths against the direct O(N^2) sum, and the
// periodogram's Parseval identity.
#include "../../plugins/analysis/spectrum.cpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace {

using cplx = std::complex<double>;

std::vector<cplx> direct_dft(const std::vector<cplx> &x) {
  const size_t n = x.size();
  std::vector<cplx> out(n);
  for (size_t k = 0; k < n; ++k)
    for (size_t j = 0; j < n; ++j) {
      const double ang = -2 * std::numbers::pi * static_cast<double>((k * j) % n) / static_cast<double>(n);
      out[k] += x[j] * cplx(std::cos(ang), std::sin(ang));
    }
  return out;
}

TEST(AnalysisSpectrum, FftEqualsTheDirectSumForEveryLength) {
  for (size_t n : {1u, 2u, 3u, 5u, 7u, 8u, 12u, 31u, 64u, 100u, 127u, 800u, 1024u}) {
    std::vector<cplx> x(n);
    for (size_t j = 0; j < n; ++j)
      x[j] = cplx(std::sin(0.37 * static_cast<double>(j * j)) + 0.1 * static_cast<double>(j % 5),
                  std::cos(1.3 * static_cast<double>(j)));
    const std::vector<cplx> want = direct_dft(x);
    std::vector<cplx> got = x;
    wb::analysis::dft(got);
    double scale = 0;
    for (const cplx &w : want) scale = std::max(scale, std::abs(w));
    for (size_t k = 0; k < n; ++k)
      ASSERT_LT(std::abs(got[k] - want[k]), 1e-10 * std::max(scale, 1.0)) << "N = " << n << " k = " << k;
  }
}

TEST(AnalysisSpectrum, PeriodogramSumsToTheVariance) {
  for (size_t n : {64u, 99u, 800u}) {
    std::vector<double> x(n);
    for (size_t j = 0; j < n; ++j)
      x[j] = 3 + std::sin(0.9 * static_cast<double>(j)) + 0.5 * std::cos(0.05 * static_cast<double>(j * j));
    double mean = 0, var = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(n);
    for (double v : x) var += (v - mean) * (v - mean);
    var /= static_cast<double>(n);
    const double dt = 0.01;
    const auto s = wb::analysis::power_spectrum(x, dt, 1);
    EXPECT_DOUBLE_EQ(s.resolution, 1 / (static_cast<double>(n) * dt));
    double sum = 0;
    for (double p : s.psd) sum += p * s.resolution;
    EXPECT_NEAR(sum, var, 1e-12 * var) << "N = " << n;
    EXPECT_NEAR(s.psd[0], 0.0, 1e-20) << "de-meaned: no power at f = 0";
  }
}

}  // namespace
