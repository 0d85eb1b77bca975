// FFT and power spectra (see spectrum.hpp).
#include "spectrum.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <cmath>
#include <numbers>

namespace wb::analysis {
namespace {

using cplx = std::complex<double>;

bool power_of_two(size_t n) { return n > 0 && (n & (n - 1)) == 0; }

// Iterative radix-2 Cooley-Tukey; `inverse` uses exp(+2 pi i k n / N) and no 1/N.
void fft_radix2(std::vector<cplx> &a, bool inverse) {
  const size_t n = a.size();
  for (size_t i = 1, j = 0; i < n; ++i) {  // bit-reversal permutation
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    const double ang = 2 * std::numbers::pi / static_cast<double>(len) * (inverse ? 1 : -1);
    const cplx wlen(std::cos(ang), std::sin(ang));
    for (size_t i = 0; i < n; i += len) {
      cplx w(1);
      for (size_t k = 0; k < len / 2; ++k) {
        const cplx u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wlen;
      }
    }
  }
}

}  // namespace

void dft(std::vector<cplx> &x) {
  const size_t n = x.size();
  if (n <= 1) return;
  if (power_of_two(n)) return fft_radix2(x, false);
  // Bluestein: k n = (k^2 + n^2 - (k - n)^2)/2 turns the DFT into a convolution with the
  // chirp exp(i pi m^2 / N), done by radix-2 FFTs of length M >= 2N - 1.
  size_t m = 1;
  while (m < 2 * n - 1) m <<= 1;
  std::vector<cplx> chirp(n), a(m), b(m);
  for (size_t k = 0; k < n; ++k) {
    // k^2 mod 2N keeps the angle small and exact for large k
    const size_t k2 = (k * k) % (2 * n);
    const double ang = std::numbers::pi * static_cast<double>(k2) / static_cast<double>(n);
    chirp[k] = cplx(std::cos(ang), -std::sin(ang));  // exp(-i pi k^2 / N)
  }
  for (size_t k = 0; k < n; ++k) a[k] = x[k] * chirp[k];
  b[0] = std::conj(chirp[0]);
  for (size_t k = 1; k < n; ++k) b[k] = b[m - k] = std::conj(chirp[k]);
  fft_radix2(a, false);
  fft_radix2(b, false);
  for (size_t k = 0; k < m; ++k) a[k] *= b[k];
  fft_radix2(a, true);
  for (size_t k = 0; k < n; ++k) x[k] = a[k] * chirp[k] / static_cast<double>(m);
}

Spectrum power_spectrum(const std::vector<double> &x, double dt, size_t segments) {
  const size_t n = x.size();
  if (segments < 1) segments = 1;
  const size_t len = segments == 1 ? n : (2 * n) / (segments + 1);
  if (len < 2)
    throw wb::sdk::Failure("power spectrum: " + std::to_string(n) + " samples are too few for " +
                           std::to_string(segments) + " segment(s)");
  Spectrum s;
  s.segments = segments;
  s.resolution = 1 / (static_cast<double>(len) * dt);
  const size_t bins = len / 2 + 1;
  s.psd.assign(bins, 0.0);
  for (size_t k = 0; k < bins; ++k) s.frequency.push_back(static_cast<double>(k) * s.resolution);
  const size_t step = segments == 1 ? 0 : len / 2;
  for (size_t seg = 0; seg < segments; ++seg) {
    const size_t first = seg * step;
    double mean = 0;
    for (size_t i = 0; i < len; ++i) mean += x[first + i];
    mean /= static_cast<double>(len);
    std::vector<cplx> a(len);
    double wsum2 = 0;
    for (size_t i = 0; i < len; ++i) {
      double w = 1;
      if (segments > 1) {
        const double sn = std::sin(std::numbers::pi * static_cast<double>(i) / static_cast<double>(len));
        w = sn * sn;
      }
      wsum2 += w * w;
      a[i] = (x[first + i] - mean) * w;
    }
    dft(a);
    for (size_t k = 0; k < bins; ++k) {
      const bool edge = k == 0 || (len % 2 == 0 && k == len / 2);
      s.psd[k] += (edge ? 1.0 : 2.0) * dt * std::norm(a[k]) / wsum2;
    }
  }
  for (double &p : s.psd) p /= static_cast<double>(segments);
  return s;
}

}  // namespace wb::analysis
