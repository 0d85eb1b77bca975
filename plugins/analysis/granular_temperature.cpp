// granular_temperature: per-cell particle granular temperature, time-averaged, binned
// against the local solids fraction (Tang et al. 2017, Eq. 24-26, Fig. 17, 18, 23, 24).
#include "time_average.hpp"

#include <algorithm>
#include <cmath>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Particle granular temperature per cell (Tang et al. 2017, Eq. 24-26; their Eq. 25 "
    "repeats Eq. 24 by mistake, the cell-mean velocity is meant): in one sample and one "
    "cell of the grid [nx, ny, nz] over the domain box holding n >= min_particles particle "
    "centres, c = (1/n) sum_k v_k (number mean), <CiCi> = (1/n) sum_k (v_k,i - c_i)^2 and "
    "theta = (<CxCx> + <CyCy> + <CzCz>)/3 (m^2/s^2), computed in two passes (mean first) "
    "so that a fast uniform flow loses no digits. Cells with fewer particles have no value "
    "in that sample. The time average per cell is the mean of theta over the samples at t "
    ">= average_start where the cell had a value; eps_s is the cell's solids fraction "
    "(particle volume with centre in the cell / cell volume), averaged over all those "
    "samples. Binned against solids fraction (Tang Fig. 17/23): each (sample, cell) value "
    "goes into the bin of that sample's eps_s, phi_bins equal bins over [0, phi_max] (above "
    "phi_max: the last bin); the bin value is the mean theta of its entries. Outputs: "
    "granular_temperature.csv per sample, header 't [s],theta_mean [m^2/s^2],cells [1]' "
    "(theta_mean = mean over the cells with a value, number of such cells); at the end "
    "granular_temperature_cells.csv 'x [m],y [m],z [m],theta [m^2/s^2],eps_s [1],samples "
    "[1]' (theta empty where a cell never had a value), granular_temperature_phi.csv "
    "'eps_s [1],theta [m^2/s^2],samples [1]' (bin centres), and, with vtr, "
    "granular_temperature.vtr (VTK RectilinearGrid, cell data theta (0 where samples = 0), "
    "eps_s, samples, mean_velocity) for ParaView. The final call takes no sample. "
    "Observables: samples, theta_max (largest cell average), theta_mean (mean of the cell "
    "averages), eps_s_at_peak (bin centre of the largest bin value). Accumulators are "
    "saved in checkpoints.";

const wb_param kParams[] = {
    wb::sdk::integer_list("cells", 1, 1e6, "[30, 1, 100]",
                          "Cells [nx, ny, nz] over the domain box (default: 5 mm cells across "
                          "Tang's 0.15 x 0.02 x 0.5 m single-spout bed, one cell in depth)."),
    wb::sdk::integer("min_particles", "1", 2, 1e9, "2",
                     "Particles a cell needs in a sample for a fluctuation about its mean."),
    wb::sdk::integer("phi_bins", "1", 1, 100000, "13", "Number of solids-fraction bins over [0, phi_max]."),
    wb::sdk::number("phi_max", "1", 0, 1, "0.65", "Upper end of the solids-fraction bins.", true),
    wb::sdk::flag("vtr", "true", "Also write granular_temperature.vtr at the end."),
    average_start_param(),
};

// time sums per cell, over samples at t >= average_start: theta sum, theta count, eps_s
// sum, sum of the cell-mean velocity (3, over the samples with a value)
class GranularTemperature : public TimeAverage {
 public:
  GranularTemperature(const wb::sdk::Params &p, const wb_host *host)
      : GranularTemperature(p, host, cells_param("granular_temperature", p)) {
    if (min_n_ < 2)
      throw wb::sdk::Failure("granular_temperature: parameter 'min_particles' = " + fmt_g17(min_n_) +
                             " must be >= 2 (one particle has no fluctuation)");
  }

  const char *analyze(const wb_state_view &v) {
    const SampleGrid g(cells_, v.domain_lo, v.domain_hi);
    if (!v.final_call) sample(v, g);
    if (v.final_call) write(g, v.time);
    return publish(observables());
  }

  std::string save_state() const {
    StateOut o(kTag);
    save_samples(o);
    save_header(o);
    save_sums(o);
    o.vec(bin_);
    return o.take();
  }
  void load_state(const std::string &s) {
    StateIn in(s, kTag);
    load_samples(in);
    load_header(in);
    load_sums(in, "cell accumulator");
    in.vec(bin_, bin_.size(), "bin accumulator");
    in.done();
  }

 private:
  static constexpr const char *kTag = "granular_temperature/1";
  static constexpr size_t kSlots = 6;

  GranularTemperature(const wb::sdk::Params &p, const wb_host *host, const std::array<size_t, 3> &cells)
      : TimeAverage(p, host, cells[0] * cells[1] * cells[2], kSlots),
        cells_(cells),
        min_n_(static_cast<double>(p.integer("min_particles"))),
        bins_(static_cast<size_t>(p.integer("phi_bins"))),
        phi_max_(p.number("phi_max")),
        vtr_(p.flag("vtr")),
        ncell_(cells_[0] * cells_[1] * cells_[2]),
        bin_(bins_ * 2, 0.0) {}

  void sample(const wb_state_view &v, const SampleGrid &g) {
    const char *m = "granular_temperature";
    need(m, "x", v.x, v.n), need(m, "y", v.y, v.n), need(m, "z", v.z, v.n);
    need(m, "vx", v.vx, v.n), need(m, "vy", v.vy, v.n), need(m, "vz", v.vz, v.n);
    need(m, "radius", v.radius, v.n);
    // pass 1: count, velocity sum and particle volume per cell
    cell_of_.resize(v.n);
    sum_.assign(ncell_ * 5, 0.0);  // n, sum vx, vy, vz, volume
    for (size_t k = 0; k < v.n; ++k) {
      const size_t c = g.cell(v.x[k], v.y[k], v.z[k]);
      cell_of_[k] = c;
      if (c == SampleGrid::kOutside) continue;
      double *s = &sum_[c * 5];
      s[0] += 1, s[1] += v.vx[k], s[2] += v.vy[k], s[3] += v.vz[k];
      s[4] += sphere_volume(v.radius[k]);
    }
    // pass 2: squared fluctuations about the cell mean
    fluct_.assign(ncell_, 0.0);
    for (size_t k = 0; k < v.n; ++k) {
      const size_t c = cell_of_[k];
      if (c == SampleGrid::kOutside) continue;
      const double *s = &sum_[c * 5];
      const double ex = v.vx[k] - s[1] / s[0], ey = v.vy[k] - s[2] / s[0], ez = v.vz[k] - s[3] / s[0];
      fluct_[c] += ex * ex + ey * ey + ez * ez;
    }
    const bool averaging = in_window(v);
    const double inv_vol = 1.0 / g.cell_volume();
    double theta_sum = 0, cells = 0;
    for (size_t c = 0; c < ncell_; ++c) {
      const double *s = &sum_[c * 5];
      const double eps = s[4] * inv_vol;
      if (averaging) sums(c)[2] += eps;
      if (s[0] < min_n_) continue;
      const double theta = fluct_[c] / (3.0 * s[0]);
      theta_sum += theta, cells += 1;
      if (!averaging) continue;
      double *a = sums(c);
      a[0] += theta, a[1] += 1;
      a[3] += s[1] / s[0], a[4] += s[2] / s[0], a[5] += s[3] / s[0];
      const size_t b = std::min(
          bins_ - 1, static_cast<size_t>(std::max(0.0, eps) / phi_max_ * static_cast<double>(bins_)));
      bin_[2 * b] += theta, bin_[2 * b + 1] += 1;
    }
    if (averaging) count_sample();
    append_row("granular_temperature.csv", "t [s],theta_mean [m^2/s^2],cells [1]\n",
               csv_row({v.time, cells > 0 ? theta_sum / cells : NAN, cells}));
  }

  double theta_avg(size_t c) const {
    const double *a = sums(c);
    return a[1] > 0 ? a[0] / a[1] : NAN;
  }

  void write(const SampleGrid &g, double time) const {
    const double ns = static_cast<double>(samples());
    std::vector<double> theta(ncell_), eps(ncell_), count(ncell_), vel(3 * ncell_);
    for (size_t c = 0; c < ncell_; ++c) {
      const double *a = sums(c);
      theta[c] = a[1] > 0 ? a[0] / a[1] : 0.0;
      eps[c] = ns > 0 ? a[2] / ns : 0.0;
      count[c] = a[1];
      for (size_t d = 0; d < 3; ++d) vel[3 * c + d] = a[1] > 0 ? a[3 + d] / a[1] : 0.0;
    }
    std::string cells = "x [m],y [m],z [m],theta [m^2/s^2],eps_s [1],samples [1]\n";
    for (size_t iz = 0; iz < g.n[2]; ++iz)
      for (size_t iy = 0; iy < g.n[1]; ++iy)
        for (size_t ix = 0; ix < g.n[0]; ++ix) {
          const size_t c = ix + g.n[0] * (iy + g.n[1] * iz);
          cells += csv_row({g.centre(0, ix), g.centre(1, iy), g.centre(2, iz), theta_avg(c),
                            ns > 0 ? eps[c] : NAN, count[c]});
        }
    std::string phi = "eps_s [1],theta [m^2/s^2],samples [1]\n";
    for (size_t b = 0; b < bins_; ++b)
      phi += csv_row({(static_cast<double>(b) + 0.5) * phi_max_ / static_cast<double>(bins_),
                      bin_[2 * b + 1] > 0 ? bin_[2 * b] / bin_[2 * b + 1] : NAN, bin_[2 * b + 1]});
    const wb::sdk::Host h = host();
    h.write_file("granular_temperature_cells.csv", cells);
    h.write_file("granular_temperature_phi.csv", phi);
    if (vtr_)
      h.write_file("granular_temperature.vtr", rectilinear_grid(g, time,
                                                                {{"theta", 1, &theta},
                                                                 {"eps_s", 1, &eps},
                                                                 {"samples", 1, &count},
                                                                 {"mean_velocity", 3, &vel}}));
  }

  std::string observables() const {
    double tmax = -HUGE_VAL, tsum = 0, n = 0, best = -HUGE_VAL, at = NAN;
    for (size_t c = 0; c < ncell_; ++c) {
      const double t = theta_avg(c);
      if (std::isnan(t)) continue;
      tmax = std::max(tmax, t), tsum += t, n += 1;
    }
    for (size_t b = 0; b < bins_; ++b)
      if (bin_[2 * b + 1] > 0 && bin_[2 * b] / bin_[2 * b + 1] > best) {
        best = bin_[2 * b] / bin_[2 * b + 1];
        at = (static_cast<double>(b) + 0.5) * phi_max_ / static_cast<double>(bins_);
      }
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    return nlohmann::json{{"samples", samples()},
                          {"theta_max", num(n > 0 ? tmax : NAN)},
                          {"theta_mean", num(n > 0 ? tsum / n : NAN)},
                          {"eps_s_at_peak", num(at)}}
        .dump();
  }

  std::array<size_t, 3> cells_;
  double min_n_;
  size_t bins_;
  double phi_max_;
  bool vtr_;
  size_t ncell_;
  std::vector<double> bin_;          // per phi bin: theta sum, count
  std::vector<size_t> cell_of_;      // scratch of one sample
  std::vector<double> sum_, fluct_;  // scratch of one sample
};

}  // namespace

wb_model_desc granular_temperature_model() {
  return wb::sdk::analysis_model<GranularTemperature>("granular_temperature", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
