// The state view plugins' analysis stages read (make_view), the per-particle force split
// it may carry, and the analysis schedule (run_analysis).
#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/simulation.hpp>

#include "engine/scratch.hpp"

#include <cmath>

namespace wetbed {

// Per-particle force by origin from the pairs of the last evaluation (sampling steps of
// a model that declared WB_VIEW_FORCE_SPLIT): the cohesion stage's part and the rest.
void Simulation::fill_force_split() {
  const std::size_t n = p_.size();
  split_c_.assign(3 * n, 0.0);
  split_w_.assign(3 * n, 0.0);
  for (auto &sp : scratch_) {
    const ThreadScratch &S = *sp;
    for (std::size_t q = 0; q < S.vnx.size(); ++q) {
      const double nx = S.vnx[q], ny = S.vny[q], nz = S.vnz[q];
      const double fnc = wet_ ? S.vfnc[q] : 0.0;
      const double cx = wet_ ? -fnc * nx + S.vftcx[q] : 0.0, cy = wet_ ? -fnc * ny + S.vftcy[q] : 0.0,
                   cz = wet_ ? -fnc * nz + S.vftcz[q] : 0.0;
      const double fn = S.vfn[q];
      const double tx = -fn * nx + S.vftx[q] - cx, ty = -fn * ny + S.vfty[q] - cy,
                   tz = -fn * nz + S.vftz[q] - cz;
      const std::uint32_t a = S.vi[q];
      // columns x | y | z, n each
      split_c_[a] += tx;
      split_c_[n + a] += ty;
      split_c_[2 * n + a] += tz;
      split_w_[a] += cx;
      split_w_[n + a] += cy;
      split_w_[2 * n + a] += cz;
      if (!S.vw[q]) {
        const std::uint32_t b = S.vj[q];
        split_c_[b] -= tx;
        split_c_[n + b] -= ty;
        split_c_[2 * n + b] -= tz;
        split_w_[b] -= cx;
        split_w_[n + b] -= cy;
        split_w_[2 * n + b] -= cz;
      }
    }
  }
}

wb_state_view Simulation::make_view(bool final_call) {
  wb_state_view v{};
  v.time = time_;
  v.dt = dt_;
  v.step = step_;
  v.n = p_.size();
  v.id = p_.id.data();
  v.x = p_.x.data();
  v.y = p_.y.data();
  v.z = p_.z.data();
  v.vx = p_.vx.data();
  v.vy = p_.vy.data();
  v.vz = p_.vz.data();
  v.wx = p_.wx.data();
  v.wy = p_.wy.data();
  v.wz = p_.wz.data();
  v.fx = p_.fx.data();
  v.fy = p_.fy.data();
  v.fz = p_.fz.data();
  v.radius = p_.radius.data();
  v.mass = p_.mass.data();
  v.inertia = p_.inertia.data();
  v.set = p_.set.data();
  v.gravity[0] = gx_;
  v.gravity[1] = gy_;
  v.gravity[2] = gz_;
  for (int d = 0; d < 3; ++d) {
    v.domain_lo[d] = scene_.domain.lo[static_cast<std::size_t>(d)];
    v.domain_hi[d] = scene_.domain.hi[static_cast<std::size_t>(d)];
  }
  v.n_walls = wall_views_.size();
  v.walls = wall_views_.data();
  v.n_pairs = view_pi_.size();
  v.pair_i = view_pi_.data();
  v.pair_j = view_pj_.data();
  v.pair_is_wall = view_wall_.data();
  v.pair_gap = view_gap_.data();
  v.pair_fn = view_fn_.data();
  v.elastic_energy = elastic_energy_;
  v.work_external = work_external_;
  v.removed = removed_;
  timers_.fill_views(view_timings_);
  v.n_timings = view_timings_.size();
  v.timings = view_timings_.data();
  v.final_call = final_call ? 1 : 0;
  if (coupling_) coupling_->fill_view(v);
  if (wet_) {
    const LiquidTotals lt = liquid_totals();
    v.liquid = p_.liquid.data();
    v.pair_bridge_volume = view_bv_.size() == v.n_pairs ? view_bv_.data() : nullptr;
    v.pair_fn_cohesion = view_fnc_.size() == v.n_pairs ? view_fnc_.data() : nullptr;
    v.n_bridges = lt.bridges_pp + lt.bridges_pw;
    v.liquid_in_films = lt.films;
    v.liquid_in_bridges = lt.bridges;
    v.liquid_removed = lt.removed;
    v.liquid_initial = lt.initial;
  }
  if (want_split_ && split_c_.size() == 3 * v.n) {
    v.contact_fx = split_c_.data();
    v.contact_fy = split_c_.data() + v.n;
    v.contact_fz = split_c_.data() + 2 * v.n;
    v.cohesion_fx = split_w_.data();
    v.cohesion_fy = split_w_.data() + v.n;
    v.cohesion_fz = split_w_.data() + 2 * v.n;
  }
  return v;
}

void Simulation::run_analysis(bool final_call) {
  for (AnalysisStage &a : analysis_) {
    if (!final_call && time_ < a.next - 0.5 * dt_) continue;
    const auto t0 = Timers::clock::now();
    wb_state_view v = make_view(final_call);
    v.wall_seconds = wall_seconds_;
    const char *obs = a.instance->analyze(v, a.name, static_cast<std::int64_t>(step_));
    if (obs) a.observables = obs;
    if (a.every > 0) {
      // next sample time on the grid start + k * every, strictly after now
      const double k = std::floor((time_ - a.start + 0.5 * dt_) / a.every) + 1;
      a.next = a.start + k * a.every;
    } else {
      a.next = time_;
    }
    timers_.record(a.timer, seconds_since(t0), v.n);
  }
}

}  // namespace wetbed
