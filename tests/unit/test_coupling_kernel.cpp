// Coupling kernel (void fraction): every scheme conserves the solid volume to round-off,
// reading and spreading are transposes of each other (the property behind the momentum
// balance), the divided weights match a numerical integration of the sphere over the
// cells where one plane cuts it, and the diffusion smoothing has the variance it is asked for.
// The build's weights are those of the formulas, written plainly here, bit for bit and in
// the same order on any thread count; the fused passes equal one pass per field bitwise;
// many particles scatter in the documented fixed chunks, the same on any thread count.
#include <wetbed/kernel/coupling.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include <omp.h>

using namespace wetbed;
using wetbed::coupling::Grid;
using wetbed::coupling::Kernel;

namespace {

using Scheme = FluidScene::VoidScheme;
using Smooth = FluidScene::Smoothing;

Grid grid(int nx, int ny, int nz, double dx) {
  Grid g;
  g.n = {nx, ny, nz};
  g.lo = {0, 0, 0};
  g.dx = {dx, dx, dx};
  return g;
}

// Random particles, some straddling faces, some touching or crossing the grid's faces.
ParticleStore random_particles(const Grid &g, int n, double rmin, double rmax, unsigned seed) {
  std::mt19937_64 rng(seed);
  ParticleStore p;
  for (int k = 0; k < n; ++k) {
    const double r = std::uniform_real_distribution<double>(rmin, rmax)(rng);
    double x[3];
    for (std::size_t d = 0; d < 3; ++d)
      x[d] = std::uniform_real_distribution<double>(-0.5 * r, g.n[d] * g.dx[d] + 0.5 * r)(rng);
    p.add(x[0], x[1], x[2], r, 2500, static_cast<std::uint64_t>(k), 0);
  }
  return p;
}

struct Case {
  Scheme scheme;
  Smooth smooth;
  double width;
  const char *name;
};
const Case kCases[] = {{Scheme::pcm, Smooth::gaussian, 0, "pcm"},
                       {Scheme::divided, Smooth::gaussian, 0, "divided"},
                       {Scheme::smoothed, Smooth::gaussian, 6e-3, "gaussian"},
                       {Scheme::smoothed, Smooth::diffusion, 6e-3, "diffusion"}};

TEST(CouplingKernel, EverySchemeConservesSolidVolume) {
  const Grid g = grid(6, 2, 9, 5e-3);
  const ParticleStore p = random_particles(g, 400, 0.5e-3, 2.5e-3, 7);
  std::vector<double> vol(p.size());
  double total = 0;
  for (std::size_t a = 0; a < p.size(); ++a)
    total += vol[a] = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[a], 3);
  for (const Case &c : kCases) {
    Kernel k(g, c.scheme, c.smooth, c.width);
    k.build(p);
    for (std::size_t a = 0; a < p.size(); ++a) {
      double s = 0;
      for (double w : k.weights_of(a)) {
        EXPECT_GE(w, 0) << c.name;
        s += w;
      }
      EXPECT_NEAR(s, 1.0, 1e-14) << c.name << " particle " << a;
    }
    std::vector<double> solid(g.cells(), 0.0);
    k.distribute(vol, solid);
    double sum = 0;
    for (double v : solid) {
      EXPECT_GE(v, 0) << c.name;
      sum += v;
    }
    EXPECT_NEAR(sum, total, 1e-13 * total) << c.name;
  }
}

// <q, I f> = <f, S q>: interpolation is the transpose of distribution for every scheme.
TEST(CouplingKernel, InterpolationIsTheTransposeOfDistribution) {
  const Grid g = grid(5, 3, 7, 4e-3);
  const ParticleStore p = random_particles(g, 300, 0.8e-3, 1.5e-3, 11);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> q(p.size()), f(g.cells());
  for (double &x : q) x = u(rng);
  for (double &x : f) x = u(rng);
  for (const Case &c : kCases) {
    Kernel k(g, c.scheme, c.smooth, c.width);
    k.build(p);
    std::vector<double> at_p(p.size()), spread(g.cells(), 0.0);
    k.interpolate(f, at_p);
    k.distribute(q, spread);
    double lhs = 0, rhs = 0, scale = 0;
    for (std::size_t a = 0; a < p.size(); ++a) {
      lhs += q[a] * at_p[a];
      scale += std::fabs(q[a] * at_p[a]);
    }
    for (std::size_t cc = 0; cc < g.cells(); ++cc) rhs += f[cc] * spread[cc];
    EXPECT_NEAR(lhs, rhs, 1e-13 * scale) << c.name;
    // a constant field reads back exactly
    std::vector<double> one(g.cells(), 3.25), r(p.size());
    k.interpolate(one, r);
    for (double x : r) EXPECT_NEAR(x, 3.25, 1e-14) << c.name;
  }
}

// Volume of the sphere (centre c, radius R) inside [a0, a1] x R x R by quadrature over
// thin slabs: pi (R^2 - x^2) dx.
double slab_fraction(double c, double R, double a0, double a1) {
  const int n = 4000000;  // the cut slab's step error ~ 1.5/n
  double v = 0;
  for (int k = 0; k < n; ++k) {
    const double x = c - R + (k + 0.5) * 2 * R / n;
    if (x >= a0 && x < a1) v += std::numbers::pi * (R * R - (x - c) * (x - c)) * 2 * R / n;
  }
  return v / (4.0 / 3.0 * std::numbers::pi * R * R * R);
}

TEST(CouplingKernel, DividedWeightsAreTheSphereVolumeInEachCell) {
  const double dx = 4e-3, R = 1.5e-3;
  const Grid g = grid(4, 4, 4, dx);
  for (double off : {-1.2e-3, -0.4e-3, 0.0, 0.7e-3, 1.4e-3}) {
    ParticleStore p;
    const double x = 2 * dx + off;  // near the plane x = 2 dx only
    p.add(x, 1.5 * dx, 1.5 * dx, R, 2500, 0, 0);
    Kernel k(g, Scheme::divided, Smooth::gaussian, 0);
    k.build(p);
    double w1 = 0, w2 = 0;
    const auto cells = k.cells_of(0);
    const auto ws = k.weights_of(0);
    for (std::size_t e = 0; e < cells.size(); ++e) {
      const unsigned ix = cells[e] % 4;
      (ix == 1 ? w1 : w2) += ws[e];
    }
    EXPECT_NEAR(w1, slab_fraction(x, R, dx, 2 * dx), 1e-6) << "offset " << off;
    EXPECT_NEAR(w2, slab_fraction(x, R, 2 * dx, 3 * dx), 1e-6) << "offset " << off;
  }
}

// Diffusion from one cell far from the faces: each explicit step adds 2 alpha dx^2 of
// variance per axis, so the spread has variance width^2 exactly.
TEST(CouplingKernel, DiffusionSmoothingHasTheRequestedWidth) {
  const double dx = 1e-3, width = 2.5e-3;
  const Grid g = grid(41, 41, 41, dx);
  ParticleStore p;
  p.add(20.5 * dx, 20.5 * dx, 20.5 * dx, 0.2e-3, 2500, 0, 0);  // inside one cell
  Kernel k(g, Scheme::smoothed, Smooth::diffusion, width);
  k.build(p);
  std::vector<double> one{1.0}, f(g.cells(), 0.0);
  k.distribute(one, f);
  double m0 = 0, mx = 0, mxx = 0;
  for (int iz = 0; iz < 41; ++iz)
    for (int iy = 0; iy < 41; ++iy)
      for (int ix = 0; ix < 41; ++ix) {
        const double v = f[static_cast<std::size_t>(ix + 41 * (iy + 41 * iz))];
        const double xc = (ix + 0.5) * dx - 20.5 * dx;
        m0 += v;
        mx += v * xc;
        mxx += v * xc * xc;
      }
  EXPECT_NEAR(m0, 1.0, 1e-13);
  EXPECT_NEAR(mx, 0.0, 1e-15);
  EXPECT_NEAR(mxx, width * width, 1e-12 * width * width + 1e-18);
  EXPECT_GT(k.diffusion_steps(), 1);
}

TEST(CouplingKernel, GaussianWeightsFollowTheNormalDistribution) {
  const double dx = 2e-3, width = 3e-3;
  const Grid g = grid(30, 1, 1, dx);
  ParticleStore p;
  const double x = 15.3 * dx;
  p.add(x, 0.5 * dx, 0.5 * dx, 1e-3, 2500, 0, 0);
  Kernel k(g, Scheme::smoothed, Smooth::gaussian, width);
  k.build(p);
  const auto cells = k.cells_of(0);
  const auto ws = k.weights_of(0);
  auto Phi = [](double t) { return 0.5 * std::erfc(-t / std::sqrt(2.0)); };
  // cells whose slab reaches within 4 widths, each with its whole slab's mass, renormalised
  const int i0 = static_cast<int>(std::floor((x - 4 * width) / dx));
  const int i1 = static_cast<int>(std::floor((x + 4 * width) / dx));
  ASSERT_EQ(cells.size(), static_cast<std::size_t>(i1 - i0 + 1));
  double total = 0;
  for (int i = i0; i <= i1; ++i) total += Phi(((i + 1) * dx - x) / width) - Phi((i * dx - x) / width);
  EXPECT_GT(total, 0.99993);
  for (std::size_t e = 0; e < cells.size(); ++e) {
    const double a0 = cells[e] * dx, a1 = a0 + dx;
    const double expect = (Phi((a1 - x) / width) - Phi((a0 - x) / width)) / total;
    EXPECT_NEAR(ws[e], expect, 1e-14) << "cell " << cells[e];
  }
}

// The weights of one particle along one axis from coupling.hpp's formulas: the cells the
// particle (or 4 Gaussian widths) reaches, floor-and-clamp cell index, end cells extended
// to infinity, empty cells dropped, renormalised; one cell gets weight 1. The kernel
// multiplies by 1/dx, 1/r and 1/sum instead of dividing (its build's hot path); so does
// this reference, so that the comparison stays bitwise.
std::vector<std::pair<int, double>> axis_reference(int n, double lo, double dx, double x, double r,
                                                   const Case &c) {
  auto cell = [&](double y) {
    return static_cast<int>(std::clamp(std::floor((y - lo) * (1.0 / dx)), 0.0, n - 1.0));
  };
  if (c.scheme == Scheme::pcm) return {{cell(x), 1.0}};
  const bool gauss = c.scheme == Scheme::smoothed && c.smooth == Smooth::gaussian;
  const double reach = gauss ? 4.0 * c.width : r;
  const int i0 = cell(x - reach), i1 = cell(x + reach);
  if (i0 == i1) return {{i0, 1.0}};
  auto F = [](double t) {  // sphere volume below t radii
    t = std::clamp(t, -1.0, 1.0);
    return (2.0 + 3.0 * t - t * t * t) * 0.25;
  };
  auto Phi = [](double t) { return 0.5 * std::erfc(-t * std::numbers::sqrt2 * 0.5); };
  std::vector<std::pair<int, double>> out;
  double sum = 0;
  for (int i = i0; i <= i1; ++i) {
    const double a0 = i == 0 ? -HUGE_VAL : lo + i * dx, a1 = i == n - 1 ? HUGE_VAL : lo + (i + 1) * dx;
    const double v = gauss ? Phi((a1 - x) / c.width) - Phi((a0 - x) / c.width)
                           : F((a1 - x) * (1.0 / r)) - F((a0 - x) * (1.0 / r));
    if (v <= 0) continue;
    out.emplace_back(i, v);
    sum += v;
  }
  for (auto &e : out) e.second *= 1.0 / sum;
  return out;
}

// Particles spread over a grid with an offset origin and unequal cells, some outside it,
// some larger than a cell, some touching a cell face.
ParticleStore particles_on(const Grid &g, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  ParticleStore p;
  const double dmin = std::min({g.dx[0], g.dx[1], g.dx[2]});
  for (int k = 0; k < n; ++k) {
    const double r =
        std::uniform_real_distribution<double>(0.05 * dmin, k % 50 == 0 ? 1.3 * dmin : 0.4 * dmin)(rng);
    double x[3];
    for (std::size_t d = 0; d < 3; ++d) {
      x[d] = g.lo[d] + std::uniform_real_distribution<double>(-r, g.n[d] * g.dx[d] + r)(rng);
      // some touch a cell face (the surface or the centre on it, to round-off)
      const double face = g.lo[d] + (k % (g.n[d] + 1)) * g.dx[d];
      if (k % 7 == 1) x[d] = face + r;
      if (k % 7 == 2) x[d] = face - r;
      if (k % 7 == 3) x[d] = face;
    }
    p.add(x[0], x[1], x[2], r, 2500, static_cast<std::uint64_t>(k), 0);
  }
  return p;
}

TEST(CouplingKernel, BuildGivesTheFormulasWeightsBitwiseOnAnyThreadCount) {
  Grid g;
  g.n = {7, 3, 11};
  g.lo = {-0.01, 0.002, 0.05};
  g.dx = {4e-3, 5e-3, 3e-3};
  const Case wide{Scheme::smoothed, Smooth::gaussian, 5e-3, "gaussian over more than 8 cells"};
  std::vector<Case> cases(std::begin(kCases), std::end(kCases));
  cases.push_back(wide);
  const int threads = std::max(2, omp_get_max_threads());
  for (const int n : {300, 9000}) {  // 9000: the build runs on several threads
    const ParticleStore p = particles_on(g, n, 17);
    for (const Case &c : cases)
      for (const int t : {1, threads}) {
        omp_set_num_threads(t);
        Kernel k(g, c.scheme, c.smooth, c.width);
        k.build(p);
        k.build(p);  // again into the kept buffers: the same
        std::size_t total = 0;
        for (std::size_t a = 0; a < p.size(); ++a) {
          const auto rx = axis_reference(g.n[0], g.lo[0], g.dx[0], p.x[a], p.radius[a], c);
          const auto ry = axis_reference(g.n[1], g.lo[1], g.dx[1], p.y[a], p.radius[a], c);
          const auto rz = axis_reference(g.n[2], g.lo[2], g.dx[2], p.z[a], p.radius[a], c);
          std::vector<std::uint32_t> cells;
          std::vector<double> ws;
          for (const auto &[iz, wz] : rz)
            for (const auto &[iy, wy] : ry)
              for (const auto &[ix, wx] : rx) {
                cells.push_back(static_cast<std::uint32_t>(ix + g.n[0] * (iy + g.n[1] * iz)));
                ws.push_back(wz * wy * wx);
              }
          const auto kc = k.cells_of(a);
          const auto kw = k.weights_of(a);
          ASSERT_EQ(std::vector<std::uint32_t>(kc.begin(), kc.end()), cells) << c.name << " particle " << a;
          ASSERT_EQ(std::vector<double>(kw.begin(), kw.end()), ws) << c.name << " particle " << a;
          total += cells.size();
        }
        EXPECT_EQ(k.entries(), total) << c.name;
      }
  }
  omp_set_num_threads(threads);
}

TEST(CouplingKernel, FusedPassesEqualOnePassPerFieldBitwise) {
  const Grid g = grid(6, 2, 9, 5e-3);
  const ParticleStore p = random_particles(g, 500, 0.5e-3, 4e-3, 23);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr std::size_t m = 4;
  std::vector<std::vector<double>> q(m, std::vector<double>(p.size())), f(m, std::vector<double>(g.cells()));
  for (auto &v : q)
    for (double &x : v) x = u(rng);
  for (auto &v : f)
    for (double &x : v) x = u(rng);
  for (const Case &c : kCases) {
    Kernel k(g, c.scheme, c.smooth, c.width);
    k.build(p);
    std::vector<std::vector<double>> one(m, std::vector<double>(g.cells(), 0.5)), fused = one;
    std::vector<std::vector<double>> at_one(m, std::vector<double>(p.size())), at_fused = at_one;
    std::vector<std::span<const double>> qin, fin;
    std::vector<std::span<double>> dout, iout;
    for (std::size_t j = 0; j < m; ++j) {
      k.distribute(q[j], one[j]);
      k.interpolate(f[j], at_one[j]);
      qin.emplace_back(q[j]);
      fin.emplace_back(f[j]);
      dout.emplace_back(fused[j]);
      iout.emplace_back(at_fused[j]);
    }
    k.distribute_fields(qin, dout);
    k.interpolate_fields(fin, iout);
    for (std::size_t j = 0; j < m; ++j) {
      EXPECT_EQ(fused[j], one[j]) << c.name << " field " << j;
      EXPECT_EQ(at_fused[j], at_one[j]) << c.name << " field " << j;
    }
  }
}

}  // namespace

namespace {
// Many particles (the scatter's chunked path): the sums the header documents, written
// plainly: per chunk of particles in particle and entry order, the chunks added in order.
std::vector<double> chunked_reference(const Kernel &k, std::size_t cells, const std::vector<double> &q,
                                      double start) {
  const std::size_t n = q.size(), K = Kernel::kScatterChunks;
  std::vector<std::vector<double>> s(K, std::vector<double>(cells, 0.0));
  for (std::size_t c = 0; c < K; ++c)
    for (std::size_t a = n * c / K; a < n * (c + 1) / K; ++a) {
      const auto kc = k.cells_of(a);
      const auto kw = k.weights_of(a);
      for (std::size_t e = 0; e < kc.size(); ++e) s[c][kc[e]] += kw[e] * q[a];
    }
  std::vector<double> out(cells, start);
  for (std::size_t cell = 0; cell < cells; ++cell) {
    double t = s[0][cell];
    for (std::size_t c = 1; c < K; ++c) t += s[c][cell];
    out[cell] += t;
  }
  return out;
}
}  // namespace

TEST(CouplingKernel, ManyParticlesScatterInFixedChunksOnAnyThreadCount) {
  const Grid g = grid(6, 2, 9, 5e-3);  // 108 cells: well below entries / kScatterChunks
  const ParticleStore p = random_particles(g, 9000, 0.5e-3, 4e-3, 29);  // above the serial limit
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr std::size_t m = 4;
  std::vector<std::vector<double>> q(m, std::vector<double>(p.size()));
  for (auto &v : q)
    for (double &x : v) x = u(rng);
  const int threads = std::max(2, omp_get_max_threads());
  for (const Case &c : kCases) {
    const bool diffused = c.scheme == Scheme::smoothed && c.smooth == Smooth::diffusion;  // after the sum
    std::vector<std::vector<double>> first;
    for (const int t : {1, threads}) {
      omp_set_num_threads(t);
      Kernel k(g, c.scheme, c.smooth, c.width);
      k.build(p);
      ASSERT_GE(k.entries(), Kernel::kScatterChunks * g.cells()) << c.name;
      std::vector<std::vector<double>> one(m, std::vector<double>(g.cells(), 0.5)), fused = one;
      std::vector<std::span<const double>> qin;
      std::vector<std::span<double>> dout;
      for (std::size_t j = 0; j < m; ++j) {
        k.distribute(q[j], one[j]);
        qin.emplace_back(q[j]);
        dout.emplace_back(fused[j]);
      }
      k.distribute_fields(qin, dout);
      for (std::size_t j = 0; j < m; ++j) {
        if (!diffused) {
          EXPECT_EQ(one[j], chunked_reference(k, g.cells(), q[j], 0.5))
              << c.name << " field " << j << ", " << t << " threads";
        }
        EXPECT_EQ(fused[j], one[j]) << c.name << " field " << j << ", " << t << " threads";
        // conservation: what the cells received is what the particles gave, to round-off
        double given = 0, got = 0, scale = 0;
        for (double x : q[j]) {
          given += x;
          scale += std::abs(x);
        }
        for (double x : one[j]) got += x - 0.5;
        EXPECT_NEAR(got, given, 1e-12 * scale) << c.name << " field " << j;
      }
      if (first.empty()) {
        first = one;
      } else {
        EXPECT_EQ(one, first) << c.name << ": 1 and " << t << " threads";
      }
    }
  }
  omp_set_num_threads(threads);
}
