// Power spectra of an evenly sampled real signal, for pressure_drop: a small FFT
// (iterative radix-2, Bluestein's chirp-z for other lengths, so any N costs N log N).
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace wb::analysis {

// In-place discrete Fourier transform X_k = sum_n x_n exp(-2 pi i k n / N), any N >= 1.
void dft(std::vector<std::complex<double>> &x);

struct Spectrum {
  std::vector<double> frequency;  // Hz, k / (L dt), k = 0 .. L/2
  std::vector<double> psd;        // one-sided power spectral density, signal unit^2 / Hz
  double resolution = 0;          // Hz, 1 / (L dt): L the periodogram or Welch segment length
  size_t segments = 0;            // 1 for the periodogram
};

// One-sided PSD of the de-meaned signal x (sample interval dt):
//   periodogram (segments = 1): rectangular window over the whole record, L = N,
//     P_k = c_k dt/N |X_k|^2, c_k = 2 except at k = 0 and the Nyquist bin (c = 1),
//     so that sum_k P_k / (N dt) is the variance (Parseval);
//   Welch (segments = K > 1): K segments of length L = floor(2N/(K+1)) overlapping by
//     half, each de-meaned and Hann-windowed w_n = sin^2(pi n / L), P_k = c_k dt |X_k|^2 /
//     sum w_n^2, averaged over the segments (less variance, coarser resolution 1/(L dt)).
Spectrum power_spectrum(const std::vector<double> &x, double dt, size_t segments);

}  // namespace wb::analysis
