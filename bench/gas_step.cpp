// wetbed_gas_bench: time per gas step of wetbed::gas::GasSolver on the source study's
// single-spout bed grid (Tang et al. 2017: 150 x 20 x 2500 mm, 15 x 2 x 250 cells; the
// distributor's 10 mm spout at 43.5 m/s between two 70 mm sections at 2.4 m/s, no-slip
// walls, pressure outlet on top).
//
// The particle phase is prescribed: a bed of 12,000 particles of d = 3 mm (eps 0.45 up to
// 0.1 m, a spout channel of eps 0.8 above the jet) with Ergun's exchange coefficient, and a
// rising bubble (fill_bed), so that the pressure matrix changes every step as in a coupled
// run. The gas is developed for 200 steps before the timing starts. dt = 1e-4 s is 5 DEM
// steps of 2e-5 s.
//
// Counters: p_iter (pressure solver iterations per step), mom_iter (the three momentum
// solves' iterations per step), factor (pressure preconditioner factorizations per step),
// cfl. BM_kernel/*: the coupling kernel's passes (below). Compare the CPU column on a loaded
// machine. Not part of ctest. Run:
//   build/bin/wetbed_gas_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/gas.hpp>
#include <wetbed/kernel/particles.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace {

using namespace wetbed::gas;

struct Bed {
  std::vector<double> eps, k, zero;
};

GasSettings single_spout(const std::string &linear_solver) {
  GasSettings s;
  s.cells = {15, 2, 250};
  s.lo = {0, 0, 0};
  s.hi = {0.15, 0.02, 2.5};
  for (int f = 0; f < 4; ++f) s.faces[std::size_t(f)].kind = FaceKind::no_slip;
  FaceBC &in = s.faces[int(FaceId::z_min)];
  in.kind = FaceKind::velocity_inlet;
  in.patches = {InletPatch{{0.0, -1e300}, {0.07, 1e300}, 2.4},
                InletPatch{{0.07, -1e300}, {0.08, 1e300}, 43.5},
                InletPatch{{0.08, -1e300}, {0.15, 1e300}, 2.4}};
  s.faces[int(FaceId::z_max)].kind = FaceKind::pressure_outlet;
  s.linear_solver = linear_solver;
  return s;
}

// The prescribed bed at step n: a bubble (eps up to 0.9, Gaussian, 3 cm across) rises
// through the bed at 1 m/s beside the spout channel, so eps changes a little every step as
// particles do in a coupled run (1 m/s x 1e-4 s = 1 % of a cell per gas step).
void fill_bed(Bed &b, int n, double dt) {
  const int nx = 15, ny = 2, nz = 250, bed_cells = 10;
  const double d = 3e-3, mu = 1.8e-5, rho = 1.2, h = 0.01;
  b.eps.assign(std::size_t(nx * ny * nz), 1.0);
  b.k.assign(b.eps.size(), 0.0);
  b.zero.assign(b.eps.size(), 0.0);
  const double zb = std::fmod(1.0 * n * dt, 0.1), xb = 0.04;
  for (int k = 0; k < bed_cells; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5) * h, z = (k + 0.5) * h;
        const double r2 = ((x - xb) * (x - xb) + (z - zb) * (z - zb)) / (0.015 * 0.015);
        double e = i == 7 ? 0.8 : 0.45 + 0.45 * std::exp(-r2);
        const std::size_t c = std::size_t(i + nx * (j + ny * k));
        b.eps[c] = e;
        // Ergun's coefficient at a 5 m/s slip
        b.k[c] = 150 * (1 - e) * (1 - e) * mu / (e * d * d) + 1.75 * (1 - e) * rho * 5.0 / d;
      }
}

void BM_gas_step(benchmark::State &state, const std::string &solver, double dt) {
  GasSolver g(single_spout(solver));
  Bed bed;
  int n = 0;
  for (; n < 200; ++n) {
    fill_bed(bed, n, dt);
    g.set_void_fraction(bed.eps);
    g.set_exchange(bed.k, bed.zero, bed.zero, bed.zero);
    g.advance(dt);
  }
  double p_iter = 0, mom_iter = 0, cfl = 0, steps = 0, factor = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fill_bed(bed, n++, dt);
    state.ResumeTiming();
    // what the coupling calls every gas step
    g.set_void_fraction(bed.eps);
    g.set_exchange(bed.k, bed.zero, bed.zero, bed.zero);
    const StepReport r = g.advance(dt);
    p_iter += r.iterations;
    mom_iter += r.momentum_iterations;
    factor += r.factorizations;
    cfl = std::max(cfl, r.cfl);
    steps += 1;
  }
  state.counters["p_iter"] = p_iter / steps;
  state.counters["mom_iter"] = mom_iter / steps;
  state.counters["cfl"] = cfl;
  state.counters["factor"] = factor / steps;
}

}  // namespace

BENCHMARK_CAPTURE(BM_gas_step, cg_dt1e - 4, std::string("cg"), 1e-4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_gas_step, bicgstab_dt1e - 4, std::string("bicgstab"), 1e-4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_gas_step, cg_dt2e - 4, std::string("cg"), 2e-4)->Unit(benchmark::kMillisecond);

// The coupling kernel on the Tang bed as the spout scene runs it (15 x 2 x 60 cells of
// 10 mm, 12,000 particles of d = 3 mm in the lower 0.25 m, divided void fraction): the
// build of the weights, the void fraction's one-field scatter and gather, the exchange's
// four-field scatter, on the threads of --benchmark_... (OMP_NUM_THREADS).
wetbed::ParticleStore tang_bed_particles() {
  wetbed::ParticleStore p;
  unsigned long long state = 12345;
  auto uniform = [&] {  // a small LCG: the same bed on every machine
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < 12000; ++k)
    p.add(0.0015 + uniform() * 0.147, 0.0015 + uniform() * 0.017, 0.0015 + uniform() * 0.25, 0.0015, 2505,
          static_cast<std::uint64_t>(k), 0);
  return p;
}

wetbed::coupling::Grid tang_grid() {
  wetbed::coupling::Grid g;
  g.n = {15, 2, 60};
  g.lo = {0, 0, 0};
  g.dx = {0.01, 0.01, 0.01};
  return g;
}

void BM_kernel(benchmark::State &state, int what) {
  using wetbed::coupling::Kernel;
  const wetbed::ParticleStore p = tang_bed_particles();
  const wetbed::coupling::Grid g = tang_grid();
  Kernel k(g, wetbed::FluidScene::VoidScheme::divided, wetbed::FluidScene::Smoothing::diffusion, 0.0);
  k.build(p);
  std::vector<std::vector<double>> q(4, std::vector<double>(p.size(), 1e-9)),
      f(4, std::vector<double>(g.cells(), 0.0));
  std::vector<std::span<const double>> qin(q.begin(), q.end());
  std::vector<std::span<double>> fout(f.begin(), f.end());
  std::vector<double> eps(g.cells(), 0.6), at(p.size());
  for (auto _ : state) {
    switch (what) {
      case 0:
        k.build(p);
        break;
      case 1:
        k.distribute(q[0], f[0]);
        break;
      case 2:
        k.distribute_fields(std::span(qin.data(), 4), std::span(fout.data(), 4));
        break;
      default:
        k.interpolate(eps, at);
        break;
    }
    benchmark::ClobberMemory();
  }
  state.counters["ns_per_particle"] = benchmark::Counter(
      double(p.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_kernel, build, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_kernel, scatter_1, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_kernel, scatter_4, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_kernel, gather_1, 3)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
