// The start-up time-step check: the step limits of the pair stages' models and of the
// gas coupling, reported in summary.json "time_step"; dt over the smallest stops the run.
#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/simulation.hpp>

#include "scene/scene_check.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace wetbed {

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
    limits.push_back({{"stage", "fluid"},
                      {"model", model},
                      {"time_scale", time_scale},
                      {"steps_wanted", steps},
                      {"dt_limit", time_scale / steps},
                      {"rule", rule}});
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
      limits.push_back({{"stage", st.name},
                        {"model", st.instance->label()},
                        {"time_scale", ts},
                        {"steps_wanted", steps},
                        {"dt_limit", lim}});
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
    m << "time step " << dt_ << " s exceeds the step limit " << lim << " s of " << who << " (time scale "
      << (*best)["time_scale"].get<double>() << " s / " << (*best)["steps_wanted"].get<double>()
      << " steps) by " << dt_ / lim << "x";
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

}  // namespace wetbed
