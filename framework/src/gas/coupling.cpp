// Gas-particle coupling: void fraction, drag stage per particle batch, exchange terms,
// per-particle forces, and the gas step schedule (coupling.hpp).
#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/errors.hpp>

#include "core/parallel.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace wetbed::coupling {

namespace {
constexpr std::size_t kDragBatch = 1024;  // particles per closure call
constexpr double kPi = std::numbers::pi;

double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

template <class V>
void permute(V &v, const std::vector<std::uint32_t> &order) {
  if (v.empty()) return;
  V out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

// ---- Exchange -------------------------------------------------------------------------
Exchange::Exchange(const FluidScene &f, const ModelChoice &drag, const wb_host *host, Timers &timers)
    : f_(f),
      g_(Grid::of(f.gas)),
      kernel_(g_, f.scheme, f.smoothing, f.smoothing_width),
      drag_(std::make_unique<ModelInstance>(*drag.model, drag.params, host)),
      rho_g_(f.gas.density),
      mu_g_(f.gas.viscosity),
      timers_(timers) {
  t_void_ = timers_.add("void_fraction");
  t_interp_ = timers_.add("coupling.interpolate");
  t_drag_ = timers_.add("drag");
  t_dist_ = timers_.add("coupling.distribute");
  const std::size_t nc = g_.cells();
  for (auto *v : {&solid_, &eps_c_, &k_, &sx_, &sy_, &sz_}) v->assign(nc, 0.0);
  std::fill(eps_c_.begin(), eps_c_.end(), 1.0);
}

Exchange::~Exchange() = default;

std::string Exchange::drag_label() const { return drag_->label(); }

std::span<const double> Exchange::void_fraction(const ParticleStore &p) {
  ScopedTimer tm(timers_, t_void_, p.size());
  const std::size_t n = p.size(), nc = g_.cells();
  kernel_.build(p);
  vol_.resize(n);
  const double *rad = p.radius.data();
  double *vol = vol_.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t a = 0; a < n; ++a) vol[a] = sphere_volume(rad[a]);
  std::fill(solid_.begin(), solid_.end(), 0.0);
  kernel_.distribute(vol_, solid_);
  const double vc = g_.cell_volume(), floor_eps = f_.min_eps;
  double removed = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    double e = 1.0 - solid_[c] / vc;
    if (e < floor_eps) {
      removed += (floor_eps - e) * vc;
      ++guards_.eps_cells_raised;
      e = floor_eps;
    }
    eps_c_[c] = std::min(e, 1.0);
  }
  guards_.eps_volume_removed += removed;
  if (removed > 0) {  // the solid volume only when the guard acted (a serial sum: its order is kept)
    double total = 0;
    for (std::size_t a = 0; a < n; ++a) total += vol[a];
    if (total > 0)
      guards_.eps_volume_max_fraction = std::max(guards_.eps_volume_max_fraction, removed / total);
  }
  eps_p_.resize(n);
  kernel_.interpolate(eps_c_, eps_p_);
  return eps_c_;
}

// The closure on every particle: coef_ = K (model B: K / eps_p), clipped by the guard.
// Batches run in parallel (the ABI allows concurrent calls on disjoint batches), each in
// its own slice of the batch buffers; the guard counts are summed per batch and then in
// batch order, and the first failing batch's error is thrown, so the result and the
// message do not depend on the thread count.
void Exchange::closure(const ParticleStore &p, double dt_gas) {
  ScopedTimer tm(timers_, t_drag_, p.size());
  const std::size_t n = p.size();
  coef_.resize(n);
  b_index_.resize(n);
  for (auto *v : {&b_diam_, &b_eps_, &b_slip_, &b_re_, &b_fhat_}) v->resize(n);
  const bool model_b = f_.gas.model == 'B';
  const double relax = f_.max_drag_relaxation;
  const auto nb = static_cast<std::ptrdiff_t>((n + kDragBatch - 1) / kDragBatch);
  struct BatchOutcome {
    GuardCounts guards;
    std::string error;  // empty: fine
    bool non_finite = false;
  };
  std::vector<BatchOutcome> outcome(static_cast<std::size_t>(nb));
#pragma omp parallel for schedule(dynamic, 1) if (n >= kParallelMinParticles)
  for (std::ptrdiff_t ib = 0; ib < nb; ++ib) {
    const std::size_t b0 = static_cast<std::size_t>(ib) * kDragBatch, m = std::min(kDragBatch, n - b0);
    BatchOutcome &out = outcome[static_cast<std::size_t>(ib)];
    try {
      driving_batch(p, b0, m, dt_gas);
    } catch (const std::exception &e) {
      out.error = e.what();
      continue;
    }
    GuardCounts &g = out.guards;
    for (std::size_t a = b0; a < b0 + m; ++a) {
      const double fh = b_fhat_[a];
      if (!std::isfinite(fh) || fh < 0) {
        std::ostringstream msg;
        msg << "drag model " << drag_->label() << " returned f_hat = " << fh << " for particle id " << p.id[a]
            << " at (" << p.x[a] << ", " << p.y[a] << ", " << p.z[a] << ") m: eps = " << b_eps_[a]
            << ", slip = " << b_slip_[a] << " m/s, Re = " << b_re_[a] << " (f_hat must be finite and >= 0)";
        out.error = msg.str();
        out.non_finite = true;
        break;
      }
      double k = 3.0 * kPi * mu_g_ * b_diam_[a] * b_eps_[a] * fh;
      if (model_b) k /= b_eps_[a];
      // guard: the force is held for a gas step; K dt_gas / m beyond `relax` would
      // overshoot the particle's relaxation towards the gas velocity
      const double kmax = relax * p.mass[a] / dt_gas;
      if (k > kmax) {
        ++g.drag_clipped;
        g.drag_force_removed += (k - kmax) * b_slip_[a];
        g.drag_max_fraction = std::max(g.drag_max_fraction, 1.0 - kmax / k);
        k = kmax;
      }
      coef_[a] = k;
    }
  }
  for (const BatchOutcome &o : outcome) {
    if (!o.error.empty()) {
      if (o.non_finite) throw NonFiniteError(o.error);
      throw PluginError(o.error);
    }
    guards_.drag_clipped += o.guards.drag_clipped;
    guards_.drag_force_removed += o.guards.drag_force_removed;
    guards_.drag_max_fraction = std::max(guards_.drag_max_fraction, o.guards.drag_max_fraction);
  }
}

// Fills the slice [b0, b0 + m) of the batch buffers (sized for every particle, so that
// batches can run concurrently) and calls the driving closure on it.
wb_particle_batch Exchange::driving_batch(const ParticleStore &p, std::size_t b0, std::size_t m,
                                          double dt_gas) {
  for (std::size_t a = b0; a < b0 + m; ++a) {
    const double wx = ux_p_[a] - p.vx[a], wy = uy_p_[a] - p.vy[a], wz = uz_p_[a] - p.vz[a];
    const double w = std::sqrt(wx * wx + wy * wy + wz * wz);
    const double d = 2.0 * p.radius[a];
    b_index_[a] = static_cast<std::uint32_t>(a);
    b_diam_[a] = d;
    b_eps_[a] = eps_p_[a];
    b_slip_[a] = w;
    b_re_[a] = rho_g_ * eps_p_[a] * d * w / mu_g_;
    b_fhat_[a] = 0;
  }
  wb_particle_batch batch{};
  batch.n = m;
  batch.dt = dt_gas;
  batch.gas_density = rho_g_;
  batch.gas_viscosity = mu_g_;
  batch.index = b_index_.data() + b0;
  batch.diameter = b_diam_.data() + b0;
  batch.eps = b_eps_.data() + b0;
  batch.slip = b_slip_.data() + b0;
  batch.re = b_re_.data() + b0;
  batch.f_hat = b_fhat_.data() + b0;
  drag_->compute_particles(batch, "drag");
  return batch;
}

void Exchange::observe_batches(const ParticleStore &p, double dt_gas, BatchObserver &obs) {
  ScopedTimer tm(timers_, obs.timer(), p.size());
  const std::size_t n = p.size();
  b_index_.resize(n);
  for (auto *v : {&b_diam_, &b_eps_, &b_slip_, &b_re_, &b_fhat_}) v->resize(n);
  for (std::size_t b0 = 0; b0 < n; b0 += kDragBatch) {
    const std::size_t m = std::min(kDragBatch, n - b0);
    obs.observe(driving_batch(p, b0, m, dt_gas));
  }
}

double Exchange::f_hat(double d, double eps, double slip) const {
  const std::uint32_t idx = 0;
  const double re = rho_g_ * eps * d * slip / mu_g_;
  double fh = 0;
  wb_particle_batch b{};
  b.n = 1;
  b.gas_density = rho_g_;
  b.gas_viscosity = mu_g_;
  b.index = &idx;
  b.diameter = &d;
  b.eps = &eps;
  b.slip = &slip;
  b.re = &re;
  b.f_hat = &fh;
  drag_->compute_particles(b, "drag");
  return fh;
}

void Exchange::exchange(const ParticleStore &p, const GasFields &before, double dt_gas) {
  const std::size_t n = p.size();
  for (auto *v : {&ux_p_, &uy_p_, &uz_p_, &dfx_, &dfy_, &dfz_, &pfx_, &pfy_, &pfz_}) v->resize(n);
  {
    ScopedTimer tm(timers_, t_interp_, n);
    const std::span<const double> in[3] = {before.ux, before.uy, before.uz};
    const std::span<double> out[3] = {ux_p_, uy_p_, uz_p_};
    kernel_.interpolate_fields(in, out);
  }
  closure(p, dt_gas);
  ScopedTimer tm(timers_, t_dist_, n);
  const bool model_b = f_.gas.model == 'B';
  const double vc = g_.cell_volume();
  // model B: the particle's buoyancy -V_p rho_g g is part of the exchanged force
  const auto &gr = f_.gas.gravity;
  // force on the gas from particle a per axis: semi-implicit K v_p (the solver adds
  // -k u), explicit -(K (u_old - v_p)); model B adds the reaction to the buoyancy. One
  // pass over the weights for k and the three sources.
  std::fill(k_.begin(), k_.end(), 0.0);
  std::array<std::vector<double> *, 3> s = {&sx_, &sy_, &sz_};
  const std::vector<double> *u[3] = {&ux_p_, &uy_p_, &uz_p_};
  const std::vector<double> *v[3] = {&p.vx, &p.vy, &p.vz};
  q_.resize(3 * n);
  std::array<std::span<const double>, 4> in;
  std::array<std::span<double>, 4> out;
  std::size_t m = 0;
  if (f_.semi_implicit) {
    in[m] = coef_;
    out[m++] = k_;
  }
  for (std::size_t d = 0; d < 3; ++d) {
    double *qd = q_.data() + d * n;
    const double *ud = u[d]->data(), *vd = v[d]->data();
    for (std::size_t a = 0; a < n; ++a) {
      const double extra = model_b ? vol_[a] * rho_g_ * gr[d] : 0.0;
      qd[a] = (f_.semi_implicit ? coef_[a] * vd[a] : -coef_[a] * (ud[a] - vd[a])) + extra;
    }
    in[m] = {qd, n};
    out[m++] = *s[d];
  }
  for (std::size_t k = 0; k < m; ++k) std::fill(out[k].begin(), out[k].end(), 0.0);
  kernel_.distribute_fields({in.data(), m}, {out.data(), m});
  for (std::size_t k = 0; k < m; ++k)
    for (double &x : out[k]) x /= vc;
  if (!f_.semi_implicit) {  // the drag is final now: the gas state before the advance
    for (std::size_t a = 0; a < n; ++a) {
      const double bx = model_b ? -vol_[a] * rho_g_ * gr[0] : 0.0,
                   by = model_b ? -vol_[a] * rho_g_ * gr[1] : 0.0,
                   bz = model_b ? -vol_[a] * rho_g_ * gr[2] : 0.0;
      dfx_[a] = coef_[a] * (ux_p_[a] - p.vx[a]) + bx;
      dfy_[a] = coef_[a] * (uy_p_[a] - p.vy[a]) + by;
      dfz_[a] = coef_[a] * (uz_p_[a] - p.vz[a]) + bz;
    }
  }
}

void Exchange::forces(const ParticleStore &p, const GasFields &after) {
  const std::size_t n = p.size();
  const bool model_b = f_.gas.model == 'B';
  {
    ScopedTimer tm(timers_, t_interp_, n);
    // one pass for the new gas velocity (semi-implicit) and grad p (model A, q_ as
    // scratch for the three components)
    std::vector<std::span<const double>> in;
    std::vector<std::span<double>> out;
    if (f_.semi_implicit) {
      in.insert(in.end(), {after.ux, after.uy, after.uz});
      out.insert(out.end(), {ux_p_, uy_p_, uz_p_});
    }
    if (!model_b) {  // model A: -V_p grad p on the particle
      q_.resize(3 * n);
      in.insert(in.end(), {after.dpdx, after.dpdy, after.dpdz});
      for (std::size_t d = 0; d < 3; ++d) out.emplace_back(q_.data() + d * n, n);
    }
    kernel_.interpolate_fields(in, out);
    if (!model_b) {
      std::vector<double> *force[3] = {&pfx_, &pfy_, &pfz_};
      for (std::size_t d = 0; d < 3; ++d) {
        std::vector<double> &o = *force[d];
        const double *g = q_.data() + d * n;
        for (std::size_t a = 0; a < n; ++a) o[a] = -vol_[a] * g[a];
      }
    } else {
      std::fill(pfx_.begin(), pfx_.end(), 0.0);
      std::fill(pfy_.begin(), pfy_.end(), 0.0);
      std::fill(pfz_.begin(), pfz_.end(), 0.0);
    }
  }
  if (!f_.semi_implicit) return;
  const auto &gr = f_.gas.gravity;
  for (std::size_t a = 0; a < n; ++a) {
    const double bx = model_b ? -vol_[a] * rho_g_ * gr[0] : 0.0,
                 by = model_b ? -vol_[a] * rho_g_ * gr[1] : 0.0,
                 bz = model_b ? -vol_[a] * rho_g_ * gr[2] : 0.0;
    dfx_[a] = coef_[a] * (ux_p_[a] - p.vx[a]) + bx;
    dfy_[a] = coef_[a] * (uy_p_[a] - p.vy[a]) + by;
    dfz_[a] = coef_[a] * (uz_p_[a] - p.vz[a]) + bz;
  }
}

void Exchange::reorder(const std::vector<std::uint32_t> &order) {
  for (auto *v : {&eps_p_, &ux_p_, &uy_p_, &uz_p_, &coef_, &dfx_, &dfy_, &dfz_, &pfx_, &pfy_, &pfz_, &vol_})
    permute(*v, order);
}

void Exchange::add_forces(ParticleStore &p) const {
  const std::size_t n = std::min(p.size(), dfx_.size());
  double *__restrict fx = p.fx.data(), *__restrict fy = p.fy.data(), *__restrict fz = p.fz.data();
  const double *__restrict dx = dfx_.data(), *__restrict dy = dfy_.data(), *__restrict dz = dfz_.data();
  const double *__restrict px = pfx_.data(), *__restrict py = pfy_.data(), *__restrict pz = pfz_.data();
#pragma omp simd
  for (std::size_t a = 0; a < n; ++a) {
    fx[a] += dx[a] + px[a];
    fy[a] += dy[a] + py[a];
    fz[a] += dz[a] + pz[a];
  }
}

// ---- Coupling -------------------------------------------------------------------------
Coupling::Coupling(const Scene &scene, const wb_host *host, Timers &timers, double dt)
    : f_(*scene.fluid),
      every_(scene.fluid->every),
      dt_gas_(dt * scene.fluid->every),
      timers_(timers),
      solver_(std::make_unique<gas::GasSolver>(scene.fluid->gas)),
      ex_(*scene.fluid, *scene.drag, host, timers) {
  t_solve_ = timers_.add("gas.solve");
  const Vec3 &u0 = f_.initial_velocity;
  solver_->initialise(u0[0], u0[1], u0[2]);
  check_interval(scene);
}

Coupling::~Coupling() = default;

// The coupling interval against the time scales of the exchange, from the closure at a
// packed state (eps 0.4, the min_eps guard if higher) and the fastest inlet speed:
//   particle relaxation  tau_p = m / K          (the drag is held for a gas step)
//   gas relaxation       tau_g = rho_g eps V_p / (phi K)   (explicit coupling only)
void Coupling::check_interval(const Scene &scene) {
  const double umax = gas::max_inlet_speed(f_.gas);
  double dmin = HUGE_VAL, rho = HUGE_VAL;
  for (const auto &m : scene.materials) {
    dmin = std::min(dmin, m.diameter);
    rho = std::min(rho, m.density);
  }
  interval_report_ = {{"every", every_}, {"dt_gas", dt_gas_}};
  if (!std::isfinite(dmin) || umax <= 0) return;
  const double eps = std::max(0.4, f_.min_eps), phi = 1 - eps, w = umax / eps;
  const double re = f_.gas.density * eps * dmin * w / f_.gas.viscosity;
  double fh = 0;
  try {
    fh = ex_.f_hat(dmin, eps, w);
  } catch (const std::exception &e) {
    spdlog::warn("fluid.every check skipped: {}", e.what());
    return;
  }
  if (!std::isfinite(fh) || fh <= 0) return;
  const double k = 3 * kPi * f_.gas.viscosity * dmin * eps * fh;
  const double vp = kPi / 6 * dmin * dmin * dmin, m = rho * vp;
  const double tau_p = m / k, tau_g = f_.gas.density * eps * vp / (phi * k);
  interval_report_["particle_relaxation_time"] = tau_p;
  interval_report_["gas_relaxation_time"] = tau_g;
  interval_report_["at"] = {{"eps", eps}, {"slip", w}, {"re", re}, {"diameter", dmin}};
  if (dt_gas_ > f_.max_drag_relaxation * tau_p)
    spdlog::warn(
        "fluid.every = {}: the gas step {:.3g} s exceeds {} x the particle relaxation time {:.3g} s at eps "
        "{}, "
        "slip {:.3g} m/s: the max_drag_relaxation guard will clip the drag (counted in summary.json)",
        every_, dt_gas_, f_.max_drag_relaxation, tau_p, eps, w);
  if (!f_.semi_implicit && dt_gas_ > tau_g)
    spdlog::warn(
        "fluid.every = {} with explicit coupling: the gas step {:.3g} s exceeds the gas relaxation time "
        "{:.3g} s of a packed bed (rho_g eps V_p / (phi K)); the explicit exchange is unstable there: use "
        "\"coupling\": \"semi_implicit\" or every <= {}",
        every_, dt_gas_, tau_g, std::max(1, static_cast<int>(tau_g / (dt_gas_ / every_))));
}

void Coupling::update(const ParticleStore &p, std::uint64_t step, BatchObserver *shadow) {
  const std::span<const double> eps = ex_.void_fraction(p);
  solver_->set_void_fraction(eps);
  const gas::GasSolver &g = *solver_;
  ex_.exchange(p, GasFields{g.ux(), g.uy(), g.uz(), g.dpdx(), g.dpdy(), g.dpdz()}, dt_gas_);
  if (shadow) ex_.observe_batches(p, dt_gas_, *shadow);  // reads the exchange's inputs only
  solver_->set_exchange(ex_.k(), ex_.sx(), ex_.sy(), ex_.sz());
  gas::StepReport r;
  {
    ScopedTimer tm(timers_, t_solve_, g.n_cells());
    try {
      // scheduled inlets at the time this gas step ends (DEM step `step` is at step * dt)
      solver_->set_inlet_time((static_cast<double>(step) + every_) * (dt_gas_ / every_));
      r = solver_->advance(dt_gas_);
    } catch (const SolverError &e) {
      throw SolverError(std::string(e.what()) + " (gas step at DEM step " + std::to_string(step) + ")");
    } catch (const NonFiniteError &e) {
      throw NonFiniteError(std::string(e.what()) + " (gas step at DEM step " + std::to_string(step) + ")");
    }
  }
  ex_.forces(p, GasFields{g.ux(), g.uy(), g.uz(), g.dpdx(), g.dpdy(), g.dpdz()});
  ++gas_steps_;
  iterations_total_ += r.iterations;
  iterations_max_ = std::max(iterations_max_, r.iterations);
  residual_max_ = std::max(residual_max_, r.residual);
  divergence_max_ = std::max(divergence_max_, r.max_divergence);
  cfl_max_ = std::max(cfl_max_, r.cfl);
  if (r.cfl > 1 && !cfl_warned_) {
    cfl_warned_ = true;
    spdlog::warn(
        "gas CFL {:.3g} > 1 at DEM step {} (every = {}): the convection loses accuracy; "
        "a smaller fluid.every or time.dt restores it",
        r.cfl, step, every_);
  }
}

void Coupling::fill_view(wb_state_view &v) const {
  const gas::GasSolver &g = *solver_;
  const Grid grid = Grid::of(f_.gas);
  v.has_gas = 1;
  for (std::size_t k = 0; k < 3; ++k) {
    v.gas_cells[k] = static_cast<std::size_t>(grid.n[k]);
    v.gas_lo[k] = grid.lo[k];
    v.gas_dx[k] = grid.dx[k];
  }
  v.gas_density = f_.gas.density;
  v.gas_viscosity = f_.gas.viscosity;
  v.gas_eps = g.eps().data();
  v.gas_p = g.p().data();
  v.gas_ux = g.ux().data();
  v.gas_uy = g.uy().data();
  v.gas_uz = g.uz().data();
  // per particle: only once the first coupling ran for the current particle count
  if (ex_.drag_x().size() == v.n) {
    v.drag_fx = ex_.drag_x().data();
    v.drag_fy = ex_.drag_y().data();
    v.drag_fz = ex_.drag_z().data();
    v.pgrad_fx = ex_.pgrad_x().data();
    v.pgrad_fy = ex_.pgrad_y().data();
    v.pgrad_fz = ex_.pgrad_z().data();
    v.particle_eps = ex_.particle_eps().data();
  }
}

nlohmann::json Coupling::summary() const {
  const GuardCounts &gc = ex_.guards();
  nlohmann::json s;
  s["gas_steps"] = gas_steps_;
  s["drag_model"] = ex_.drag_label();
  s["pressure_iterations_mean"] =
      gas_steps_ ? static_cast<double>(iterations_total_) / static_cast<double>(gas_steps_) : 0.0;
  s["pressure_iterations_max"] = iterations_max_;
  s["pressure_residual_max"] = residual_max_;
  s["divergence_max"] = divergence_max_;
  s["cfl_max"] = cfl_max_;
  s["interval"] = interval_report_;
  s["kernel_weights"] = ex_.kernel().entries();
  s["guards"] = {{"min_eps",
                  {{"value", f_.min_eps},
                   {"cells_raised", gc.eps_cells_raised},
                   {"solid_volume_removed_m3", gc.eps_volume_removed},
                   {"max_share_of_solid_volume", gc.eps_volume_max_fraction}}},
                 {"max_drag_relaxation",
                  {{"value", f_.max_drag_relaxation},
                   {"particles_clipped", gc.drag_clipped},
                   {"drag_removed_N", gc.drag_force_removed},
                   {"max_share_removed", gc.drag_max_fraction}}}};
  return s;
}

}  // namespace wetbed::coupling
