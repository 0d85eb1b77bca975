// wetbed_microbench: Google Benchmark micro-benchmarks of the two hot paths of a DEM step.
//
//  * Pair kernels through the real plugin: libwetbed_contact.so is loaded with
//    wetbed::PluginRegistry exactly as the kernel loads it, a model instance is created
//    from validated parameters, and compute_pairs is called on one batch of 1024 pairs in
//    contact (the kernel hands plugins only pairs inside their interaction range). The
//    reported `per_pair` is wall time per pair and call. Tangential models see the normal
//    force of their partner law (coulomb_history after linear_spring_dashpot, mindlin after
//    hertz), filled once before timing, so their Coulomb limit is live; the tangential
//    velocity flips sign every call so that most springs stick and stay bounded (a settled
//    bed) while one pair in ten slides (|vt| = 1 m/s exceeds the limit in one step).
//    `BM_contact_chain` times normal + tangential together, the cost of one step's pairs.
//  * Neighbour build: wetbed::NeighbourList::build for 12,000 particles of d = 3 mm in the
//    150 x 20 x 500 mm reference box (a jittered cubic lattice, 6 partners per particle
//    within the 0.6 mm skin), with the six box walls and 3 history slots per pair carried
//    across builds, as the kernel does on each rebuild.
//
// Not part of ctest: speed is measured here, never asserted. Run:
//   build/bin/wetbed_microbench [--benchmark_filter=hertz] [--benchmark_repetitions=5]
// WETBED_BENCH_PLUGIN_DIR (environment) overrides the plugin folder of the build tree.
#include <wetbed/neighbour.hpp>
#include <wetbed/output.hpp>
#include <wetbed/particles.hpp>
#include <wetbed/plugin_abi.h>
#include <wetbed/registry.hpp>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr std::size_t kPairs = 1024;
constexpr double kRadius = 1.5e-3;   // m, glass beads d = 3 mm
constexpr double kDensity = 2505.0;  // kg/m^3
constexpr double kDt = 2e-5;         // s, the reference scene's step

wetbed::PluginRegistry &registry() {
  static wetbed::PluginRegistry *reg = [] {
    const char *env = std::getenv("WETBED_BENCH_PLUGIN_DIR");
    const std::string dir = env && *env ? env : WETBED_BENCH_PLUGIN_DIR;
    auto *r = new wetbed::PluginRegistry();
    const std::string lib = dir + "/libwetbed_contact.so";
    if (!r->load_library(lib)) {
      std::string why;
      for (const auto &f : r->failures()) why += f.path + ": " + f.reason + "; ";
      throw std::runtime_error("cannot load " + lib + ": " + why);
    }
    return r;
  }();
  return *reg;
}

// Parameters as the host hands them to create: the given ones plus every default.
std::unique_ptr<wetbed::ModelInstance> make_model(const std::string &name, nlohmann::json params) {
  const wetbed::LoadedModel *m = registry().find(name);
  if (!m) throw std::runtime_error("model '" + name + "' is not in libwetbed_contact.so");
  for (std::size_t k = 0; k < m->desc->n_params; ++k)
    if (!params.contains(m->desc->params[k].name) && !m->desc->params[k].required)
      params[m->desc->params[k].name] = wetbed::param_default(m->desc->params[k]);
  return std::make_unique<wetbed::ModelInstance>(*m, params, wetbed::null_host());
}

// The reference scene's laws (Tang et al. 2017: k_n = 1000 N/m, k_t = 286 N/m, e = 0.97,
// mu = 0.1), and a Hertz-Mindlin pair with a soft glass modulus as DEM codes use it.
nlohmann::json params_of(const std::string &name) {
  if (name == "linear_spring_dashpot") return {{"k", 1000.0}, {"restitution", 0.97}};
  if (name == "coulomb_history") return {{"k", 286.0}, {"friction", 0.1}, {"wall_friction", 0.3}};
  if (name == "hertz") return {{"youngs_modulus", 1e7}, {"poisson_ratio", 0.25}, {"restitution", 0.97}};
  if (name == "mindlin")
    return {{"youngs_modulus", 1e7}, {"poisson_ratio", 0.25}, {"restitution", 0.97}, {"friction", 0.1}};
  throw std::runtime_error("no benchmark parameters for model '" + name + "'");
}

// Structure-of-arrays storage of one batch of pairs in contact.
struct Batch {
  explicit Batch(std::size_t hist_slots) : slots(hist_slots) {
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> u(-1.0, 1.0), gap(-3e-5, -1e-7), frac(0.0, 1.0);
    const double m = 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius * kDensity;
    for (auto *v : {&gap_, &nx, &ny, &nz, &vn, &vtx, &vty, &vtz, &mvtx, &mvty, &mvtz, &rad_i,
                    &rad_j, &r_eff, &m_eff, &fn, &ftx, &fty, &ftz, &tqx, &tqy, &tqz})
      v->assign(kPairs, 0.0);
    i.resize(kPairs);
    j.resize(kPairs);
    hist.assign(kPairs * std::max<std::size_t>(slots, 1), 0.0);
    for (std::size_t p = 0; p < kPairs; ++p) {
      double n[3], l = 0;
      do {  // isotropic unit normal
        for (double &c : n) c = u(rng);
        l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      } while (l < 0.1 || l > 1.0);
      nx[p] = n[0] / l, ny[p] = n[1] / l, nz[p] = n[2] / l;
      gap_[p] = gap(rng);
      vn[p] = 0.05 * u(rng);
      // tangential velocity: a random vector projected onto the tangent plane
      const double speed = frac(rng) < 0.1 ? 1.0 : 1e-3;
      double t[3] = {u(rng), u(rng), u(rng)};
      const double tn = t[0] * nx[p] + t[1] * ny[p] + t[2] * nz[p];
      for (int c = 0; c < 3; ++c) t[c] -= tn * (c == 0 ? nx[p] : c == 1 ? ny[p] : nz[p]);
      const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      vtx[p] = speed * t[0] / tl, vty[p] = speed * t[1] / tl, vtz[p] = speed * t[2] / tl;
      mvtx[p] = -vtx[p], mvty[p] = -vty[p], mvtz[p] = -vtz[p];
      rad_i[p] = rad_j[p] = kRadius;
      r_eff[p] = 0.5 * kRadius;
      m_eff[p] = 0.5 * m;
      i[p] = static_cast<std::uint32_t>(p);
      j[p] = static_cast<std::uint32_t>((p * 7919 + 1) % 12000);
    }
  }

  // The batch as the kernel passes it; `flip` selects the tangential velocity -vt.
  wb_pair_batch view(bool flip, std::size_t hist_offset = 0) {
    wb_pair_batch b{};
    b.n = kPairs;
    b.is_wall = 0;
    b.dt = kDt;
    b.i = i.data();
    b.j = j.data();
    b.gap = gap_.data();
    b.nx = nx.data();
    b.ny = ny.data();
    b.nz = nz.data();
    b.vn = vn.data();
    b.vtx = flip ? mvtx.data() : vtx.data();
    b.vty = flip ? mvty.data() : vty.data();
    b.vtz = flip ? mvtz.data() : vtz.data();
    b.rad_i = rad_i.data();
    b.rad_j = rad_j.data();
    b.r_eff = r_eff.data();
    b.m_eff = m_eff.data();
    b.hist = hist.data() + hist_offset;
    b.hist_stride = slots;
    b.fn = fn.data();
    b.ftx = ftx.data();
    b.fty = fty.data();
    b.ftz = ftz.data();
    b.tqx = tqx.data();
    b.tqy = tqy.data();
    b.tqz = tqz.data();
    b.e_elastic = nullptr;  // the timed scenes have no energy diagnostic
    return b;
  }

  std::size_t slots;
  std::vector<std::uint32_t> i, j;
  std::vector<double> gap_, nx, ny, nz, vn, vtx, vty, vtz, mvtx, mvty, mvtz, rad_i, rad_j, r_eff,
      m_eff, fn, ftx, fty, ftz, tqx, tqy, tqz, hist;
};

void compute(const wetbed::ModelInstance &m, wb_pair_batch &b) {
  wb_error err{};
  if (m.desc().compute_pairs(m.self(), &b, &err) != 0)
    throw std::runtime_error(m.label() + ": " + err.message);
}

// Seconds per pair and call, printed with an SI prefix ("12.3n" = 12.3 ns).
void count_pairs(benchmark::State &state) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPairs));
  state.counters["per_pair"] = benchmark::Counter(static_cast<double>(kPairs),
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}

// The normal law a tangential model is paired with (for its Coulomb limit), or "".
std::string partner_of(const std::string &tangential) {
  if (tangential == "coulomb_history") return "linear_spring_dashpot";
  if (tangential == "mindlin") return "hertz";
  return "";
}

// One model's compute_pairs on the 1024-pair batch.
void BM_pair_stage(benchmark::State &state, const std::string &name) {
  try {
    auto model = make_model(name, params_of(name));
    Batch batch(model->desc().history_slots);
    if (const std::string normal = partner_of(name); !normal.empty()) {
      auto nm = make_model(normal, params_of(normal));
      Batch nb(nm->desc().history_slots);
      wb_pair_batch b = nb.view(false);
      compute(*nm, b);
      batch.fn = nb.fn;  // same pairs (same seed): the normal force this law limits against
    }
    wb_pair_batch b0 = batch.view(false), b1 = batch.view(true);
    bool flip = false;
    for (auto _ : state) {
      compute(*model, flip ? b1 : b0);
      flip = !flip;
      benchmark::ClobberMemory();
    }
    count_pairs(state);
    state.SetLabel(model->label());
  } catch (const std::exception &e) {
    state.SkipWithError(e.what());
  }
}

// Normal + tangential law in the kernel's stage order, outputs cleared first (one step's
// pair work for one batch).
void BM_contact_chain(benchmark::State &state, const std::string &normal, const std::string &tangential) {
  try {
    auto nm = make_model(normal, params_of(normal));
    auto tm = make_model(tangential, params_of(tangential));
    const std::size_t hn = nm->desc().history_slots, ht = tm->desc().history_slots;
    Batch batch(hn + ht);
    wb_pair_batch n0 = batch.view(false, 0), n1 = batch.view(true, 0);
    wb_pair_batch t0 = batch.view(false, hn), t1 = batch.view(true, hn);
    bool flip = false;
    for (auto _ : state) {
      for (std::size_t p = 0; p < kPairs; ++p)
        batch.fn[p] = batch.ftx[p] = batch.fty[p] = batch.ftz[p] = 0.0;
      compute(*nm, flip ? n1 : n0);
      compute(*tm, flip ? t1 : t0);
      flip = !flip;
      benchmark::ClobberMemory();
    }
    count_pairs(state);
    state.SetLabel(nm->label() + " + " + tm->label());
  } catch (const std::exception &e) {
    state.SkipWithError(e.what());
  }
}

// 12,000 particles, d = 3 mm, on a 40 x 6 x 50 cubic lattice of spacing d + 0.2 mm with a
// jitter of up to 0.1 mm per axis (so no two overlap, and each lattice neighbour is inside
// the 0.6 mm skin), in the reference box [-75, 75] x [-10, 10] x [0, 500] mm.
wetbed::ParticleStore bed_particles() {
  wetbed::ParticleStore p;
  std::mt19937_64 rng(4817);
  std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
  const double s = 2.0 * kRadius + 2e-4, margin = kRadius + 1e-4;
  std::uint64_t id = 0;
  for (int k = 0; k < 50; ++k)
    for (int jj = 0; jj < 6; ++jj)
      for (int ii = 0; ii < 40; ++ii, ++id)
        p.add(-0.075 + margin + ii * s + jitter(rng), -0.010 + margin + jj * s + jitter(rng),
              margin + k * s + jitter(rng), kRadius, kDensity, id, 0);
  return p;
}

void BM_neighbour_build(benchmark::State &state) {
  try {
    const wetbed::ParticleStore p = bed_particles();
    const std::vector<wetbed::PlaneWall> walls = {
        {-0.075, 0, 0, 1, 0, 0},  {0.075, 0, 0, -1, 0, 0}, {0, -0.010, 0, 0, 1, 0},
        {0, 0.010, 0, 0, -1, 0},  {0, 0, 0.0, 0, 0, 1},    {0, 0, 0.5, 0, 0, -1}};
    wetbed::NeighbourSettings s;
    s.skin = 6e-4;
    s.range = 0;
    s.max_radius = kRadius;
    s.lo[0] = -0.075, s.lo[1] = -0.010, s.lo[2] = 0.0;
    s.hi[0] = 0.075, s.hi[1] = 0.010, s.hi[2] = 0.5;
    wetbed::NeighbourList list;
    list.configure(s, 3, 3);
    list.build(p, walls, nullptr);  // first build: later builds carry history, as in a run
    for (auto _ : state) {
      list.build(p, walls, nullptr);
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * p.size()));
    state.counters["particles"] = static_cast<double>(p.size());
    state.counters["pairs"] = static_cast<double>(list.particle_pairs().pairs());
    state.counters["wall_pairs"] = static_cast<double>(list.wall_pairs().pairs());
  } catch (const std::exception &e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_pair_stage, linear_spring_dashpot, std::string("linear_spring_dashpot"));
BENCHMARK_CAPTURE(BM_pair_stage, coulomb_history, std::string("coulomb_history"));
BENCHMARK_CAPTURE(BM_pair_stage, hertz, std::string("hertz"));
BENCHMARK_CAPTURE(BM_pair_stage, mindlin, std::string("mindlin"));
BENCHMARK_CAPTURE(BM_contact_chain, linear_spring_dashpot_coulomb_history,
                  std::string("linear_spring_dashpot"), std::string("coulomb_history"));
BENCHMARK_CAPTURE(BM_contact_chain, hertz_mindlin, std::string("hertz"), std::string("mindlin"));
BENCHMARK(BM_neighbour_build)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
