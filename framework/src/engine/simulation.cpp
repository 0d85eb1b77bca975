#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/insertion.hpp>
#include <wetbed/kernel/simulation.hpp>

#include "core/parallel.hpp"
#include "scene/scene_check.hpp"
#include "engine/shadow.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

namespace wetbed {

namespace {
constexpr std::size_t kBatch = 1024;  // pairs per plugin call
// steps between re-balancing the thread ranges by their pairs in range (also at rebuilds)
constexpr std::uint64_t kRebalanceEvery = 500;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Timers::clock::time_point t0) {
  return std::chrono::duration<double>(Timers::clock::now() - t0).count();
}
}  // namespace

// A bridge that forms or ruptures in a pair pass: recorded per range while the threads
// run, applied after the pass in range order (deterministic, no two threads move liquid).
struct BridgeEvent {
  std::uint32_t slot, a, b;  // pair slot in the list, particle, partner (or wall)
  double volume;             // rupture: the bridge's liquid
};

// Per-range batch buffers, force accumulators and stage timings (one range per thread).
struct Simulation::ThreadScratch {
  std::vector<std::uint32_t> i, j, slot;
  std::vector<double> gap, nx, ny, nz, vn, vtx, vty, vtz, wrx, wry, wrz, rad_i, rad_j, r_eff,
      m_eff, hist, fn, ftx, fty, ftz, tqx, tqy, tqz, e_el;
  // liquid bridges (wet pass only): bridge volume, rupture distance, films, and the
  // cohesion stage's part of fn/ft on sampling steps
  std::vector<double> bv, brd, li, lj, fn0, ftx0, fty0, ftz0;
  std::vector<BridgeEvent> forms, rupts;
  // this range's force and torque accumulators (unused with a single range, which
  // writes the particles directly); summed into the particles by the owner threads
  std::vector<double> fx, fy, fz, tx, ty, tz;
  std::size_t touched_lo = 0, touched_hi = 0;  // window of particle indices written
  std::vector<double> stage_seconds;
  std::vector<std::uint64_t> stage_items, stage_calls;
  double kernel_seconds = 0;
  std::uint64_t kernel_items = 0;
  double elastic = 0;
  // active pairs for analysis views (sampling steps only)
  std::vector<std::uint32_t> vi, vj;
  std::vector<std::uint8_t> vw;
  std::vector<double> vgap, vfn;
  std::vector<std::uint32_t> vslot;                          // wet
  std::vector<double> vfnc, vnx, vny, vnz, vftx, vfty, vftz, vftcx, vftcy, vftcz;  // split
  shadow::PairColumns shadow;  // bridged pairs' inputs, shadow sample steps only
  std::exception_ptr error;  // exceptions must not leave an OpenMP region

  void reserve(std::size_t hist_stride, std::size_t nstages) {
    for (auto *v : {&i, &j, &slot}) v->resize(kBatch);
    for (auto *v : {&gap, &nx, &ny, &nz, &vn, &vtx, &vty, &vtz, &wrx, &wry, &wrz, &rad_i,
                    &rad_j, &r_eff, &m_eff, &fn, &ftx, &fty, &ftz, &tqx, &tqy, &tqz, &e_el})
      v->resize(kBatch);
    for (auto *v : {&bv, &brd, &li, &lj, &fn0, &ftx0, &fty0, &ftz0}) v->resize(kBatch);
    hist.resize(kBatch * std::max<std::size_t>(hist_stride, 1));
    stage_seconds.assign(nstages, 0);
    stage_items.assign(nstages, 0);
    stage_calls.assign(nstages, 0);
  }
};

Simulation::Simulation(const Scene &scene, OutputDir *out, const RunOptions &opt)
    : scene_(scene), out_(out), opt_(opt) {
  nthreads_ = opt.threads > 0 ? opt.threads : omp_get_max_threads();
  omp_set_num_threads(nthreads_);
  dt_ = scene.dt;
  gx_ = scene.gravity[0];
  gy_ = scene.gravity[1];
  gz_ = scene.gravity[2];

  // walls: contact walls and outlet faces
  for (const Wall &w : scene.walls) {
    PlaneWall pw{w.point[0], w.point[1], w.point[2], w.normal[0], w.normal[1], w.normal[2]};
    wb_wall_view v{};
    v.name = w.name.c_str();
    for (int d = 0; d < 3; ++d) {
      v.point[d] = w.point[static_cast<std::size_t>(d)];
      v.normal[d] = w.normal[static_cast<std::size_t>(d)];
    }
    v.friction = w.friction ? *w.friction : kNaN;
    v.is_outlet = w.outlet ? 1 : 0;
    wall_views_.push_back(v);
    if (w.outlet) {
      any_outlet_ = true;
      outlets_.push_back(pw);
    } else {
      walls_.push_back(pw);
      wall_names_.push_back(w.name);
      wall_friction_.push_back(v.friction);
    }
  }

  // pair stages in pipeline order; absent effects are simply not built
  const wb_host *host = out ? out->host() : null_host();
  auto add_stage = [&](const std::optional<ModelChoice> &mc, const char *name) {
    if (!mc) return;
    PairStage st;
    st.name = name;
    st.instance = std::make_unique<ModelInstance>(*mc->model, mc->params, host);
    st.hist_offset = hist_stride_;
    hist_stride_ += st.instance->desc().history_slots;
    if (st.instance->desc().fields_read & WB_FIELD_ROLLING_VELOCITY) need_roll_ = true;
    if (st.instance->desc().fields_read & WB_FIELD_LIQUID) need_films_ = true;
    if (mc->model->desc->stage == WB_STAGE_COHESION) cohesion_stage_ = static_cast<int>(stages_.size());
    st.timer = timers_.add(name);
    stages_.push_back(std::move(st));
  };
  t_neigh_ = timers_.add("neighbour");
  t_pairs_ = timers_.add("pairs.kernel");
  add_stage(scene.contact_normal, "contact.normal");
  add_stage(scene.cohesion, "cohesion");
  add_stage(scene.contact_tangential, "contact.tangential");
  add_stage(scene.rolling, "rolling");
  if (scene.cohesion) {
    // the kernel's slot, after the models' own: the bridge volume of the pair
    wet_ = true;
    liquid_ = scene.liquid;
    bridge_slot_ = hist_stride_;
    hist_stride_ += 1;
  }
  if (!scene.body_forces.empty()) t_body_ = timers_.add("body_forces");
  if (scene.checkpoint) {
    t_checkpoint_ = timers_.add("checkpoint");
    next_checkpoint_ = scene.checkpoint->every;
  }
  t_integrate_ = timers_.add("integrate");
  for (const ModelChoice &mc : scene.analysis) {
    AnalysisStage a;
    a.name = "analysis." + mc.name;
    a.instance = std::make_unique<ModelInstance>(*mc.model, mc.params, host);
    a.start = mc.start;
    a.every = mc.every;
    a.next = mc.start;
    a.timer = timers_.add(a.name);
    if (mc.model->desc->fields_read & WB_VIEW_FORCE_SPLIT) want_split_ = true;
    analysis_.push_back(std::move(a));
  }

  insert_particles(scene, walls_, p_);

  double range = 0, rmax = 0, rmin = std::numeric_limits<double>::infinity(), film_max = 0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    rmax = std::max(rmax, p_.radius[k]);
    rmin = std::min(rmin, p_.radius[k]);
  }
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    const wb_model_desc &d = stages_[s].instance->desc();
    if (static_cast<int>(s) == cohesion_stage_ && d.bridge_range) continue;  // below
    if (d.interaction_range) range = std::max(range, d.interaction_range(stages_[s].instance->self(), rmax, rmax));
  }
  contact_range_ = range;
  if (wet_) {
    p_.enable_liquid();
    for (std::uint32_t a = 0; a < p_.size(); ++a) {
      p_.liquid[a] = film0(a);
      liquid_initial_ += p_.liquid[a];
      film_max = std::max(film_max, p_.liquid[a]);
    }
    // The largest bridge the liquid allows (a bridge takes at most share * L0 from each
    // particle, or the fixed volume), at the radii that give the longest reach.
    const bool fixed = liquid_.split == LiquidSpec::Split::Fixed;
    const double v_pp = fixed ? liquid_.bridge_volume : 2 * liquid_.share * film_max;
    const double v_pw = fixed ? liquid_.bridge_volume : liquid_.share * film_max;
    const PairStage &co = stages_[static_cast<std::size_t>(cohesion_stage_)];
    if (co.instance->desc().bridge_range && p_.size() > 0) {
      auto reach = co.instance->desc().bridge_range;
      void *self = co.instance->self();
      for (double r1 : {rmin, rmax}) {
        for (double r2 : {rmin, rmax}) range = std::max(range, reach(self, r1, r2, v_pp));
        range = std::max(range, reach(self, r1, 0.0, v_pw));
      }
      if (!std::isfinite(range))
        throw PluginError("cohesion model " + co.instance->label() +
                          " returned a non-finite bridge_range for the bridge volume " +
                          std::to_string(v_pp) + " m^3");
    }
  }
  NeighbourSettings ns;
  ns.skin = scene.skin;
  ns.range = range;
  ns.max_radius = rmax;
  ns.wet = wet_;
  ns.near_range = contact_range_;
  ns.bridge_slot = bridge_slot_;
  for (int d = 0; d < 3; ++d) {
    ns.lo[d] = scene.domain.lo[static_cast<std::size_t>(d)];
    ns.hi[d] = scene.domain.hi[static_cast<std::size_t>(d)];
  }
  nl_.configure(ns, hist_stride_, hist_stride_);
  {
    std::vector<std::uint32_t> order;
    if (scene.sort_every > 0) order = nl_.cell_order(p_);
    if (!order.empty()) p_.reorder(order);
    nl_.build(p_, walls_, nullptr);
  }
  // one range of particles per thread, for the pair loop and the integrator alike, so
  // that a thread keeps working on the same memory
  nranges_ = nthreads_;
  ranges_ = nl_.balanced_ranges(nranges_);
  scratch_.resize(static_cast<std::size_t>(nranges_));
  for (auto &s : scratch_) {
    s = std::make_unique<ThreadScratch>();
    s->reserve(hist_stride_, stages_.size());
  }
  // the t = 0 samples see the pairs (and elastic energy) of this first evaluation
  for (const AnalysisStage &a : analysis_) want_pairs_in_view_ |= a.next <= 0.5 * dt_;
  if (scene.fluid) coupling_ = std::make_unique<coupling::Coupling>(scene, host, timers_, dt_);
  if (scene.shadow)
    shadow_ = std::make_unique<shadow::Shadow>(
        *scene.shadow, cohesion_stage_ >= 0 ? stages_[static_cast<std::size_t>(cohesion_stage_)].instance.get() : nullptr,
        host, timers_);
  check_time_step();  // after the coupling: its time scales are limits too
  compute_forces();
  check_finite();
}

Simulation::~Simulation() = default;

namespace {
// Gas CFL of one gas step at which the check stops a run (detail::kMaxGasCfl, the scene
// check's bound): the momentum predictor is implicit (upwind convection linearised about
// the old velocity), so no CFL makes it unstable; the jet's transport is smeared and
// lagged as the CFL grows. Measured on configs/demo/spout_demo.json by raising
// fluid.every (README "Start-up time-step check").
constexpr double kGasCflLimit = detail::kMaxGasCfl;

// The coupling's entries of time_step.limits, each as dt_limit = time_scale / steps_wanted
// for the DEM step (the gas steps every fluid.every DEM steps: dt_gas = every * dt):
//   gas_cfl              dt_gas <= kGasCflLimit * dx_min / u_max (fastest prescribed gas
//                        speed, superficial, against the smallest cell);
//   particle_relaxation  dt_gas <= max_drag_relaxation * tau_p, tau_p = m_p / K at the
//                        packed state (smallest particle, eps = max(0.4, min_eps), slip
//                        u_max / eps: the shortest the scene can make). The drag is held on
//                        the particle for a gas step, explicit in v_p in both coupling
//                        modes; beyond this the max_drag_relaxation guard clips the drag.
//   gas_relaxation       explicit coupling only: dt_gas <= tau_g = rho_g eps V_p / (phi K).
//                        The explicit exchange multiplies a packed cell's slip by
//                        1 - dt_gas (1/tau_g + 1/tau_p) per gas step (unstable past 2);
//                        semi-implicit coupling makes the gas side implicit (factor
//                        (1 - dt_gas/tau_p) / (1 + dt_gas/tau_g)) and lifts this limit.
nlohmann::json coupling_limits(const Scene &scene, const coupling::Coupling &c, double dt) {
  const FluidScene &f = *scene.fluid;
  nlohmann::json limits = nlohmann::json::array();
  auto add = [&](const char *model, double time_scale, double steps, const std::string &rule) {
    if (!(time_scale > 0) || !std::isfinite(time_scale)) return;
    limits.push_back({{"stage", "fluid"}, {"model", model}, {"time_scale", time_scale}, {"steps_wanted", steps},
                      {"dt_limit", time_scale / steps}, {"rule", rule}});
  };
  const double cfl = detail::fluid_cfl(f, dt), every = static_cast<double>(f.every);
  // time scale: the time the fastest gas takes to cross the smallest cell
  if (cfl > 0)
    add("gas_cfl", every * dt / cfl, every / kGasCflLimit,
        "gas CFL u_max * every * dt / dx_min <= " + nlohmann::json(kGasCflLimit).dump() + " (now " +
            nlohmann::json(cfl).dump() + "); lower fluid.every");
  const nlohmann::json iv = c.summary().at("interval");
  if (iv.contains("particle_relaxation_time"))
    add("particle_relaxation", f.max_drag_relaxation * iv.at("particle_relaxation_time").get<double>(), every,
        "every * dt <= max_drag_relaxation * tau_p (the particle relaxation time m_p/K at eps " +
            iv.at("at").at("eps").dump() + "); lower fluid.every");
  if (!f.semi_implicit && iv.contains("gas_relaxation_time"))
    add("gas_relaxation", iv.at("gas_relaxation_time").get<double>(), every,
        "explicit coupling: every * dt <= tau_g (the gas relaxation time of a packed cell); use "
        "\"coupling\": \"semi_implicit\" or lower fluid.every");
  return limits;
}
}  // namespace

// The step limits of the loaded models, in the log and summary.json "time_step"; dt over
// the smallest is an InputError (exit 2) unless the scene sets time.allow_unstable.
// Every entry of "limits" has stage, model, time_scale, steps_wanted and dt_limit; the
// coupling's (coupling_limits) also say their rule.
void Simulation::check_time_step() {
  double mmin = std::numeric_limits<double>::infinity(), rmin = mmin;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    mmin = std::min(mmin, p_.mass[k]);
    rmin = std::min(rmin, p_.radius[k]);
  }
  dt_report_ = nlohmann::json::object();
  dt_report_["dt"] = dt_;
  nlohmann::json limits = nlohmann::json::array();
  if (p_.size() > 0) {
    for (const PairStage &st : stages_) {
      const auto &d = st.instance->desc();
      if (!d.time_scale) continue;
      double steps = 1;
      const double ts = d.time_scale(st.instance->self(), mmin, rmin, &steps);
      if (!(ts > 0) || !std::isfinite(ts)) continue;
      const double lim = ts / std::max(steps, 1.0);
      limits.push_back({{"stage", st.name}, {"model", st.instance->label()}, {"time_scale", ts},
                        {"steps_wanted", steps}, {"dt_limit", lim}});
    }
  }
  if (coupling_)
    for (auto &l : coupling_limits(scene_, *coupling_, dt_)) limits.push_back(std::move(l));
  dt_report_["limits"] = limits;
  const nlohmann::json *best = nullptr;
  for (const auto &l : limits)
    if (!best || l["dt_limit"].get<double>() < (*best)["dt_limit"].get<double>()) best = &l;
  dt_report_["allow_unstable"] = scene_.allow_unstable;
  if (best) {
    const double lim = (*best)["dt_limit"].get<double>();
    const std::string who = (*best)["stage"].get<std::string>() + " " + (*best)["model"].get<std::string>();
    dt_report_["dt_limit"] = lim;
    dt_report_["dt_over_limit"] = dt_ / lim;
    dt_report_["limited_by"] = who;
    dt_report_["within_limit"] = dt_ <= lim;
    std::ostringstream m;
    m << "time step " << dt_ << " s exceeds the step limit " << lim << " s of " << who
      << " (time scale " << (*best)["time_scale"].get<double>() << " s / "
      << (*best)["steps_wanted"].get<double>() << " steps) by " << dt_ / lim << "x";
    if (best->contains("rule")) m << " [" << (*best)["rule"].get<std::string>() << "]";
    if (dt_ <= lim) {
      spdlog::info("time step {:.3g} s = {:.3f} of the limit {:.3g} s ({})", dt_, dt_ / lim, lim, who);
    } else if (scene_.allow_unstable) {
      spdlog::warn("{}; running anyway (time.allow_unstable is true)", m.str());
    } else {
      spdlog::error("{}", m.str());
      throw InputError({Issue{"time.dt", nlohmann::json(dt_).dump(),
                              m.str() + "; lower time.dt to at most " + nlohmann::json(lim).dump() +
                                  " s, or set time.allow_unstable: true to run anyway"}});
    }
  }
}

// ---- pair pass -----------------------------------------------------------------------
namespace {
// Copies a few doubles (history slots): a plain loop beats a memmove call here.
// (GCC would turn the plain loop into a memcpy call.)
[[gnu::always_inline]] inline void copy_slots(const double *__restrict from, double *__restrict to,
                                              std::size_t k) {
  switch (k) {
    case 0: return;
    case 3: to[0] = from[0]; to[1] = from[1]; to[2] = from[2]; return;
    case 4: for (int s = 0; s < 4; ++s) to[s] = from[s]; return;  // 3 + a bridge slot
    case 6: for (int s = 0; s < 6; ++s) to[s] = from[s]; return;
    case 7: for (int s = 0; s < 7; ++s) to[s] = from[s]; return;
    default: std::memcpy(to, from, k * sizeof(double));
  }
}
// History of a candidate pair times 1 (in range) or 0 (out of range: it loses its
// history), without a branch.
inline void scale_slots(double *__restrict h, std::size_t k, double m) {
  if (k == 3) {
    h[0] *= m;
    h[1] *= m;
    h[2] *= m;
  } else if (k == 4) {
    h[0] *= m;
    h[1] *= m;
    h[2] *= m;
    h[3] *= m;
  } else {
    for (std::size_t s = 0; s < k; ++s) h[s] *= m;
  }
}
}  // namespace

void Simulation::pair_pass(bool walls, bool diagnose) {
  // The common history layouts (3 tangential slots dry, + the bridge volume wet) get a
  // compile-time stride: the candidate loop then has no stride dispatch per pair.
  if (wet_) {
    const bool common = hist_stride_ == 4;
    if (walls)
      need_roll_ ? pair_pass_t<true, true, true, 0>(diagnose)
      : common   ? pair_pass_t<true, false, true, 4>(diagnose)
                 : pair_pass_t<true, false, true, 0>(diagnose);
    else
      need_roll_ ? pair_pass_t<false, true, true, 0>(diagnose)
      : common   ? pair_pass_t<false, false, true, 4>(diagnose)
                 : pair_pass_t<false, false, true, 0>(diagnose);
    if (!diagnose) apply_bridge_events(walls);
    return;
  }
  const bool common = hist_stride_ == 3;
  if (walls)
    need_roll_ ? pair_pass_t<true, true, false, 0>(diagnose)
    : common   ? pair_pass_t<true, false, false, 3>(diagnose)
               : pair_pass_t<true, false, false, 0>(diagnose);
  else
    need_roll_ ? pair_pass_t<false, true, false, 0>(diagnose)
    : common   ? pair_pass_t<false, false, false, 3>(diagnose)
               : pair_pass_t<false, false, false, 0>(diagnose);
}

// The pair loop, compiled once per (walls, rolling, wet) combination so that none of
// these choices is a per-pair branch; the dry pass has no liquid code at all. kStride:
// the history stride when it is a common one (3 dry, 4 wet), 0 for any other (run time).
template <bool walls, bool roll, bool wet, std::size_t kStride>
void Simulation::pair_pass_t(bool diagnose) {
  PairRows &rows = walls ? nl_.wall_pairs() : nl_.particle_pairs();
  const std::size_t n = p_.size();
  const std::size_t hist_stride = hist_stride_;
  const double range_pass = nl_.settings().range;
  const bool want_energy = want_pairs_in_view_;
  const bool want_view = want_pairs_in_view_;
  const bool want_split = want_pairs_in_view_ && want_split_;
  const std::size_t boff_pass = bridge_slot_;
  const double crange_pass = contact_range_;  // wet: pairs without a bridge are in range below it
  const int co_stage = cohesion_stage_;
  const bool films = need_films_;
  const bool shadow_capture = shadow_capture_;
  ParticleStore &P = p_;
  const PlaneWall *__restrict W = walls_.data();

  // Range t of the static partition writes its forces into buffer t (a single range
  // straight into the particles): the result depends on the number of ranges, not on
  // which thread ran them or in which order, so it is deterministic for a given --threads.
  auto process = [&](int t) {
    ThreadScratch &S = *scratch_[static_cast<std::size_t>(t)];
    // locals, not the enclosing frame's captures: the candidate loop keeps them in
    // registers instead of reloading them through the closure every pair
    const std::size_t stride = kStride ? kStride : hist_stride;
    const double range = range_pass, crange = crange_pass;
    const std::size_t boff = boff_pass;
    S.error = nullptr;
    if constexpr (wet) {
      S.forms.clear();
      S.rupts.clear();
    }
    try {
      const auto t0 = Timers::clock::now();
      double stage_time = 0;
      const std::size_t rb = ranges_[static_cast<std::size_t>(t)];
      const std::size_t re = ranges_[static_cast<std::size_t>(t) + 1];
      double *__restrict fx = nranges_ == 1 ? P.fx.data() : S.fx.data();
      double *__restrict fy = nranges_ == 1 ? P.fy.data() : S.fy.data();
      double *__restrict fz = nranges_ == 1 ? P.fz.data() : S.fz.data();
      double *__restrict tx = nranges_ == 1 ? P.tx.data() : S.tx.data();
      double *__restrict ty = nranges_ == 1 ? P.ty.data() : S.ty.data();
      double *__restrict tz = nranges_ == 1 ? P.tz.data() : S.tz.data();
      const double *__restrict x = P.x.data(), *__restrict y = P.y.data(), *__restrict z = P.z.data();
      const double *__restrict vx = P.vx.data(), *__restrict vy = P.vy.data(), *__restrict vz = P.vz.data();
      const double *__restrict wx = P.wx.data(), *__restrict wy = P.wy.data(), *__restrict wz = P.wz.data();
      const double *__restrict rad = P.radius.data(), *__restrict mass = P.mass.data();
      const std::uint32_t *__restrict rowp = rows.row.data();
      const std::uint32_t *__restrict col = rows.col.data();
      const double *__restrict pmeff = rows.m_eff.data(), *__restrict preff = rows.r_eff.data();
      double *__restrict lhist = rows.hist.data();
      // batch columns
      std::uint32_t *__restrict bi = S.i.data(), *__restrict bj = S.j.data(), *__restrict bslot = S.slot.data();
      double *__restrict bgap = S.gap.data(), *__restrict bnx = S.nx.data(), *__restrict bny = S.ny.data(),
                         *__restrict bnz = S.nz.data(), *__restrict bvn = S.vn.data(),
                         *__restrict bvtx = S.vtx.data(), *__restrict bvty = S.vty.data(),
                         *__restrict bvtz = S.vtz.data(), *__restrict bwrx = S.wrx.data(),
                         *__restrict bwry = S.wry.data(), *__restrict bwrz = S.wrz.data(),
                         *__restrict bri = S.rad_i.data(), *__restrict brj = S.rad_j.data(),
                         *__restrict breff = S.r_eff.data(), *__restrict bmeff = S.m_eff.data(),
                         *__restrict bhist = S.hist.data(), *__restrict bfn = S.fn.data(),
                         *__restrict bftx = S.ftx.data(), *__restrict bfty = S.fty.data(),
                         *__restrict bftz = S.ftz.data(), *__restrict btqx = S.tqx.data(),
                         *__restrict btqy = S.tqy.data(), *__restrict btqz = S.tqz.data(),
                         *__restrict bel = S.e_el.data();
      std::size_t lo = n, hi = 0;

      wb_pair_batch b{};
      b.is_wall = walls ? 1 : 0;
      b.dt = dt_;
      b.i = bi;
      b.j = bj;
      b.gap = bgap;
      b.nx = bnx;
      b.ny = bny;
      b.nz = bnz;
      b.vn = bvn;
      b.vtx = bvtx;
      b.vty = bvty;
      b.vtz = bvtz;
      if constexpr (roll) {
        b.wrx = bwrx;
        b.wry = bwry;
        b.wrz = bwrz;
      }
      b.rad_i = bri;
      b.rad_j = brj;
      b.r_eff = breff;
      b.m_eff = bmeff;
      b.wall_friction = walls ? wall_friction_.data() : nullptr;
      b.hist_stride = stride;
      b.fn = bfn;
      b.ftx = bftx;
      b.fty = bfty;
      b.ftz = bftz;
      // without a rolling stage nobody writes the torque columns: they stay zero
      b.tqx = btqx;
      b.tqy = btqy;
      b.tqz = btqz;
      b.e_elastic = want_energy ? bel : nullptr;
      double *__restrict bbv = S.bv.data(), *__restrict brd = S.brd.data();
      double *__restrict bli = S.li.data(), *__restrict blj = S.lj.data();
      const double *__restrict film = wet ? P.liquid.data() : nullptr;
      if constexpr (wet) {
        b.bridge_volume = bbv;
        b.rupture_distance = brd;
        if (films) {
          b.liquid_i = bli;
          b.liquid_j = blj;
        }
      }

      auto flush = [&](std::size_t k) {
        if (k == 0) return;
        b.n = k;
        for (std::size_t q = 0; q < k; ++q) {
          bfn[q] = 0;
          bftx[q] = 0;
          bfty[q] = 0;
          bftz[q] = 0;
          if constexpr (roll) {
            btqx[q] = 0;
            btqy[q] = 0;
            btqz[q] = 0;
          }
        }
        if (want_energy) std::fill_n(bel, k, 0.0);
        for (std::size_t s = 0; s < stages_.size(); ++s) {
          const PairStage &st = stages_[s];
          b.hist = bhist + st.hist_offset;
          if constexpr (wet)
            if (want_view && static_cast<int>(s) == co_stage) {
              std::copy_n(bfn, k, S.fn0.data());
              std::copy_n(bftx, k, S.ftx0.data());
              std::copy_n(bfty, k, S.fty0.data());
              std::copy_n(bftz, k, S.ftz0.data());
            }
          const auto s0 = Timers::clock::now();
          st.instance->compute_pairs(b, st.name, static_cast<std::int64_t>(eval_step_));
          const double dts = seconds_since(s0);
          stage_time += dts;
          S.stage_seconds[s] += dts;
          S.stage_items[s] += k;
          S.stage_calls[s] += 1;
          if (diagnose) check_batch_finite(S, k, st, walls);
          if constexpr (wet)
            if (want_view && static_cast<int>(s) == co_stage)
              for (std::size_t q = 0; q < k; ++q) {  // the cohesion stage's part
                S.fn0[q] = bfn[q] - S.fn0[q];
                S.ftx0[q] = bftx[q] - S.ftx0[q];
                S.fty0[q] = bfty[q] - S.fty0[q];
                S.ftz0[q] = bftz[q] - S.ftz0[q];
              }
        }
        if constexpr (wet)
          if (shadow_capture)  // the inputs the driving law just saw, for the shadow laws
            for (std::size_t q = 0; q < k; ++q)
              if (bbv[q] > 0)
                S.shadow.push(bi[q], bj[q], walls, bgap[q], bnx[q], bny[q], bnz[q], bvn[q], bvtx[q], bvty[q],
                              bvtz[q], bri[q], brj[q], breff[q], bmeff[q], bbv[q], film[bi[q]],
                              walls ? 0.0 : film[bj[q]]);
        if constexpr (wet) {
          // Bridge life cycle: a bridge ruptures beyond the model's rupture distance; a
          // touching pair with liquid on a surface and no bridge gets one (applied after
          // the pass, so the films every thread reads stay fixed during it).
          // Flags without short-circuits: having a bridge is a coin flip in a wet bed, a
          // rupture or a touching pair without a bridge is rare, so only those branch.
          // (one loop with the history's way back into the list)
          bool missing = false;
          for (std::size_t q = 0; q < k; ++q) {
            const double v = bbv[q];
            const bool bridged = v > 0;
            missing |= bridged & std::isnan(brd[q]);
            // (a NaN distance ruptures too; the run stops below anyway)
            if (bridged & !(bgap[q] <= brd[q])) S.rupts.push_back({bslot[q], bi[q], bj[q], v});
            if (!bridged & (bgap[q] <= 0) && film[bi[q]] + (walls ? 0.0 : film[bj[q]]) > 0)
              S.forms.push_back({bslot[q], bi[q], bj[q], 0.0});
            copy_slots(bhist + q * stride, lhist + static_cast<std::size_t>(bslot[q]) * stride, stride);
          }
          if (missing)
            throw PluginError("cohesion model " + stages_[static_cast<std::size_t>(co_stage)].instance->label() +
                              " wrote no rupture_distance for a pair with a bridge (step " +
                              std::to_string(eval_step_) + ")");
        } else if (stride) {  // history back into the list
          for (std::size_t q = 0; q < k; ++q)
            copy_slots(bhist + q * stride, lhist + static_cast<std::size_t>(bslot[q]) * stride, stride);
        }
        // forces and torques into the particles: F_i = -fn n + ft, T_i = R_i n x ft + tq
        for (std::size_t q = 0; q < k; ++q) {
          const std::uint32_t a = bi[q];
          const double fnq = bfn[q], nxq = bnx[q], nyq = bny[q], nzq = bnz[q];
          const double ftxq = bftx[q], ftyq = bfty[q], ftzq = bftz[q];
          const double Fx = -fnq * nxq + ftxq, Fy = -fnq * nyq + ftyq, Fz = -fnq * nzq + ftzq;
          const double cx = nyq * ftzq - nzq * ftyq;
          const double cy = nzq * ftxq - nxq * ftzq;
          const double cz = nxq * ftyq - nyq * ftxq;
          const double half_gap = 0.5 * bgap[q];
          const double ra = bri[q] + half_gap;  // lever arm, as in the gather
          fx[a] += Fx;
          fy[a] += Fy;
          fz[a] += Fz;
          double tix = ra * cx, tiy = ra * cy, tiz = ra * cz;
          if constexpr (roll) {
            tix += btqx[q];
            tiy += btqy[q];
            tiz += btqz[q];
          }
          tx[a] += tix;
          ty[a] += tiy;
          tz[a] += tiz;
          lo = std::min<std::size_t>(lo, a);
          hi = std::max<std::size_t>(hi, a + 1);
          if constexpr (!walls) {
            const std::uint32_t c = bj[q];
            const double rc = brj[q] + half_gap;
            double tjx = rc * cx, tjy = rc * cy, tjz = rc * cz;
            if constexpr (roll) {
              tjx -= btqx[q];
              tjy -= btqy[q];
              tjz -= btqz[q];
            }
            fx[c] -= Fx;
            fy[c] -= Fy;
            fz[c] -= Fz;
            tx[c] += tjx;
            ty[c] += tjy;
            tz[c] += tjz;
            lo = std::min<std::size_t>(lo, c);
            hi = std::max<std::size_t>(hi, c + 1);
          }
        }
        if (want_energy)
          for (std::size_t q = 0; q < k; ++q) S.elastic += bel[q];
        if (want_view) {
          for (std::size_t q = 0; q < k; ++q) {
            S.vi.push_back(bi[q]);
            S.vj.push_back(bj[q]);
            S.vw.push_back(walls ? 1 : 0);
            S.vgap.push_back(bgap[q]);
            S.vfn.push_back(bfn[q]);
          }
          if constexpr (wet) {
            S.vslot.insert(S.vslot.end(), bslot, bslot + k);
            S.vfnc.insert(S.vfnc.end(), S.fn0.data(), S.fn0.data() + k);
          }
          if (want_split) {
            S.vnx.insert(S.vnx.end(), bnx, bnx + k);
            S.vny.insert(S.vny.end(), bny, bny + k);
            S.vnz.insert(S.vnz.end(), bnz, bnz + k);
            S.vftx.insert(S.vftx.end(), bftx, bftx + k);
            S.vfty.insert(S.vfty.end(), bfty, bfty + k);
            S.vftz.insert(S.vftz.end(), bftz, bftz + k);
            if constexpr (wet) {
              S.vftcx.insert(S.vftcx.end(), S.ftx0.data(), S.ftx0.data() + k);
              S.vftcy.insert(S.vftcy.end(), S.fty0.data(), S.fty0.data() + k);
              S.vftcz.insert(S.vftcz.end(), S.ftz0.data(), S.ftz0.data() + k);
            }
          }
        }
        S.kernel_items += k;
      };

      // Two passes per batch. (1) Over the candidate pairs of the list: which are in range?
      // Branch-free compaction (an in-range test is a coin flip for the predictor in a
      // dense bed); pairs out of range lose their history. (2) Over the in-range pairs:
      // the geometry and kinematics the stages read.
      auto gather = [&](std::size_t k) {
        for (std::size_t e = 0; e < k; ++e) {
          const std::uint32_t a = bi[e], q = bslot[e], c = col[q];
          const double ra = rad[a];
          double nxq, nyq, nzq, gap, rc, meff, reff, vrx, vry, vrz;
          if constexpr (!walls) {
            const double dx = x[c] - x[a], dy = y[c] - y[a], dz = z[c] - z[a];
            rc = rad[c];
            const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
            const double inv = 1.0 / dist;
            nxq = dx * inv;
            nyq = dy * inv;
            nzq = dz * inv;
            gap = dist - ra - rc;
            // contact point in the middle of the overlap (or gap): lever arms
            // l_i = R_i + gap/2, l_j = R_j + gap/2 add up to the distance, so the tangential
            // couple conserves angular momentum exactly. Relative velocity there:
            // v_i - v_j + (l_i w_i + l_j w_j) x n
            const double li = ra + 0.5 * gap, lj = rc + 0.5 * gap;
            const double sx = li * wx[a] + lj * wx[c], sy = li * wy[a] + lj * wy[c],
                         sz = li * wz[a] + lj * wz[c];
            vrx = vx[a] - vx[c] + (sy * nzq - sz * nyq);
            vry = vy[a] - vy[c] + (sz * nxq - sx * nzq);
            vrz = vz[a] - vz[c] + (sx * nyq - sy * nxq);
            // pair constants computed once per neighbour build (no division here)
            meff = pmeff[q];
            reff = preff[q];
          } else {
            const PlaneWall &w = W[c];
            gap = (x[a] - w.px) * w.nx + (y[a] - w.py) * w.ny + (z[a] - w.pz) * w.nz - ra;
            // normal from the particle towards the wall
            nxq = -w.nx;
            nyq = -w.ny;
            nzq = -w.nz;
            rc = 0;
            const double li = ra + 0.5 * gap;  // as for particle pairs
            const double sx = li * wx[a], sy = li * wy[a], sz = li * wz[a];
            vrx = vx[a] + (sy * nzq - sz * nyq);
            vry = vy[a] + (sz * nxq - sx * nzq);
            vrz = vz[a] + (sx * nyq - sy * nxq);
            meff = mass[a];
            reff = ra;
          }
          const double vnq = vrx * nxq + vry * nyq + vrz * nzq;
          bj[e] = c;
          bgap[e] = gap;
          bnx[e] = nxq;
          bny[e] = nyq;
          bnz[e] = nzq;
          bvn[e] = vnq;
          bvtx[e] = vrx - vnq * nxq;
          bvty[e] = vry - vnq * nyq;
          bvtz[e] = vrz - vnq * nzq;
          if constexpr (roll) {
            if constexpr (walls) {
              bwrx[e] = wx[a];
              bwry[e] = wy[a];
              bwrz[e] = wz[a];
            } else {
              bwrx[e] = wx[a] - wx[c];
              bwry[e] = wy[a] - wy[c];
              bwrz[e] = wz[a] - wz[c];
            }
          }
          bri[e] = ra;
          brj[e] = rc;
          breff[e] = reff;
          bmeff[e] = meff;
          copy_slots(lhist + static_cast<std::size_t>(q) * stride, bhist + e * stride, stride);
          if constexpr (wet) {
            bbv[e] = bhist[e * stride + boff];
            brd[e] = kNaN;  // a cohesion model that writes none for a bridge is caught in flush
            if (films) {
              bli[e] = film[a];
              blj[e] = walls ? 0.0 : film[c];
            }
          }
        }
        flush(k);
      };

      std::size_t k = 0;
      std::size_t kept = 0;  // in-range pairs of the batches already gathered
      std::uint32_t *__restrict row_active = walls ? nullptr : row_active_.data();
      for (std::size_t a = rb; a < re; ++a) {
        const double xa = x[a], ya = y[a], za = z[a], ra = rad[a];
        const std::uint32_t qe = rowp[a + 1];
        // the row's in-range count (for the load balance of the next rebuild) from the
        // batch position, not a second counter per candidate: with two, GCC turned the
        // increments of the wet loop into a branch on "in range", a coin flip that cost
        // the wet pass about 30 ns per particle-step
        const std::size_t row_start = kept + k;
        for (std::uint32_t q = rowp[a]; q < qe; ++q) {
          const std::uint32_t c = col[q];
          bool in;
          if constexpr (wet) {
            // in range: within the dry stages' range, or holding a bridge (wherever it
            // is: the model's rupture distance decides below, so no bridge is dropped
            // here; the bridge range only sizes the list)
            const double v = lhist[static_cast<std::size_t>(q) * stride + boff];
            if constexpr (!walls) {
              const double dx = x[c] - xa, dy = y[c] - ya, dz = z[c] - za;
              const double cut0 = ra + rad[c] + crange;
              in = (dx * dx + dy * dy + dz * dz < cut0 * cut0) | (v > 0);
            } else {
              const PlaneWall &w = W[c];
              in = ((xa - w.px) * w.nx + (ya - w.py) * w.ny + (za - w.pz) * w.nz - ra < crange) | (v > 0);
            }
          } else if constexpr (!walls) {
            const double dx = x[c] - xa, dy = y[c] - ya, dz = z[c] - za;
            const double cut = ra + rad[c] + range;
            in = dx * dx + dy * dy + dz * dz < cut * cut;
          } else {
            const PlaneWall &w = W[c];
            in = (xa - w.px) * w.nx + (ya - w.py) * w.ny + (za - w.pz) * w.nz - ra < range;
          }
          bi[k] = static_cast<std::uint32_t>(a);
          bslot[k] = q;
          if constexpr (wet)  // an int-to-double conversion, not a branch on a coin flip
            scale_slots(lhist + static_cast<std::size_t>(q) * stride, stride, static_cast<double>(static_cast<int>(in)));
          else if (stride)
            scale_slots(lhist + static_cast<std::size_t>(q) * stride, stride, in ? 1.0 : 0.0);
          k += in ? 1 : 0;
          if (k == kBatch) {
            gather(k);
            kept += k;
            k = 0;
          }
        }
        if constexpr (!walls) row_active[a] = static_cast<std::uint32_t>(kept + k - row_start);
      }
      gather(k);
      S.touched_lo = std::min(S.touched_lo, lo);
      S.touched_hi = std::max(S.touched_hi, hi);
      S.kernel_seconds += seconds_since(t0) - stage_time;
    } catch (...) {
      S.error = std::current_exception();
    }
  };
  // small systems: one thread runs every range (thread start-up would cost more)
  const int team = rows.pairs() >= kParallelMinPairs ? nthreads_ : 1;
  if (team == 1) {
    for (int t = 0; t < nranges_; ++t) process(t);
  } else {
#pragma omp parallel for schedule(static, 1) num_threads(team)
    for (int t = 0; t < nranges_; ++t) process(t);
  }
  for (auto &sp : scratch_)
    if (sp->error) std::rethrow_exception(sp->error);
}

// Diagnosis after a non-finite state: the first pair whose stage output is not finite.
void Simulation::check_batch_finite(const ThreadScratch &S, std::size_t k, const PairStage &st,
                                    bool walls) const {
  for (std::size_t q = 0; q < k; ++q) {
    const double v = S.fn[q] + S.ftx[q] + S.fty[q] + S.ftz[q] + S.tqx[q] + S.tqy[q] + S.tqz[q];
    if (std::isfinite(v)) continue;
    std::ostringstream m;
    m << "non-finite force at step " << eval_step_ << " (t = " << static_cast<double>(eval_step_) * dt_
      << " s) in stage " << st.name
      << " (" << st.instance->label() << ") on the pair particle id " << p_.id[S.i[q]] << " - "
      << (walls ? "wall '" + wall_names_[S.j[q]] + "'" : "particle id " + std::to_string(p_.id[S.j[q]]))
      << ": gap = " << S.gap[q] << " m, vn = " << S.vn[q] << " m/s, fn = " << S.fn[q] << " N, ft = ("
      << S.ftx[q] << ", " << S.fty[q] << ", " << S.ftz[q] << ") N";
    throw NonFiniteError(m.str());
  }
}

// ---- liquid bridges -------------------------------------------------------------------
// Volume a new bridge takes from the films (split rule of effects.cohesion.liquid), or 0
// when there is none to take. Walls are dry: a wall bridge draws from the particle only.
double Simulation::form_bridge(std::uint32_t a, std::uint32_t b, bool wall) {
  double *L = p_.liquid.data();
  double take_a = 0, take_b = 0;
  switch (liquid_.split) {
    case LiquidSpec::Split::Equal:
      take_a = std::min(L[a], liquid_.share * film0(a));
      take_b = wall ? 0.0 : std::min(L[b], liquid_.share * film0(b));
      break;
    case LiquidSpec::Split::R3Weighted: {
      const double ra3 = std::pow(p_.radius[a], 3), rb3 = wall ? 0.0 : std::pow(p_.radius[b], 3);
      const double want = liquid_.share * (film0(a) + (wall ? 0.0 : film0(b)));
      const double wa = ra3 / (ra3 + rb3);
      double ca = want * wa, cb = wall ? 0.0 : want - ca;
      double scale = 1;  // a short film limits the bridge, proportions kept
      if (ca > L[a]) scale = std::min(scale, L[a] / ca);
      if (cb > 0 && cb > L[b]) scale = std::min(scale, L[b] / cb);
      take_a = std::min(L[a], scale * ca);
      take_b = wall ? 0.0 : std::min(L[b], scale * cb);
      break;
    }
    case LiquidSpec::Split::Fixed:
      take_a = std::min(L[a], wall ? liquid_.bridge_volume : 0.5 * liquid_.bridge_volume);
      take_b = wall ? 0.0 : std::min(L[b], 0.5 * liquid_.bridge_volume);
      break;
  }
  const double v = take_a + take_b;
  if (!(v > 0)) return 0;
  L[a] -= take_a;
  if (!wall) L[b] -= take_b;
  ++bridges_formed_;
  return v;
}

// Returns a bridge's liquid to its particles: in proportion R^3 for r3_weighted, in
// halves otherwise; all of it to the particle of a wall bridge.
void Simulation::rupture_bridge(std::uint32_t a, std::uint32_t b, bool wall, double volume) {
  double *L = p_.liquid.data();
  ++bridges_ruptured_;
  if (wall) {
    L[a] += volume;
    return;
  }
  double to_a = 0.5 * volume;
  if (liquid_.split == LiquidSpec::Split::R3Weighted) {
    const double ra3 = std::pow(p_.radius[a], 3), rb3 = std::pow(p_.radius[b], 3);
    to_a = volume * (ra3 / (ra3 + rb3));
  }
  L[a] += to_a;
  L[b] += volume - to_a;
}

// Ruptures first, then formations, each in range order (= row order of the list): the
// outcome does not depend on which thread ran which range, nor on the thread count.
void Simulation::apply_bridge_events(bool walls) {
  PairRows &rows = walls ? nl_.wall_pairs() : nl_.particle_pairs();
  double *h = rows.hist.data();
  const std::size_t stride = hist_stride_;
  for (auto &sp : scratch_)
    for (const BridgeEvent &e : sp->rupts) {
      rupture_bridge(e.a, e.b, walls, e.volume);
      h[static_cast<std::size_t>(e.slot) * stride + bridge_slot_] = 0;
    }
  for (auto &sp : scratch_)
    for (const BridgeEvent &e : sp->forms)
      h[static_cast<std::size_t>(e.slot) * stride + bridge_slot_] = form_bridge(e.a, e.b, walls);
}

// Before a rebuild: a bridge whose pair is beyond the bridge range (the list may drop
// it) ruptures now, and bridges of particles leaving through an outlet rupture before
// the leaving particle's film is counted as removed. Nothing vanishes with the old list.
void Simulation::release_bridges_before_build(const std::vector<std::uint32_t> *kept) {
  const std::size_t n = p_.size();
  std::vector<char> gone;
  if (kept) {
    gone.assign(n, 1);
    for (std::uint32_t a : *kept) gone[a] = 0;
  }
  const double range = nl_.settings().range;
  const std::size_t stride = hist_stride_;
  for (int wall = 0; wall < 2; ++wall) {
    PairRows &rows = wall ? nl_.wall_pairs() : nl_.particle_pairs();
    if (rows.row.size() != n + 1) continue;
    for (std::uint32_t a = 0; a < n; ++a)
      for (std::uint32_t q = rows.row[a]; q < rows.row[a + 1]; ++q) {
        double &v = rows.hist[static_cast<std::size_t>(q) * stride + bridge_slot_];
        if (!(v > 0)) continue;
        const std::uint32_t c = rows.col[q];
        double gap;
        if (wall) {
          const PlaneWall &w = walls_[c];
          gap = (p_.x[a] - w.px) * w.nx + (p_.y[a] - w.py) * w.ny + (p_.z[a] - w.pz) * w.nz - p_.radius[a];
        } else {
          const double dx = p_.x[c] - p_.x[a], dy = p_.y[c] - p_.y[a], dz = p_.z[c] - p_.z[a];
          gap = std::sqrt(dx * dx + dy * dy + dz * dz) - p_.radius[a] - p_.radius[c];
        }
        const bool leaving = kept && (gone[a] || (!wall && gone[c]));
        if (gap >= range || leaving) {
          rupture_bridge(a, c, wall != 0, v);
          v = 0;
        }
      }
  }
  if (kept)
    for (std::size_t a = 0; a < n; ++a)
      if (gone[a]) {
        liquid_removed_ += p_.liquid[a];
        p_.liquid[a] = 0;
      }
}

Simulation::LiquidTotals Simulation::liquid_totals() const {
  LiquidTotals t;
  if (!wet_) return t;
  t.initial = liquid_initial_;
  t.removed = liquid_removed_;
  for (double l : p_.liquid) t.films += l;
  for (int wall = 0; wall < 2; ++wall) {
    const PairRows &rows = wall ? nl_.wall_pairs() : nl_.particle_pairs();
    for (std::size_t q = 0; q < rows.col.size(); ++q) {
      const double v = rows.hist[q * hist_stride_ + bridge_slot_];
      if (!(v > 0)) continue;
      t.bridges += v;
      ++(wall ? t.bridges_pw : t.bridges_pp);
    }
  }
  return t;
}

double Simulation::bridge_volume(std::uint32_t a, long long b) const {
  if (!wet_) return 0;
  auto find = [&](const PairRows &rows, std::uint32_t row, std::uint32_t col) -> double {
    if (row + 1 >= rows.row.size()) return 0;
    for (std::uint32_t q = rows.row[row]; q < rows.row[row + 1]; ++q)
      if (rows.col[q] == col) return rows.hist[static_cast<std::size_t>(q) * hist_stride_ + bridge_slot_];
    return 0;
  };
  if (b < 0) return find(nl_.wall_pairs(), a, static_cast<std::uint32_t>(-b - 1));
  const auto c = static_cast<std::uint32_t>(b);
  return p_.id[a] < p_.id[c] ? find(nl_.particle_pairs(), a, c) : find(nl_.particle_pairs(), c, a);
}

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

// Expects the particles' forces and torques to be zero (the first half-kick clears them
// as it consumes them).
void Simulation::compute_forces() {
  const std::size_t n = p_.size();
  row_active_.resize(n);
  for (std::size_t t = 0; t < scratch_.size() && nranges_ > 1; ++t) {
    ThreadScratch &S = *scratch_[t];
    // buffers are kept zero outside the window of the last pass (cleared after the
    // reduction); a change of particle count resets them
    if (S.fx.size() != n)
      for (auto *v : {&S.fx, &S.fy, &S.fz, &S.tx, &S.ty, &S.tz}) v->assign(n, 0.0);
  }
  for (auto &s : scratch_) {
    s->touched_lo = n;
    s->touched_hi = 0;
    s->elastic = 0;
    s->vi.clear();
    s->vj.clear();
    s->vw.clear();
    s->vgap.clear();
    s->vfn.clear();
    for (auto *v : {&s->vfnc, &s->vnx, &s->vny, &s->vnz, &s->vftx, &s->vfty, &s->vftz, &s->vftcx,
                    &s->vftcy, &s->vftcz})
      v->clear();
    s->vslot.clear();
  }
  const double t_eval = static_cast<double>(eval_step_) * dt_;
  shadow_capture_ = shadow_ && shadow_->cohesion_due(t_eval, dt_);
  if (shadow_capture_)
    for (auto &s : scratch_) s->shadow.clear();
  if (!stages_.empty()) {
    pair_pass(false, false);
    if (!walls_.empty()) pair_pass(true, false);
  }
  if (shadow_capture_) {
    std::vector<const shadow::PairColumns *> cols;
    for (auto &s : scratch_) cols.push_back(&s->shadow);
    shadow_->sample_cohesion(cols, dt_, wall_friction_.data(), t_eval);
    shadow_capture_ = false;
  }
  // Deterministic reduction, owner computes: the thread of range t sums every buffer,
  // in buffer order, into the particles of range t (and clears what it read), so each
  // core mostly reads its own buffer and writes its own particles.
  if (nranges_ > 1) {
#pragma omp parallel for schedule(static, 1) num_threads(nthreads_) if (n >= kParallelMinParticles)
    for (int t = 0; t < nranges_; ++t) {
      const std::size_t b = ranges_[static_cast<std::size_t>(t)], e = ranges_[static_cast<std::size_t>(t) + 1];
      for (int r = 0; r < nranges_; ++r) {
        ThreadScratch &S = *scratch_[static_cast<std::size_t>(r)];
        const std::size_t lo = std::max(b, S.touched_lo), hi = std::min(e, S.touched_hi);
        double *__restrict bx = S.fx.data(), *__restrict by = S.fy.data(), *__restrict bz = S.fz.data();
        double *__restrict cx = S.tx.data(), *__restrict cy = S.ty.data(), *__restrict cz = S.tz.data();
        double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict fz = p_.fz.data();
        double *__restrict tx = p_.tx.data(), *__restrict ty = p_.ty.data(), *__restrict tz = p_.tz.data();
#pragma omp simd
        for (std::size_t a = lo; a < hi; ++a) {
          fx[a] += bx[a];
          fy[a] += by[a];
          fz[a] += bz[a];
          tx[a] += cx[a];
          ty[a] += cy[a];
          tz[a] += cz[a];
          bx[a] = by[a] = bz[a] = cx[a] = cy[a] = cz[a] = 0.0;
        }
      }
    }
  }
  double el = 0;
  for (auto &s : scratch_) el += s->elastic;
  elastic_energy_ = el;
  for (auto &s : scratch_) {
    for (std::size_t st = 0; st < stages_.size(); ++st) {
      timers_.record(stages_[st].timer, s->stage_seconds[st], s->stage_items[st], s->stage_calls[st]);
      s->stage_seconds[st] = 0;
      s->stage_items[st] = 0;
      s->stage_calls[st] = 0;
    }
    timers_.record(t_pairs_, s->kernel_seconds, s->kernel_items, 0);
    s->kernel_seconds = 0;
    s->kernel_items = 0;
  }
  if (want_pairs_in_view_) {
    view_pi_.clear();
    view_pj_.clear();
    view_wall_.clear();
    view_gap_.clear();
    view_fn_.clear();
    for (auto &s : scratch_) {
      view_pi_.insert(view_pi_.end(), s->vi.begin(), s->vi.end());
      view_pj_.insert(view_pj_.end(), s->vj.begin(), s->vj.end());
      view_wall_.insert(view_wall_.end(), s->vw.begin(), s->vw.end());
      view_gap_.insert(view_gap_.end(), s->vgap.begin(), s->vgap.end());
      view_fn_.insert(view_fn_.end(), s->vfn.begin(), s->vfn.end());
    }
    if (wet_) {
      // bridge volumes after this pass's formations and ruptures
      view_bv_.clear();
      view_fnc_.clear();
      std::size_t k = 0;
      for (auto &s : scratch_) {
        view_fnc_.insert(view_fnc_.end(), s->vfnc.begin(), s->vfnc.end());
        for (std::uint32_t slot : s->vslot) {
          const PairRows &rows = view_wall_[k++] ? nl_.wall_pairs() : nl_.particle_pairs();
          view_bv_.push_back(rows.hist[static_cast<std::size_t>(slot) * hist_stride_ + bridge_slot_]);
        }
      }
    }
    if (want_split_) fill_force_split();
  }
  if (t_body_ >= 0) {
    ScopedTimer tm(timers_, t_body_, n);
    // per range, on the thread that owns the range; the work is summed in range order
    std::vector<double> work(static_cast<std::size_t>(nranges_), 0.0);
#pragma omp parallel for schedule(static, 1) num_threads(nthreads_) if (n >= kParallelMinParticles)
    for (int t = 0; t < nranges_; ++t) {
      const std::size_t b = ranges_[static_cast<std::size_t>(t)], e = ranges_[static_cast<std::size_t>(t) + 1];
      double w = 0;
      for (const BodyForce &bf : scene_.body_forces) {
        const Region &g = bf.region;
        const double ax = bf.acceleration[0], ay = bf.acceleration[1], az = bf.acceleration[2];
        for (std::size_t a = b; a < e; ++a) {
          if (p_.x[a] < g.lo[0] || p_.x[a] > g.hi[0] || p_.y[a] < g.lo[1] || p_.y[a] > g.hi[1] ||
              p_.z[a] < g.lo[2] || p_.z[a] > g.hi[2])
            continue;
          const double m = p_.mass[a];
          p_.fx[a] += m * ax;
          p_.fy[a] += m * ay;
          p_.fz[a] += m * az;
          w += m * (ax * p_.vx[a] + ay * p_.vy[a] + az * p_.vz[a]);
        }
      }
      work[static_cast<std::size_t>(t)] = w;
    }
    for (double w : work) work_external_ += w * dt_;
  }
  // gas coupling: the gas steps every fluid.every steps; its drag and pressure force
  // stay on the particles in between
  if (coupling_) {
    if (coupling_->due(eval_step_)) {
      const bool shadow_drag = shadow_ && shadow_->drag_due(t_eval, dt_);
      coupling_->update(p_, eval_step_, shadow_drag ? shadow_.get() : nullptr);
      if (shadow_drag) shadow_->drag_sampled(t_eval, dt_);
    }
    coupling_->add_forces(p_);
  }
}

void Simulation::check_finite() {
  const std::size_t n = p_.size();
  double s = 0;
  const double *fx = p_.fx.data(), *fy = p_.fy.data(), *fz = p_.fz.data();
  const double *tx = p_.tx.data(), *ty = p_.ty.data(), *tz = p_.tz.data();
#pragma omp simd reduction(+ : s)
  for (std::size_t a = 0; a < n; ++a) s += fx[a] + fy[a] + fz[a] + tx[a] + ty[a] + tz[a];
  if (!std::isfinite(s)) diagnose_non_finite();
}

void Simulation::diagnose_non_finite() {
  // Re-run the pair stages on the same state with a check after every stage: the first
  // non-finite output names the stage and the pair. Cost only on the failure path.
  for (auto &sp : scratch_) sp->vi.clear();
  if (!stages_.empty()) {
    pair_pass(false, true);
    if (!walls_.empty()) pair_pass(true, true);
  }
  for (std::size_t a = 0; a < p_.size(); ++a) {
    const double v[] = {p_.x[a], p_.y[a], p_.z[a], p_.vx[a], p_.vy[a], p_.vz[a], p_.wx[a],
                        p_.wy[a], p_.wz[a], p_.fx[a], p_.fy[a], p_.fz[a], p_.tx[a], p_.ty[a], p_.tz[a]};
    for (double q : v) {
      if (!std::isfinite(q)) {
        std::ostringstream m;
        m << "non-finite state at step " << eval_step_ << " (t = " << static_cast<double>(eval_step_) * dt_
          << " s) in stage integrate: particle id "
          << p_.id[a] << " at (" << p_.x[a] << ", " << p_.y[a] << ", " << p_.z[a] << ") m, velocity ("
          << p_.vx[a] << ", " << p_.vy[a] << ", " << p_.vz[a] << ") m/s, force (" << p_.fx[a] << ", "
          << p_.fy[a] << ", " << p_.fz[a] << ") N";
        throw NonFiniteError(m.str());
      }
    }
  }
  throw NonFiniteError("non-finite values at step " + std::to_string(eval_step_) + " but no stage reproduced them");
}

// Fills `order` with the particles that stay; returns whether any crossed an outlet.
bool Simulation::remove_outlet_crossings(std::vector<std::uint32_t> &order) {
  const std::size_t n = p_.size();
  order.clear();
  std::size_t gone = 0;
  for (std::size_t a = 0; a < n; ++a) {
    bool out = false;
    for (const PlaneWall &w : outlets_)
      out |= (p_.x[a] - w.px) * w.nx + (p_.y[a] - w.py) * w.ny + (p_.z[a] - w.pz) * w.nz < 0;
    if (out)
      ++gone;
    else
      order.push_back(static_cast<std::uint32_t>(a));
  }
  removed_ += gone;
  return gone > 0;
}

void Simulation::rebuild_if_needed() {
  std::vector<std::uint32_t> order;
  const bool removal = any_outlet_ && remove_outlet_crossings(order);
  if (!removal && !nl_.needs_rebuild(p_.size(), max_disp2_)) return;
  ScopedTimer tm(timers_, t_neigh_, p_.size());
  if (wet_) release_bridges_before_build(removal ? &order : nullptr);
  if (removal) {
    p_.reorder(order);
    if (coupling_) coupling_->reorder(order);
  } else if (scene_.sort_every > 0 && step_ - last_sort_ >= static_cast<std::uint64_t>(scene_.sort_every)) {
    order = nl_.cell_order(p_);
    p_.reorder(order);
    if (coupling_) coupling_->reorder(order);
    last_sort_ = step_;
  }
  nl_.build(p_, walls_, order.empty() ? nullptr : &order);
  if (!order.empty()) {  // the pairs-in-range counts follow their particles
    std::vector<std::uint32_t> moved(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) moved[k] = row_active_[order[k]];
    row_active_.swap(moved);
  }
  ranges_ = nl_.balanced_ranges(nranges_, &row_active_);
}

void Simulation::step() {
  eval_step_ = step_ + 1;  // the step being computed, as counted in summary.json "steps"
  const std::size_t n0 = p_.size();
  const double h = 0.5 * dt_;
  // analysis due at the end of this step? then collect what its view needs
  want_pairs_in_view_ = false;
  // a sample is taken on the step nearest to its scheduled time
  for (const AnalysisStage &a : analysis_)
    if (time_ + dt_ >= a.next - 0.5 * dt_) want_pairs_in_view_ = true;
  {
    ScopedTimer tm(timers_, t_integrate_, n0);
    double *__restrict x = p_.x.data(), *__restrict y = p_.y.data(), *__restrict z = p_.z.data();
    double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data(), *__restrict vz = p_.vz.data();
    double *__restrict wx = p_.wx.data(), *__restrict wy = p_.wy.data(), *__restrict wz = p_.wz.data();
    double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict fz = p_.fz.data();
    double *__restrict tx = p_.tx.data(), *__restrict ty = p_.ty.data(), *__restrict tz = p_.tz.data();
    const double *__restrict im = p_.inv_mass.data(), *__restrict ii = p_.inv_inertia.data();
    const double gx = gx_, gy = gy_, gz = gz_, dt = dt_;
    // the neighbour list's reference positions: the displacement check rides along
    // (a list built for another particle count is rebuilt anyway: no displacement then)
    const bool ref = nl_.reference_size() == n0;
    static const double kNone = 0.0;
    const double *__restrict x0 = ref ? nl_.reference_x() : &kNone;
    const double *__restrict y0 = ref ? nl_.reference_y() : &kNone;
    const double *__restrict z0 = ref ? nl_.reference_z() : &kNone;
    const std::size_t r = ref ? 1 : 0;  // stride of the reference columns
    // thread t integrates the particles of pair range t: they stay in its core's cache
    double m2 = 0;
#pragma omp parallel for schedule(static, 1) num_threads(nthreads_) if (n0 >= kParallelMinParticles) reduction(max : m2)
    for (int t = 0; t < nranges_; ++t) {
      const std::size_t b = ranges_[static_cast<std::size_t>(t)], e = ranges_[static_cast<std::size_t>(t) + 1];
#pragma omp simd reduction(max : m2)
      for (std::size_t a = b; a < e; ++a) {
        vx[a] += h * (fx[a] * im[a] + gx);
        vy[a] += h * (fy[a] * im[a] + gy);
        vz[a] += h * (fz[a] * im[a] + gz);
        wx[a] += h * tx[a] * ii[a];
        wy[a] += h * ty[a] * ii[a];
        wz[a] += h * tz[a] * ii[a];
        // consumed: clear for the next evaluation
        fx[a] = 0;
        fy[a] = 0;
        fz[a] = 0;
        tx[a] = 0;
        ty[a] = 0;
        tz[a] = 0;
        x[a] += dt * vx[a];
        y[a] += dt * vy[a];
        z[a] += dt * vz[a];
        const double ex = x[a] - x0[a * r], ey = y[a] - y0[a * r], ez = z[a] - z0[a * r];
        m2 = std::max(m2, ex * ex + ey * ey + ez * ez);
      }
    }
    max_disp2_ = m2;
  }
  rebuild_if_needed();
  // a bed that never rebuilds (settled) still gets ranges balanced by its pairs in range
  if (nranges_ > 1 && step_ % kRebalanceEvery == 1)
    ranges_ = nl_.balanced_ranges(nranges_, &row_active_);
  compute_forces();
  // before the kick uses them: a diagnosis then re-runs the stages on the very inputs
  // that produced the bad value
  check_finite();
  const std::size_t n = p_.size();
  double check = 0;
  {
    ScopedTimer tm(timers_, t_integrate_, 0);
    double *__restrict vx = p_.vx.data(), *__restrict vy = p_.vy.data(), *__restrict vz = p_.vz.data();
    double *__restrict wx = p_.wx.data(), *__restrict wy = p_.wy.data(), *__restrict wz = p_.wz.data();
    const double *__restrict fx = p_.fx.data(), *__restrict fy = p_.fy.data(), *__restrict fz = p_.fz.data();
    const double *__restrict tx = p_.tx.data(), *__restrict ty = p_.ty.data(), *__restrict tz = p_.tz.data();
    const double *__restrict im = p_.inv_mass.data(), *__restrict ii = p_.inv_inertia.data();
    const double gx = gx_, gy = gy_, gz = gz_;
#pragma omp parallel for schedule(static, 1) reduction(+ : check) num_threads(nthreads_) if (n >= kParallelMinParticles)
    for (int t = 0; t < nranges_; ++t) {
      const std::size_t b = ranges_[static_cast<std::size_t>(t)], e = ranges_[static_cast<std::size_t>(t) + 1];
#pragma omp simd reduction(+ : check)
      for (std::size_t a = b; a < e; ++a) {
        vx[a] += h * (fx[a] * im[a] + gx);
        vy[a] += h * (fy[a] * im[a] + gy);
        vz[a] += h * (fz[a] * im[a] + gz);
        wx[a] += h * tx[a] * ii[a];
        wy[a] += h * ty[a] * ii[a];
        wz[a] += h * tz[a] * ii[a];
        check += vx[a] + vy[a] + vz[a] + wx[a] + wy[a] + wz[a];
      }
    }
  }
  ++step_;
  time_ = static_cast<double>(step_) * dt_;  // not accumulated: no drift over 1e6 steps
  if (!std::isfinite(check)) diagnose_non_finite();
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

nlohmann::json Simulation::run() {
  // a resumed run continues the clock, the counts and the schedules of the checkpoint
  const auto t0 = Timers::clock::now() - std::chrono::duration_cast<Timers::clock::duration>(
                                              std::chrono::duration<double>(wall_seconds_));
  if (!resumed_) n_initial_ = p_.size();
  const std::size_t n_initial = n_initial_;
  const auto nsteps = static_cast<std::uint64_t>(std::llround(scene_.end / dt_));
  double &particle_steps = particle_steps_;
  auto last_progress = t0;
  const bool tty_progress = opt_.progress;
  if (!resumed_) run_analysis(false);  // t = 0 samples
  while (step_ < nsteps) {
    step();
    particle_steps += static_cast<double>(p_.size());
    wall_seconds_ = seconds_since(t0);
    if (!analysis_.empty()) run_analysis(false);
    // after the analysis of this step, so that a resume continues with the next one
    if (t_checkpoint_ >= 0 && out_ && time_ >= next_checkpoint_ - 0.5 * dt_ && step_ < nsteps)
      write_checkpoint();
    if (tty_progress && seconds_since(last_progress) >= opt_.progress_interval) {
      last_progress = Timers::clock::now();
      const double rate = static_cast<double>(step_) / wall_seconds_;
      const double eta = static_cast<double>(nsteps - step_) / std::max(rate, 1e-30);
      std::fprintf(stderr, "\r  t = %.4f / %.4f s   step %llu   %.0f steps/s   %.2f M particle-steps/s   ETA %02d:%02d:%02d ",
                   time_, scene_.end, static_cast<unsigned long long>(step_), rate,
                   particle_steps / wall_seconds_ * 1e-6, static_cast<int>(eta / 3600),
                   static_cast<int>(eta / 60) % 60, static_cast<int>(eta) % 60);
      std::fflush(stderr);
    }
    if (out_ && seconds_since(last_flush_) > 10.0) {
      out_->flush();
      last_flush_ = Timers::clock::now();
    }
  }
  if (tty_progress) std::fprintf(stderr, "\n");
  const double loop_seconds = seconds_since(t0);
  wall_seconds_ = loop_seconds;
  run_analysis(true);

  nlohmann::json s;
  s["status"] = "completed";
  s["steps"] = step_;
  s["simulated_time"] = time_;
  s["particles"] = p_.size();
  s["particles_initial"] = n_initial;
  s["particles_removed"] = removed_;
  s["threads"] = nthreads_;
  s["wall_seconds"] = loop_seconds;
  {  // what the run cost on a shared machine: user + system time of this process, all threads
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    s["cpu_seconds"] = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  }
  s["particle_steps_per_second"] = loop_seconds > 0 ? particle_steps / loop_seconds : 0.0;
  s["neighbour_builds"] = nl_.builds();
  s["neighbour_pairs"] = nl_.particle_pairs().pairs();
  s["stages"] = timers_.to_json();
  if (wet_) {
    const LiquidTotals lt = liquid_totals();
    const double total = lt.films + lt.bridges + lt.removed;
    s["liquid"] = {{"initial", lt.initial},
                   {"films", lt.films},
                   {"bridges", lt.bridges},
                   {"removed", lt.removed},
                   {"relative_conservation_error",
                    lt.initial > 0 ? std::abs(total - lt.initial) / lt.initial : 0.0},
                   {"bridges_particle_particle", lt.bridges_pp},
                   {"bridges_particle_wall", lt.bridges_pw},
                   {"bridges_formed", bridges_formed_},
                   {"bridges_ruptured", bridges_ruptured_}};
  }
  s["time_step"] = dt_report_;
  if (coupling_) s["fluid"] = coupling_->summary();
  nlohmann::json obs = nlohmann::json::object();
  for (const AnalysisStage &a : analysis_) {
    if (a.observables.empty()) continue;
    try {
      obs[a.instance->model().desc->name] = nlohmann::json::parse(a.observables);
    } catch (const std::exception &e) {
      throw PluginError(a.name + " returned observables that are not JSON: " + e.what());
    }
  }
  if (shadow_) {
    obs["shadow"] = shadow_->observables();
    if (out_) shadow_->write(*out_);
  }
  s["observables"] = obs;
  return s;
}

}  // namespace wetbed
