// The coupling kernel: how a particle's volume (and force) is spread over the gas cells,
// and how cell values are read at the particle with the same weights (coupling.hpp).
#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/errors.hpp>

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>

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
}  // namespace

Grid Grid::of(const gas::GasSettings &g) {
  Grid r;
  r.n = g.cells;
  r.lo = g.lo;
  for (std::size_t k = 0; k < 3; ++k) r.dx[k] = (g.hi[k] - g.lo[k]) / g.cells[k];
  return r;
}

Kernel::Kernel(const Grid &g, FluidScene::VoidScheme scheme, FluidScene::Smoothing smoothing, double width)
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

namespace {
// One axis of the grid, copied for the build loop.
struct AxisGrid {
  int n;
  double lo, dx;
  double inv_dx = 1.0 / dx;  // a product per lookup, not a division (the build's hot path)
  // floor, then clamped to the grid: truncation gives the same cell once clamped at 0
  int cell(double y) const {
    const double c = (y - lo) * inv_dx;
    return c < 1.0 ? 0 : (c >= n - 1 ? n - 1 : static_cast<int>(c));
  }
};

// One axis's cells and weights: inline storage for the usual few cells (a wide Gaussian
// or a particle larger than the cells may need more), so that the build allocates nothing.
struct AxisWeights {
  static constexpr int kInline = 8;
  int n = 0;
  int *idx = nullptr;
  double *w = nullptr;
  std::array<int, kInline> idx_inline{};
  std::array<double, kInline> w_inline{};
  std::vector<int> idx_wide;
  std::vector<double> w_wide;
  void resize(int m) {
    n = m;
    if (m <= kInline) [[likely]] {
      idx = idx_inline.data();
      w = w_inline.data();
      return;
    }
    idx_wide.resize(static_cast<std::size_t>(m));
    w_wide.resize(static_cast<std::size_t>(m));
    idx = idx_wide.data();
    w = w_wide.data();
  }
  void one(int i) {  // the whole particle in cell i along this axis: v / v = 1 exactly
    n = 1;
    idx = idx_inline.data();
    w = w_inline.data();
    idx[0] = i;
    w[0] = 1.0;
  }
};

// How a scheme weighs the cells along one axis (smoothed + diffusion builds the divided
// weights and diffuses afterwards).
enum class AxisRule { pcm, sphere, gauss };

// The cells along one axis a particle at x (radius r, inv_r = 1 / r) reaches, and its
// weight in each. Inlined into the build loop (a call per axis and particle was a fifth of
// the build: BM_kernel/build 354 -> 293 us on one thread).
template <AxisRule R>
[[gnu::always_inline]] inline void axis_weights(const AxisGrid &ag, double x, double r, double inv_r,
                                                double width, AxisWeights &out) {
  if constexpr (R == AxisRule::pcm) {
    out.one(ag.cell(x));
    return;
  }
  const double reach = R == AxisRule::gauss ? kGaussReach * width : r;
  const int i0 = ag.cell(x - reach), i1 = ag.cell(x + reach);
  if (i0 == i1) {  // inside one cell along this axis (most particles)
    out.one(i0);
    return;
  }
  out.resize(i1 - i0 + 1);
  // the share below the plane at a; the first and last cells extend to infinity (nothing
  // leaves the grid)
  auto below = [&](double a) {
    if constexpr (R == AxisRule::gauss)
      return normal_below((a - x) / width);
    else
      return sphere_below((a - x) * inv_r);
  };
  int m = 0;
  double sum = 0;
  // a cell's upper plane is the next one's lower plane (the same expression): once each
  double lower = below(i0 == 0 ? -HUGE_VAL : ag.lo + i0 * ag.dx);
  for (int i = i0; i <= i1; ++i) {
    const double upper = below(i == ag.n - 1 ? HUGE_VAL : ag.lo + (i + 1) * ag.dx);
    const double v = upper - lower;
    lower = upper;
    if (v <= 0) continue;
    out.idx[m] = i;
    out.w[m] = v;
    ++m;
    sum += v;
  }
  out.n = m;
  const double inv_sum = 1.0 / sum;  // 1 per axis (the truncated Gaussian tail, round-off)
  for (int k = 0; k < m; ++k) out.w[k] *= inv_sum;
}

// The weights of particles [b, e) into buf (entries [0, buf.used)), the end of each
// particle's entries (counted from the first of the range) in end[a - b]. Per particle
// the 3D weights are the products of the axes', z slowest and x fastest.
template <AxisRule R>
void build_range(const Grid &g, double width, const ParticleStore &p, std::size_t b, std::size_t e,
                 Kernel::BuildBuffer &buf, std::uint32_t *end) {
  const AxisGrid gx{g.n[0], g.lo[0], g.dx[0]}, gy{g.n[1], g.lo[1], g.dx[1]}, gz{g.n[2], g.lo[2], g.dx[2]};
  const auto nx = static_cast<std::uint32_t>(g.n[0]), ny = static_cast<std::uint32_t>(g.n[1]);
  const double *px = p.x.data(), *py = p.y.data(), *pz = p.z.data(), *pr = p.radius.data();
  AxisWeights ax, ay, az;
  std::size_t used = 0;
  for (std::size_t a = b; a < e; ++a) {
    const double r = pr[a], inv_r = 1.0 / r;
    axis_weights<R>(gx, px[a], r, inv_r, width, ax);
    axis_weights<R>(gy, py[a], r, inv_r, width, ay);
    axis_weights<R>(gz, pz[a], r, inv_r, width, az);
    const std::size_t m =
        static_cast<std::size_t>(ax.n) * static_cast<std::size_t>(ay.n) * static_cast<std::size_t>(az.n);
    if (used + m > buf.cell.size()) [[unlikely]] {
      const std::size_t grow = std::max(2 * buf.cell.size(), used + m + 1024);
      buf.cell.resize(grow);
      buf.w.resize(grow);
    }
    std::uint32_t *cell = buf.cell.data() + used;
    double *w = buf.w.data() + used;
    if (m == 1) {  // one cell (most particles): the loops below, unrolled
      *cell = nx * (static_cast<std::uint32_t>(ay.idx[0]) + ny * static_cast<std::uint32_t>(az.idx[0])) +
              static_cast<std::uint32_t>(ax.idx[0]);
      *w = az.w[0] * ay.w[0] * ax.w[0];
    } else {
      std::size_t k = 0;
      for (int kz = 0; kz < az.n; ++kz)
        for (int ky = 0; ky < ay.n; ++ky) {
          const double wyz = az.w[kz] * ay.w[ky];
          const std::uint32_t base =
              nx * (static_cast<std::uint32_t>(ay.idx[ky]) + ny * static_cast<std::uint32_t>(az.idx[kz]));
          for (int kx = 0; kx < ax.n; ++kx, ++k) {
            cell[k] = base + static_cast<std::uint32_t>(ax.idx[kx]);
            w[k] = wyz * ax.w[kx];
          }
        }
    }
    used += m;
    end[a - b] = static_cast<std::uint32_t>(used);
  }
  buf.used = used;
}
}  // namespace

// Per thread a contiguous range of particles into its own buffers, then copied in range
// order: the same entries in the same order as one thread (thread-count independent).
void Kernel::build(const ParticleStore &p) {
  const std::size_t n = p.size();
  start_.resize(n + 1);
  start_[0] = 0;
  const int nt = n >= kParallelMinParticles ? std::max(1, omp_get_max_threads()) : 1;
  if (part_.size() < static_cast<std::size_t>(nt)) part_.resize(static_cast<std::size_t>(nt));
  part_offset_.assign(static_cast<std::size_t>(nt) + 1, 0);
  const bool gauss =
      scheme_ == FluidScene::VoidScheme::smoothed && smoothing_ == FluidScene::Smoothing::gaussian;
  const AxisRule rule = scheme_ == FluidScene::VoidScheme::pcm ? AxisRule::pcm
                        : gauss                                ? AxisRule::gauss
                                                               : AxisRule::sphere;
#pragma omp parallel num_threads(nt)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto T = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t b = n * t / T, e = n * (t + 1) / T;
    BuildBuffer &buf = part_[t];
    std::uint32_t *end = start_.data() + b + 1;
    switch (rule) {
      case AxisRule::pcm:
        build_range<AxisRule::pcm>(g_, width_, p, b, e, buf, end);
        break;
      case AxisRule::sphere:
        build_range<AxisRule::sphere>(g_, width_, p, b, e, buf, end);
        break;
      case AxisRule::gauss:
        build_range<AxisRule::gauss>(g_, width_, p, b, e, buf, end);
        break;
    }
    part_offset_[t + 1] = buf.used;
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t k = 0; k < T; ++k) part_offset_[k + 1] += part_offset_[k];
      cell_.resize(part_offset_[T]);
      w_.resize(part_offset_[T]);
    }  // implied barrier
    const std::size_t o = part_offset_[t];
    if (o > 0)
      for (std::size_t a = b; a < e; ++a) start_[a + 1] += static_cast<std::uint32_t>(o);
    const auto used = static_cast<std::ptrdiff_t>(buf.used);
    std::copy(buf.cell.begin(), buf.cell.begin() + used, cell_.begin() + static_cast<std::ptrdiff_t>(o));
    std::copy(buf.w.begin(), buf.w.begin() + used, w_.begin() + static_cast<std::ptrdiff_t>(o));
  }
}

std::span<const std::uint32_t> Kernel::cells_of(std::size_t a) const {
  return {cell_.data() + start_[a], start_[a + 1] - start_[a]};
}
std::span<const double> Kernel::weights_of(std::size_t a) const {
  return {w_.data() + start_[a], start_[a + 1] - start_[a]};
}

namespace {
constexpr std::size_t kMaxFields = 8;

// The scatter of M fields (M known at compile time: the sums stay in registers).
template <std::size_t M>
void scatter(std::size_t n, const std::uint32_t *st, const std::uint32_t *cl, const double *wt,
             const std::array<const double *, kMaxFields> &v, const std::array<double *, kMaxFields> &f) {
  for (std::size_t a = 0; a < n; ++a) {
    std::array<double, M> qa;
    for (std::size_t k = 0; k < M; ++k) qa[k] = v[k][a];
    for (std::uint32_t e = st[a]; e < st[a + 1]; ++e) {
      const double w = wt[e];
      const std::uint32_t c = cl[e];
      for (std::size_t k = 0; k < M; ++k) f[k][c] += w * qa[k];
    }
  }
}

// The scatter of M fields in kScatterChunks fixed chunks of particles, each into its own
// zeroed slice of `sums` (chunk c, field k at (c M + k) nc), the chunks in parallel, then
// added into f in chunk order, cells in parallel: the same sums on any thread count.
constexpr std::size_t kScatterChunks = Kernel::kScatterChunks;
template <std::size_t M>
void scatter_chunked(std::size_t n, std::size_t nc, const std::uint32_t *st, const std::uint32_t *cl,
                     const double *wt, const std::array<const double *, kMaxFields> &v,
                     const std::array<double *, kMaxFields> &f, std::vector<double> &sums) {
  sums.resize(kScatterChunks * M * nc);
  double *S = sums.data();
#pragma omp parallel for schedule(static)
  for (int c = 0; c < static_cast<int>(kScatterChunks); ++c) {
    const auto uc = static_cast<std::size_t>(c);
    double *s = S + uc * M * nc;
    std::fill_n(s, M * nc, 0.0);
    const std::size_t b = n * uc / kScatterChunks, e = n * (uc + 1) / kScatterChunks;
    for (std::size_t a = b; a < e; ++a) {
      std::array<double, M> qa;
      for (std::size_t k = 0; k < M; ++k) qa[k] = v[k][a];
      for (std::uint32_t i = st[a]; i < st[a + 1]; ++i) {
        const double w = wt[i];
        const std::size_t cell = cl[i];
        for (std::size_t k = 0; k < M; ++k) s[k * nc + cell] += w * qa[k];
      }
    }
  }
  const auto ncs = static_cast<std::ptrdiff_t>(nc);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ci = 0; ci < ncs; ++ci) {
    const auto cell = static_cast<std::size_t>(ci);
    for (std::size_t k = 0; k < M; ++k) {
      double t = S[k * nc + cell];
      for (std::size_t c = 1; c < kScatterChunks; ++c) t += S[(c * M + k) * nc + cell];
      f[k][cell] += t;
    }
  }
}

// The gather of M fields, particles [0, n) split over the threads when `parallel`.
template <std::size_t M>
void gather(std::ptrdiff_t n, const std::uint32_t *st, const std::uint32_t *cl, const double *wt,
            const std::array<const double *, kMaxFields> &f, const std::array<double *, kMaxFields> &q,
            bool parallel) {
#pragma omp parallel for schedule(static) if (parallel)
  for (std::ptrdiff_t a = 0; a < n; ++a) {
    std::array<double, M> s{};
    for (std::uint32_t e = st[a]; e < st[a + 1]; ++e) {
      const double w = wt[e];
      const std::uint32_t c = cl[e];
      for (std::size_t k = 0; k < M; ++k) s[k] += w * f[k][c];
    }
    for (std::size_t k = 0; k < M; ++k) q[k][a] = s[k];
  }
}

// Calls f(std::integral_constant<std::size_t, m>{}) for m in 1..kMaxFields.
template <class F>
void with_count(std::size_t m, F &&f) {
  switch (m) {
    case 1:
      f(std::integral_constant<std::size_t, 1>{});
      break;
    case 2:
      f(std::integral_constant<std::size_t, 2>{});
      break;
    case 3:
      f(std::integral_constant<std::size_t, 3>{});
      break;
    case 4:
      f(std::integral_constant<std::size_t, 4>{});
      break;
    case 5:
      f(std::integral_constant<std::size_t, 5>{});
      break;
    case 6:
      f(std::integral_constant<std::size_t, 6>{});
      break;
    case 7:
      f(std::integral_constant<std::size_t, 7>{});
      break;
    default:
      f(std::integral_constant<std::size_t, 8>{});
      break;
  }
}
}  // namespace

void Kernel::distribute(std::span<const double> q, std::span<double> out) const {
  distribute_fields({&q, 1}, {&out, 1});
}

// A scatter: each cell receives its terms in particle order, entry order, as one field at
// a time would give them; with many particles (and no more chunk sums than weights) in
// fixed particle chunks summed in order, the chunks on several threads (scatter_chunked:
// a serial scatter of the Tang bed's 12,000 particles took 70 us per field and gas step).
void Kernel::distribute_fields(std::span<const std::span<const double>> q,
                               std::span<const std::span<double>> out) const {
  const std::size_t m = q.size();
  if (m == 0) return;
  if (m > kMaxFields || out.size() != m)
    throw std::logic_error("Kernel::distribute_fields: 1 to 8 fields, one output each");
  std::array<const double *, kMaxFields> v{};
  std::array<double *, kMaxFields> f{};
  for (std::size_t k = 0; k < m; ++k) {
    v[k] = q[k].data();
    f[k] = out[k].data();
  }
  const std::size_t n = start_.size() - 1, nc = g_.cells();
  const bool chunked = n >= kParallelMinParticles && kScatterChunks * nc <= cell_.size();
  with_count(m, [&](auto count) {
    constexpr std::size_t M = decltype(count)::value;
    if (chunked)
      scatter_chunked<M>(n, nc, start_.data(), cell_.data(), w_.data(), v, f, chunk_sums_);
    else
      scatter<M>(n, start_.data(), cell_.data(), w_.data(), v, f);
  });
  if (steps_ > 0)
    for (std::size_t k = 0; k < m; ++k) diffuse(out[k]);
}

void Kernel::interpolate(std::span<const double> field, std::span<double> q) const {
  interpolate_fields({&field, 1}, {&q, 1});
}

// A gather: each particle's values are its own sums, in the same order as one field at a
// time and on any number of threads. One pass over the weights serves every field; the
// threads join when there are many particles (even one field: the void fraction's gather
// of 12,000 particles took 75 us per gas step on one thread, about 40 on two).
void Kernel::interpolate_fields(std::span<const std::span<const double>> fields,
                                std::span<const std::span<double>> out) const {
  const std::size_t m = fields.size();
  if (m == 0) return;
  if (m > kMaxFields || out.size() != m)
    throw std::logic_error("Kernel::interpolate_fields: 1 to 8 fields, one output each");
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
  const bool parallel = n >= static_cast<std::ptrdiff_t>(kParallelMinParticles);
  with_count(m, [&](auto count) {
    gather<decltype(count)::value>(n, start_.data(), cell_.data(), w_.data(), f, q, parallel);
  });
}

// Explicit diffusion steps f += sum_axes alpha (f_+ - f) + alpha (f_- - f), a missing
// neighbour (boundary) contributing nothing: symmetric, and the sum is kept exactly.
void Kernel::diffuse(std::span<double> f) const {
  const int nx = g_.n[0], ny = g_.n[1], nz = g_.n[2];
  const std::size_t sx = 1, sy = static_cast<std::size_t>(nx),
                    sz = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  for (int s = 0; s < steps_; ++s) {
    std::copy(f.begin(), f.end(), tmp_.begin());
    const double *t = tmp_.data();
    for (int iz = 0; iz < nz; ++iz)
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          const std::size_t c = static_cast<std::size_t>(ix) + sy * static_cast<std::size_t>(iy) +
                                sz * static_cast<std::size_t>(iz);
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
