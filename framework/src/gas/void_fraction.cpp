// The coupling kernel: how a particle's volume (and force) is spread over the gas cells,
// and how cell values are read at the particle with the same weights (coupling.hpp).
#include <wetbed/coupling.hpp>
#include <wetbed/errors.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <omp.h>

namespace wetbed::coupling {

namespace {
// Volume fraction of a sphere below the plane at t radii from its centre.
inline double sphere_below(double t) {
  t = std::clamp(t, -1.0, 1.0);
  return (2.0 + 3.0 * t - t * t * t) * 0.25;
}
// Normal distribution function.
inline double normal_below(double t) { return 0.5 * std::erfc(-t * std::numbers::sqrt2 * 0.5); }
// A Gaussian weight spans this many widths on either side.
constexpr double kGaussReach = 4.0;
// Diffusion smoothing: sum over axes of D dt / dx^2 per explicit step (<= 0.5 keeps the
// operator positive; 0.25 keeps it smooth).
constexpr double kDiffusionNumber = 0.25;
// Below this many particles the kernel's loops stay on one thread (as the pair pass).
constexpr std::size_t kParallelMinParticles = 8192;
}  // namespace

Grid Grid::of(const gas::GasSettings &g) {
  Grid r;
  r.n = g.cells;
  r.lo = g.lo;
  for (std::size_t k = 0; k < 3; ++k) r.dx[k] = (g.hi[k] - g.lo[k]) / g.cells[k];
  return r;
}

Kernel::Kernel(const Grid &g, FluidScene::VoidScheme scheme, FluidScene::Smoothing smoothing,
               double width)
    : g_(g), scheme_(scheme), smoothing_(smoothing), width_(width) {
  if (scheme_ == FluidScene::VoidScheme::smoothed && smoothing_ == FluidScene::Smoothing::diffusion) {
    // variance width^2 per axis = 2 D t: sum of D t / dx^2 over axes, split into steps
    double total = 0;
    std::array<double, 3> tau{};
    for (std::size_t k = 0; k < 3; ++k) {
      tau[k] = g_.n[k] > 1 ? 0.5 * width_ * width_ / (g_.dx[k] * g_.dx[k]) : 0.0;
      total += tau[k];
    }
    steps_ = std::max(1, static_cast<int>(std::ceil(total / kDiffusionNumber)));
    for (std::size_t k = 0; k < 3; ++k) alpha_[k] = tau[k] / steps_;
    tmp_.resize(g_.cells());
  }
}

// The cells along one axis a particle at x (radius r) reaches, and its weight in each.
void Kernel::axis_weights(int axis, double x, double r, AxisWeights &out) const {
  const auto a = static_cast<std::size_t>(axis);
  const int n = g_.n[a];
  const double lo = g_.lo[a], dx = g_.dx[a];
  // floor, then clamped to the grid: truncation gives the same cell once clamped at 0
  auto cell_of = [&](double y) {
    const double c = (y - lo) / dx;
    return c < 1.0 ? 0 : (c >= n - 1 ? n - 1 : static_cast<int>(c));
  };
  if (scheme_ == FluidScene::VoidScheme::pcm) {
    out.resize(1);
    out.idx[0] = cell_of(x);
    out.w[0] = 1.0;
    return;
  }
  const bool gauss = scheme_ == FluidScene::VoidScheme::smoothed && smoothing_ == FluidScene::Smoothing::gaussian;
  const double reach = gauss ? kGaussReach * width_ : r;
  const int i0 = cell_of(x - reach), i1 = cell_of(x + reach);
  if (i0 == i1) {  // inside one cell along this axis (most particles): v / v = 1 exactly
    out.resize(1);
    out.idx[0] = i0;
    out.w[0] = 1.0;
    return;
  }
  out.resize(i1 - i0 + 1);
  int m = 0;
  double sum = 0;
  for (int i = i0; i <= i1; ++i) {
    // the first and last cells extend to infinity: nothing leaves the grid
    const double a0 = i == 0 ? -HUGE_VAL : lo + i * dx;
    const double a1 = i == n - 1 ? HUGE_VAL : lo + (i + 1) * dx;
    double v;
    if (gauss)
      v = normal_below((a1 - x) / width_) - normal_below((a0 - x) / width_);
    else
      v = sphere_below((a1 - x) / r) - sphere_below((a0 - x) / r);
    if (v <= 0) continue;
    out.idx[m] = i;
    out.w[m] = v;
    ++m;
    sum += v;
  }
  out.n = m;
  for (int k = 0; k < m; ++k) out.w[k] /= sum;  // exactly 1 per axis (the truncated Gaussian tail)
}

void Kernel::AxisWeights::resize(int m) {
  n = m;
  if (m <= kInline) {
    idx = idx_inline.data();
    w = w_inline.data();
    return;
  }
  idx_wide.resize(static_cast<std::size_t>(m));
  w_wide.resize(static_cast<std::size_t>(m));
  idx = idx_wide.data();
  w = w_wide.data();
}

// The weights of particles [b, e) appended to cell/w, the end of each particle's entries
// (counted from the first of the range) in end[a].
void Kernel::build_range(const ParticleStore &p, std::size_t b, std::size_t e, std::vector<std::uint32_t> &cell,
                         std::vector<double> &w, std::uint32_t *end) const {
  std::array<AxisWeights, 3> ax;
  const auto nx = static_cast<std::uint32_t>(g_.n[0]), ny = static_cast<std::uint32_t>(g_.n[1]);
  cell.clear();
  w.clear();
  for (std::size_t a = b; a < e; ++a) {
    axis_weights(0, p.x[a], p.radius[a], ax[0]);
    axis_weights(1, p.y[a], p.radius[a], ax[1]);
    axis_weights(2, p.z[a], p.radius[a], ax[2]);
    for (int kz = 0; kz < ax[2].n; ++kz)
      for (int ky = 0; ky < ax[1].n; ++ky) {
        const double wyz = ax[2].w[kz] * ax[1].w[ky];
        const std::uint32_t base = nx * (static_cast<std::uint32_t>(ax[1].idx[ky]) + ny * static_cast<std::uint32_t>(ax[2].idx[kz]));
        for (int kx = 0; kx < ax[0].n; ++kx) {
          cell.push_back(base + static_cast<std::uint32_t>(ax[0].idx[kx]));
          w.push_back(wyz * ax[0].w[kx]);
        }
      }
    end[a - b] = static_cast<std::uint32_t>(cell.size());
  }
}

// Per thread a contiguous range of particles into its own buffers, then copied in range
// order: the same entries in the same order as one thread (thread-count independent).
void Kernel::build(const ParticleStore &p) {
  const std::size_t n = p.size();
  start_.resize(n + 1);
  start_[0] = 0;
  const int nt = n >= kParallelMinParticles ? std::max(1, omp_get_max_threads()) : 1;
  if (part_cell_.size() < static_cast<std::size_t>(nt)) {
    part_cell_.resize(static_cast<std::size_t>(nt));
    part_w_.resize(static_cast<std::size_t>(nt));
  }
  std::vector<std::size_t> offset(static_cast<std::size_t>(nt) + 1, 0);
#pragma omp parallel num_threads(nt)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto T = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t b = n * t / T, e = n * (t + 1) / T;
    build_range(p, b, e, part_cell_[t], part_w_[t], start_.data() + b + 1);
    offset[t + 1] = part_cell_[t].size();
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t k = 0; k < T; ++k) offset[k + 1] += offset[k];
      cell_.resize(offset[T]);
      w_.resize(offset[T]);
    }  // implied barrier
    const auto o = static_cast<std::uint32_t>(offset[t]);
    for (std::size_t a = b; a < e; ++a) start_[a + 1] += o;
    std::copy(part_cell_[t].begin(), part_cell_[t].end(), cell_.begin() + static_cast<std::ptrdiff_t>(offset[t]));
    std::copy(part_w_[t].begin(), part_w_[t].end(), w_.begin() + static_cast<std::ptrdiff_t>(offset[t]));
  }
}

std::span<const std::uint32_t> Kernel::cells_of(std::size_t a) const {
  return {cell_.data() + start_[a], start_[a + 1] - start_[a]};
}
std::span<const double> Kernel::weights_of(std::size_t a) const {
  return {w_.data() + start_[a], start_[a + 1] - start_[a]};
}

void Kernel::distribute(std::span<const double> q, std::span<double> out) const {
  const std::size_t n = start_.size() - 1;
  for (std::size_t a = 0; a < n; ++a) {
    const double v = q[a];
    for (std::uint32_t e = start_[a]; e < start_[a + 1]; ++e) out[cell_[e]] += w_[e] * v;
  }
  if (steps_ > 0) diffuse(out);
}

void Kernel::interpolate(std::span<const double> field, std::span<double> q) const {
  interpolate_fields({&field, 1}, {&q, 1});
}

// A gather: each particle's values are its own sums, in the same order as one field at a
// time and on any number of threads. One pass over the weights serves every field; the
// threads join only when the pass has the work for it (several fields of many particles).
void Kernel::interpolate_fields(std::span<const std::span<const double>> fields,
                                std::span<const std::span<double>> out) const {
  constexpr std::size_t kMaxFields = 8;
  const std::size_t m = fields.size();
  if (m == 0) return;
  if (m > kMaxFields || out.size() != m) throw std::logic_error("Kernel::interpolate_fields: 1 to 8 fields, one output each");
  std::array<const double *, kMaxFields> f{};
  std::array<double *, kMaxFields> q{};
  std::vector<std::vector<double>> copies;
  for (std::size_t k = 0; k < m; ++k) {
    f[k] = fields[k].data();
    q[k] = out[k].data();
    if (steps_ > 0) {  // the transpose of distribute: diffuse first (the operator is symmetric)
      copies.emplace_back(fields[k].begin(), fields[k].end());
      diffuse(copies.back());
      f[k] = copies.back().data();
    }
  }
  const auto n = static_cast<std::ptrdiff_t>(start_.size() - 1);
  const std::uint32_t *st = start_.data(), *cl = cell_.data();
  const double *wt = w_.data();
  const bool parallel = m >= 3 && n >= static_cast<std::ptrdiff_t>(kParallelMinParticles);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::ptrdiff_t a = 0; a < n; ++a) {
    std::array<double, kMaxFields> s{};
    for (std::uint32_t e = st[a]; e < st[a + 1]; ++e) {
      const double w = wt[e];
      const std::uint32_t c = cl[e];
      for (std::size_t k = 0; k < m; ++k) s[k] += w * f[k][c];
    }
    for (std::size_t k = 0; k < m; ++k) q[k][a] = s[k];
  }
}

// Explicit diffusion steps f += sum_axes alpha (f_+ - f) + alpha (f_- - f), a missing
// neighbour (boundary) contributing nothing: symmetric, and the sum is kept exactly.
void Kernel::diffuse(std::span<double> f) const {
  const int nx = g_.n[0], ny = g_.n[1], nz = g_.n[2];
  const std::size_t sx = 1, sy = static_cast<std::size_t>(nx), sz = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  for (int s = 0; s < steps_; ++s) {
    std::copy(f.begin(), f.end(), tmp_.begin());
    const double *t = tmp_.data();
    for (int iz = 0; iz < nz; ++iz)
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          const std::size_t c = static_cast<std::size_t>(ix) + sy * static_cast<std::size_t>(iy) + sz * static_cast<std::size_t>(iz);
          double d = 0;
          if (ix > 0) d += alpha_[0] * (t[c - sx] - t[c]);
          if (ix < nx - 1) d += alpha_[0] * (t[c + sx] - t[c]);
          if (iy > 0) d += alpha_[1] * (t[c - sy] - t[c]);
          if (iy < ny - 1) d += alpha_[1] * (t[c + sy] - t[c]);
          if (iz > 0) d += alpha_[2] * (t[c - sz] - t[c]);
          if (iz < nz - 1) d += alpha_[2] * (t[c + sz] - t[c]);
          f[c] = t[c] + d;
        }
  }
}

}  // namespace wetbed::coupling
