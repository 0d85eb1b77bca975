// Shadow closures (effects.shadow): other drag closures and bridge laws evaluated on the
// live state beside the driving ones, never acting on the dynamics. The comparison of
// closures on identical states that separate runs cannot give.
//
// Drag: at a sample (the first gas step at or after each start + k every), every particle
// batch the driving closure saw (eps, slip W, Re = rho_g eps d W / mu, d) goes to each
// shadow closure; per (eps bin, Re bin) the host sums f_hat_s / f_hat_d (the driving
// closure's f_hat before the max_drag_relaxation guard) and the force magnitudes
// F = 3 pi mu d eps W f_hat of both. Output shadow_drag_<model>.csv: the mean ratio and
// the force-weighted ratio sum F_s / sum F_d per bin.
//
// Bridges: at a sample step the wet pair pass copies the inputs of every pair holding a
// bridge (gap, normal, vn, vt, radii, r_eff, m_eff, volume, films); a separate pass then
// calls the driving law and each shadow law on them twice: with vn = vt = 0 (the
// capillary force alone: the lubrication is linear in the velocities) and with the
// pair's velocities (capillary + lubrication), on zeroed history. Binned by S / R and
// V / R^3 with R = 2 r_eff (2 R_i for a wall): the mean F_cap,s / F_cap,d, the
// force-weighted ratio, how many pairs lie beyond the shadow law's rupture distance (it
// gives no force there), and the lubrication ratios (normal and tangential magnitudes).
//
// Timed as the stage "shadow". The accumulators and the schedule are the only state
// (save_state / load_state, for checkpoints).
#pragma once

#include <wetbed/kernel/coupling.hpp>
#include <wetbed/kernel/output.hpp>
#include <wetbed/plugin_abi.h>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>
#include <wetbed/kernel/timing.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace wetbed::shadow {

// The inputs of the bridged pairs of one pair pass (one thread's range), copied on
// sample steps only.
struct PairColumns {
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint8_t> wall;
  std::vector<double> gap, nx, ny, nz, vn, vtx, vty, vtz, rad_i, rad_j, r_eff, m_eff, volume, li, lj;
  void clear();
  std::size_t size() const { return i.size(); }
  void push(std::uint32_t a, std::uint32_t b, bool is_wall, double g, double n_x, double n_y, double n_z,
            double v_n, double vt_x, double vt_y, double vt_z, double r_i, double r_j, double reff,
            double meff, double v, double l_i, double l_j) {
    i.push_back(a);
    j.push_back(b);
    wall.push_back(is_wall ? 1 : 0);
    gap.push_back(g);
    nx.push_back(n_x);
    ny.push_back(n_y);
    nz.push_back(n_z);
    vn.push_back(v_n);
    vtx.push_back(vt_x);
    vty.push_back(vt_y);
    vtz.push_back(vt_z);
    rad_i.push_back(r_i);
    rad_j.push_back(r_j);
    r_eff.push_back(reff);
    m_eff.push_back(meff);
    volume.push_back(v);
    li.push_back(l_i);
    lj.push_back(l_j);
  }
};

// One 2D map of sums, bins (a, b) at index a + na * b.
struct Bin {
  // samples; of them `rated` with a driving force > 0 (the ratio is defined); sums of the
  // ratio, its square, and of the driving and shadow force magnitudes (N)
  double samples = 0, rated = 0, sum_ratio = 0, sum_ratio2 = 0, sum_driving = 0, sum_shadow = 0;
  // cohesion only
  double beyond_rupture = 0, lub_n_driving = 0, lub_n_shadow = 0, lub_t_driving = 0, lub_t_shadow = 0;
};

// Index of x in ascending edges; the last bin includes its upper edge; -1 outside.
long bin_of(const std::vector<double> &edges, double x);

class Shadow final : public coupling::BatchObserver {
 public:
  // `driving_cohesion` is the scene's cohesion stage (null without one).
  Shadow(const ShadowScene &s, const ModelInstance *driving_cohesion, const wb_host *host, Timers &timers);
  ~Shadow() override;

  // Whether the evaluation at simulated time t (step dt) is a sample.
  bool drag_due(double t, double dt) const { return has_drag() && t >= next_drag_ - 0.5 * dt; }
  bool cohesion_due(double t, double dt) const { return has_cohesion() && t >= next_cohesion_ - 0.5 * dt; }
  bool has_drag() const { return !drag_.empty(); }
  bool has_cohesion() const { return !cohesion_.empty(); }

  // drag: one batch of the driving closure (Exchange::observe_batches)
  void observe(const wb_particle_batch &driving) override;
  int timer() const override { return timer_; }
  // the drag sample at time t is complete: next sample time
  void drag_sampled(double t, double dt);
  // bridges: the captured pairs of every range, in range order; dt the DEM step;
  // wall_friction the wall batches' per-wall friction (wb_pair_batch)
  void sample_cohesion(std::span<const PairColumns *const> ranges, double dt, const double *wall_friction,
                       double t);

  // shadow_drag_<model>.csv and shadow_cohesion_<model>.csv (atomic writes)
  void write(OutputDir &out) const;
  // summary.json observables["shadow"]: per shadow model the overall ratios
  nlohmann::json observables() const;
  // checkpoints: accumulators and schedule
  std::string save_state() const;
  void load_state(const std::string &bytes);

  // for tests: the sums of shadow model k (drag / cohesion), bins and overall
  const std::vector<Bin> &drag_bins(std::size_t k) const { return drag_[k].bins; }
  const Bin &drag_total(std::size_t k) const { return drag_[k].total; }
  const std::vector<Bin> &cohesion_bins(std::size_t k) const { return cohesion_[k].bins; }
  const Bin &cohesion_total(std::size_t k) const { return cohesion_[k].total; }

 private:
  struct Model {
    std::string name;
    std::unique_ptr<ModelInstance> instance;
    std::vector<Bin> bins;
    Bin total;
    double outside = 0;  // samples outside the bins (in the totals)
  };
  struct Forces {  // per pair of one chunk
    std::vector<double> cap, lub_n, lub_t, rupture;
  };
  void evaluate_pairs(const ModelInstance &m, wb_pair_batch &b, Forces &f);
  double next_time(double t, double dt) const;

  const ShadowScene &s_;
  const ModelInstance *driving_cohesion_;
  Timers &timers_;
  int timer_ = -1;
  std::vector<Model> drag_, cohesion_;
  double next_drag_ = 0, next_cohesion_ = 0;
  std::uint64_t drag_samples_ = 0, cohesion_samples_ = 0;  // sample times taken
  std::vector<double> fhat_;                               // scratch
  std::vector<double> zeros_, fn_, ftx_, fty_, ftz_, tqx_, tqy_, tqz_, rd_, hist_;
  Forces fd_, fs_;
};

}  // namespace wetbed::shadow
