// Checkpoints of the coupling (coupling.hpp): everything it keeps from one gas step to the
// next that is not a function of the scene. Kept apart from coupling.cpp so the numerics
// there can change without touching the checkpoint layout.
//
// Saved: the gas solver (GasSolver::save_state: face velocities, pressure and its last
// increment, eps and eps_old, exchange terms, step count, the lagged preconditioner's
// source matrix and the iteration count that decides its refresh), the per-particle arrays
// of the exchange (the drag and pressure-gradient forces held on the particles between
// gas steps when every > 1, and the gas fraction the state view shows), the cell fields,
// the guard counts and the running sums of summary.json "fluid". Not saved: the kernel
// weights (rebuilt from the positions at the start of every gas step) and batch scratch.
#include <wetbed/kernel/checkpoint.hpp>
#include <wetbed/kernel/coupling.hpp>

#include <cmath>

namespace wetbed::coupling {

void Exchange::save_state(ckpt::Writer &w) const {
  // the same per-particle list that reorder() keeps in step with the particle store
  for (const auto *v :
       {&eps_p_, &ux_p_, &uy_p_, &uz_p_, &coef_, &dfx_, &dfy_, &dfz_, &pfx_, &pfy_, &pfz_, &vol_})
    w.vec(*v);
  for (const auto *v : {&solid_, &eps_c_, &k_, &sx_, &sy_, &sz_}) w.vec(*v);
  w.pod(guards_);
}

void Exchange::load_state(ckpt::Reader &r, std::size_t particles) {
  for (auto *v : {&eps_p_, &ux_p_, &uy_p_, &uz_p_, &coef_, &dfx_, &dfy_, &dfz_, &pfx_, &pfy_, &pfz_, &vol_}) {
    *v = r.vec<double>();
    // empty before the first gas step, one value per particle after it
    if (!v->empty() && v->size() != particles)
      r.fail("a per-particle coupling array does not match the particles");
    for (double x : *v)
      if (!std::isfinite(x)) r.fail("a per-particle coupling array holds a non-finite value");
  }
  for (auto *v : {&solid_, &eps_c_, &k_, &sx_, &sy_, &sz_}) {
    *v = r.vec<double>();
    if (v->size() != g_.cells()) r.fail("a coupling cell field does not match the gas grid");
    for (double x : *v)
      if (!std::isfinite(x)) r.fail("a coupling cell field holds a non-finite value");
  }
  guards_ = r.pod<GuardCounts>();
}

std::string Coupling::save_state() const {
  ckpt::Writer w;
  w.str(solver_->save_state());
  ex_.save_state(w);
  w.pod<std::uint64_t>(gas_steps_);
  w.pod<std::int64_t>(iterations_total_);
  w.pod<std::int32_t>(iterations_max_);
  for (double v : {residual_max_, divergence_max_, cfl_max_}) w.pod(v);
  w.pod<std::uint8_t>(cfl_warned_ ? 1 : 0);
  return w.take();
}

void Coupling::load_state(const std::string &bytes, std::size_t particles) {
  ckpt::Reader r(bytes, "fluid");
  const std::string gas = r.str();
  try {
    solver_->load_state(gas);
  } catch (const std::exception &e) {
    r.fail(e.what());
  }
  ex_.load_state(r, particles);
  gas_steps_ = r.pod<std::uint64_t>();
  iterations_total_ = r.pod<std::int64_t>();
  iterations_max_ = r.pod<std::int32_t>();
  for (double *v : {&residual_max_, &divergence_max_, &cfl_max_}) *v = r.pod<double>();
  cfl_warned_ = r.pod<std::uint8_t>() != 0;
  r.expect_done();
}

}  // namespace wetbed::coupling
