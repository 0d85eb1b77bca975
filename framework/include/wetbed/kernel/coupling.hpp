// Coupling between the gas (gas.hpp) and the particles (Tang et al. 2017 Eq. 1-4, 14).
//
// Every fluid.every DEM steps:
//   1. void fraction: each particle's volume is spread over the cells by a kernel
//      (pcm | divided | smoothed), eps = 1 - solids; the min_eps guard raises cells below
//      it (the solid volume removed is counted);
//   2. the gas fields (velocity, eps, grad p) are read at each particle with the SAME
//      kernel weights, the drag closure (stage drag) gives f_hat per particle batch and
//      K = 3 pi mu d eps f_hat; the max_drag_relaxation guard clips K dt_gas / m_p;
//   3. the exchange goes to the gas (GasSolver::set_exchange) through the same weights:
//        explicit:      k = 0, s = -sum_p w_pc F_p / V_c with F_p = K_p (u_old - v_p)
//        semi-implicit: k = sum_p w_pc K_p / V_c, s = sum_p w_pc K_p v_p / V_c
//      and the gas advances;
//   4. the per-particle force, kept as a body force until the next gas step:
//        model A: F = K (u - v_p) - V_p grad p
//        model B: F = K (u - v_p) / eps_p - V_p rho_g g   (Zhou et al. 2010 set II: the
//                 gas carries the whole -grad p, the particle its buoyancy only)
//      with u = the gas velocity at the particle after the advance (semi-implicit) or
//      before it (explicit). Because the gas receives -sum w_pc F_p per cell with the
//      weights that read u at the particle, the total momentum exchange cancels to
//      round-off: sum_p F_p,exchange = -sum_c V_c (s_c - k_c u_c).
#pragma once

#include <wetbed/kernel/gas.hpp>
#include <wetbed/kernel/particles.hpp>
#include <wetbed/plugin_abi.h>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>
#include <wetbed/kernel/timing.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace wetbed::ckpt {
class Writer;
class Reader;
}  // namespace wetbed::ckpt

namespace wetbed::coupling {

// The gas grid: cell (ix, iy, iz) spans lo + (ix, iy, iz) * dx, index ix + nx (iy + ny iz).
struct Grid {
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> lo{}, dx{1, 1, 1};
  std::size_t cells() const {
    return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(n[2]);
  }
  double cell_volume() const { return dx[0] * dx[1] * dx[2]; }
  static Grid of(const gas::GasSettings &g);
};

// How a particle is spread over the cells and how cell values are read at a particle:
// one set of weights w_pc (sum over c = 1 for every particle) used both ways.
//   pcm:      the cell holding the centre, w = 1.
//   divided:  per axis the exact volume fraction of the sphere in each cell's slab
//             (F(t) = (2 + 3t - t^3)/4 below the plane x_p + tR); the 3D weight is the
//             product of the three. Exact where one plane cuts the sphere, approximate at
//             edges and corners, always summing to 1.
//   smoothed, gaussian:  per axis the mass of a normal distribution N(x_p, width^2) in
//             each cell's slab (cells within 4 widths, renormalised), product over axes.
//   smoothed, diffusion: the divided weights followed by a diffusion of the cell field
//             over the length `width` (= sqrt(2 D t) per axis), explicit conservative
//             steps with zero-flux faces. The operator is symmetric and conserves the sum,
//             so reading uses its transpose (itself) and the exchange still cancels.
// Cells outside the grid fold onto the boundary cells (a particle leaving the domain
// keeps its whole volume inside).
class Kernel {
 public:
  Kernel(const Grid &g, FluidScene::VoidScheme scheme, FluidScene::Smoothing smoothing, double width);
  // Weights for the current positions.
  void build(const ParticleStore &p);
  // Cell field (size cells) from particle values: out_c += sum_p w_pc q_p (then diffused).
  // Many particles (8192 or more) on a grid of at most entries() / kScatterChunks cells:
  // the sum runs in kScatterChunks fixed particle chunks [n c / K, n (c + 1) / K), each
  // into its own buffer in particle order (the chunks in parallel), and out_c +=
  // ((s_0 + s_1) + s_2) + s_3; else in particle order. Either way the result does not
  // depend on the thread count.
  static constexpr std::size_t kScatterChunks = 4;
  void distribute(std::span<const double> q, std::span<double> out) const;
  // Up to 8 fields in one pass over the weights (out[k] from q[k]), bitwise the same as
  // one distribute per field (each cell receives its terms in the same order).
  void distribute_fields(std::span<const std::span<const double>> q,
                         std::span<const std::span<double>> out) const;
  // Particle values from a cell field: q_p = sum_c w_pc f_c (the field diffused first).
  void interpolate(std::span<const double> field, std::span<double> q) const;
  // Up to 8 fields in one pass over the weights (out[k] from fields[k]), bitwise the same
  // as one interpolate per field.
  void interpolate_fields(std::span<const std::span<const double>> fields,
                          std::span<const std::span<double>> out) const;
  const Grid &grid() const { return g_; }
  std::size_t entries() const { return cell_.size(); }  // weights stored
  int diffusion_steps() const { return steps_; }
  // The weights of particle a (cells and weights), for tests.
  std::span<const std::uint32_t> cells_of(std::size_t a) const;
  std::span<const double> weights_of(std::size_t a) const;
  // Per-thread build buffers, kept between builds (they only grow): entries [0, used).
  struct alignas(64) BuildBuffer {  // a cache line of its own: the threads write theirs
    std::vector<std::uint32_t> cell;
    std::vector<double> w;
    std::size_t used = 0;
  };

 private:
  void diffuse(std::span<double> f) const;
  Grid g_;
  FluidScene::VoidScheme scheme_;
  FluidScene::Smoothing smoothing_;
  double width_;
  int steps_ = 0;                  // diffusion steps (smoothed, diffusion)
  std::array<double, 3> alpha_{};  // per step and axis: D dt / dx^2
  std::vector<std::uint32_t> start_, cell_;
  std::vector<double> w_;
  std::vector<BuildBuffer> part_;         // build: one per thread
  std::vector<std::size_t> part_offset_;  // build: each thread's first entry in cell_
  mutable std::vector<double> tmp_;
  mutable std::vector<double> chunk_sums_;  // distribute: chunks x fields x cells
};

// What the guards altered, cumulative over the run (never silent: summary.json).
struct GuardCounts {
  std::uint64_t eps_cells_raised = 0;  // cell updates raised to min_eps
  double eps_volume_removed = 0;       // m^3 of solid volume removed (summed over gas steps)
  double eps_volume_max_fraction = 0;  // largest share of the solid volume removed in one step
  std::uint64_t drag_clipped = 0;      // particle updates whose K was clipped
  double drag_force_removed = 0;       // N, sum over clipped updates of |F_unclipped - F|
  double drag_max_fraction = 0;        // largest K_clipped/K share removed, one particle
};

// The gas fields the particle side reads (cell-centred, size cells).
struct GasFields {
  std::span<const double> ux, uy, uz, dpdx, dpdy, dpdz;
};

// Sees each particle batch the driving closure evaluated, f_hat filled (shadow closures,
// shadow.hpp). It must not change anything the dynamics read.
class BatchObserver {
 public:
  virtual ~BatchObserver() = default;
  virtual void observe(const wb_particle_batch &driving) = 0;
  virtual int timer() const = 0;  // the Timers entry its cost is recorded in
};

// The per-particle side of the coupling and the exchange terms, independent of the gas
// solver (tests drive it with given fields).
class Exchange {
 public:
  Exchange(const FluidScene &f, const ModelChoice &drag, const wb_host *host, Timers &timers);
  ~Exchange();
  Exchange(const Exchange &) = delete;
  Exchange &operator=(const Exchange &) = delete;

  // Step 1: kernel weights, cell gas fraction (guarded) and the gas fraction at each
  // particle. Returns the cell field.
  std::span<const double> void_fraction(const ParticleStore &p);
  // Step 2-3: the closure at the gas state `before` and the exchange terms for the gas.
  // dt_gas is the gas step (for the drag-relaxation guard).
  void exchange(const ParticleStore &p, const GasFields &before, double dt_gas);
  // Step 4: the per-particle forces from the gas state after the advance (semi-implicit;
  // explicit coupling keeps the drag of step 2 and reads only grad p here).
  void forces(const ParticleStore &p, const GasFields &after);

  // Exchange terms for GasSolver::set_exchange (size cells).
  std::span<const double> k() const { return k_; }
  std::span<const double> sx() const { return sx_; }
  std::span<const double> sy() const { return sy_; }
  std::span<const double> sz() const { return sz_; }
  // per particle, after forces(): the exchanged force (drag; model B: drag/eps and
  // buoyancy) and the pressure-gradient force (model A; zero in model B)
  const std::vector<double> &drag_x() const { return dfx_; }
  const std::vector<double> &drag_y() const { return dfy_; }
  const std::vector<double> &drag_z() const { return dfz_; }
  const std::vector<double> &pgrad_x() const { return pfx_; }
  const std::vector<double> &pgrad_y() const { return pfy_; }
  const std::vector<double> &pgrad_z() const { return pfz_; }
  const std::vector<double> &particle_eps() const { return eps_p_; }
  const std::vector<double> &cell_eps() const { return eps_c_; }
  const GuardCounts &guards() const { return guards_; }
  const Kernel &kernel() const { return kernel_; }
  // The particle arrays follow a reorder of the store (ParticleStore::reorder's order).
  void reorder(const std::vector<std::uint32_t> &order);
  // Adds the kept forces to the particles' force accumulators.
  void add_forces(ParticleStore &p) const;
  std::string drag_label() const;
  // The closure's f_hat for one particle of diameter d at gas fraction eps and slip (m/s).
  double f_hat(double d, double eps, double slip) const;
  // After exchange(): the batches the closure saw, rebuilt and evaluated again by the
  // driving closure (same inputs, same f_hat), each handed to `obs`.
  void observe_batches(const ParticleStore &p, double dt_gas, BatchObserver &obs);
  // Checkpoints (coupling_state.cpp): the per-particle arrays kept between gas steps, the
  // cell fields and the guard counts. load_state checks the particle and cell counts.
  void save_state(ckpt::Writer &w) const;
  void load_state(ckpt::Reader &r, std::size_t particles);
  const ModelInstance &drag_model() const { return *drag_; }

 private:
  void closure(const ParticleStore &p, double dt_gas);
  // The drag batch of particles [b0, b0 + m) at the interpolated gas velocity; f_hat is
  // filled by the driving closure.
  wb_particle_batch driving_batch(const ParticleStore &p, std::size_t b0, std::size_t m, double dt_gas);
  const FluidScene &f_;
  Grid g_;
  Kernel kernel_;
  std::unique_ptr<ModelInstance> drag_;
  double rho_g_, mu_g_;
  Timers &timers_;
  int t_void_ = -1, t_interp_ = -1, t_drag_ = -1, t_dist_ = -1;
  GuardCounts guards_;
  std::vector<double> solid_, eps_c_, k_, sx_, sy_, sz_;
  // per particle
  std::vector<double> eps_p_, ux_p_, uy_p_, uz_p_, coef_, dfx_, dfy_, dfz_, pfx_, pfy_, pfz_;
  // scratch
  std::vector<double> q_, vol_;
  std::vector<std::uint32_t> b_index_;
  std::vector<double> b_diam_, b_eps_, b_slip_, b_re_, b_fhat_;
};

// The whole coupling of a run: the gas solver, the exchange, the schedule and the report.
class Coupling {
 public:
  Coupling(const Scene &scene, const wb_host *host, Timers &timers, double dt);
  ~Coupling();
  // The gas step falls on DEM steps 0, every, 2 every, ...
  bool due(std::uint64_t step) const { return step % static_cast<std::uint64_t>(every_) == 0; }
  // void fraction -> exchange -> gas advance -> forces; `shadow` (may be null) sees the
  // closure's batches after the exchange
  void update(const ParticleStore &p, std::uint64_t step, BatchObserver *shadow = nullptr);
  void add_forces(ParticleStore &p) const { ex_.add_forces(p); }
  void reorder(const std::vector<std::uint32_t> &order) { ex_.reorder(order); }
  void fill_view(wb_state_view &v) const;
  nlohmann::json summary() const;
  const gas::GasSolver &gas() const { return *solver_; }
  const Exchange &exchange() const { return ex_; }
  // Checkpoints (coupling_state.cpp): the gas solver's state, the exchange's and the run
  // counters of summary.json "fluid", as one byte string.
  std::string save_state() const;
  void load_state(const std::string &bytes, std::size_t particles);
  const ModelInstance &drag_model() const { return ex_.drag_model(); }

 private:
  void check_interval(const Scene &scene);
  const FluidScene &f_;
  int every_;
  double dt_gas_;
  Timers &timers_;
  int t_solve_ = -1;
  std::unique_ptr<gas::GasSolver> solver_;
  Exchange ex_;
  std::uint64_t gas_steps_ = 0;
  long long iterations_total_ = 0;
  int iterations_max_ = 0;
  double residual_max_ = 0, divergence_max_ = 0, cfl_max_ = 0;
  bool cfl_warned_ = false;
  nlohmann::json interval_report_;
};

}  // namespace wetbed::coupling
