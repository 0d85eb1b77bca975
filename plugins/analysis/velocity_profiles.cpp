// velocity_profiles: time-averaged vertical and lateral particle velocity across the bed
// width at chosen heights (Tang et al. 2017, Fig. 7/8).
#include "time_average.hpp"

#include <algorithm>
#include <cmath>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Time-averaged particle velocity profiles across the bed width at chosen heights, "
    "depth-averaged (Tang et al. 2017, Fig. 7/8: z = 0.05 and 0.10 m). At each sample "
    "taken at t >= average_start, every particle whose centre lies in the horizontal slab "
    "|z - h| <= band/2 around a height h is put in one of `bins` equal lateral bins over "
    "the domain's x range (all depths y together). Per bin: vz_mean = sum of vz over all "
    "particle samples in the bin / their number (a number-weighted average over particles "
    "and samples together), vz_std the standard deviation of those samples (population "
    "form, 1/n), likewise vx (the lateral component), and samples = the number of particle "
    "samples. Written at the end of the run to velocity_profiles_profile.csv, header "
    "'height [m],x [m],vz_mean [m/s],vz_std [m/s],vx_mean [m/s],vx_std [m/s],samples [1]' "
    "(x the bin centre; an empty bin has empty velocity fields). The final call takes no "
    "sample. Observables: samples (sampling calls averaged) and per height the bin extremes "
    "vz_max and vz_min and the particle samples. Accumulators are saved in checkpoints.";

const wb_param kParams[] = {
    wb::sdk::number_list("heights", "m", -HUGE_VAL, HUGE_VAL, "[0.05, 0.10]", "Heights z of the profiles."),
    wb::sdk::number("band", "m", 0, HUGE_VAL, "0.005",
                    "Thickness of the slab around each height whose particles are sampled.", true),
    wb::sdk::integer("bins", "1", 1, 100000, "30", "Number of equal lateral bins over the domain's x range."),
    average_start_param(),
};

// time sums per (height, bin) h * bins + b: count, sum vz, sum vz^2, sum vx, sum vx^2
class VelocityProfiles : public TimeAverage {
 public:
  VelocityProfiles(const wb::sdk::Params &p, const wb_host *host)
      : VelocityProfiles(p, host, numbers_param("velocity_profiles", p, "heights")) {}

  const char *analyze(const wb_state_view &v) {
    if (!v.final_call && in_window(v)) sample(v);
    if (v.final_call) write(v);
    return publish(observables());
  }

  std::string save_state() const {
    StateOut o(kTag);
    save_samples(o);
    save_sums(o);
    return o.take();
  }
  void load_state(const std::string &s) {
    StateIn in(s, kTag);
    load_samples(in);
    load_sums(in, "accumulator");
    in.done();
  }

 private:
  static constexpr const char *kTag = "velocity_profiles/1";
  static constexpr size_t kSlots = 5;

  VelocityProfiles(const wb::sdk::Params &p, const wb_host *host, std::vector<double> heights)
      : TimeAverage(p, host, heights.size() * static_cast<size_t>(p.integer("bins")), kSlots),
        heights_(std::move(heights)),
        band_(p.number("band")),
        bins_(static_cast<size_t>(p.integer("bins"))) {}

  void sample(const wb_state_view &v) {
    const char *m = "velocity_profiles";
    need(m, "x", v.x, v.n), need(m, "z", v.z, v.n);
    need(m, "vx", v.vx, v.n), need(m, "vz", v.vz, v.n);
    const double lo = v.domain_lo[0], width = v.domain_hi[0] - v.domain_lo[0];
    const double half = 0.5 * band_, per_bin = static_cast<double>(bins_) / width;
    for (size_t k = 0; k < v.n; ++k) {
      const double f = (v.x[k] - lo) * per_bin;
      if (!(f >= 0) || f > static_cast<double>(bins_)) continue;
      const size_t b = std::min(static_cast<size_t>(f), bins_ - 1);
      for (size_t h = 0; h < heights_.size(); ++h) {
        if (std::abs(v.z[k] - heights_[h]) > half) continue;
        double *a = sums(h * bins_ + b);
        a[0] += 1;
        a[1] += v.vz[k], a[2] += v.vz[k] * v.vz[k];
        a[3] += v.vx[k], a[4] += v.vx[k] * v.vx[k];
      }
    }
    count_sample();
  }

  static double mean(const double *a, int s) { return a[0] > 0 ? a[s] / a[0] : NAN; }
  static double stdev(const double *a, int s) {
    if (!(a[0] > 0)) return NAN;
    const double m = a[s] / a[0];
    return std::sqrt(std::max(0.0, a[s + 1] / a[0] - m * m));
  }

  void write(const wb_state_view &v) {
    const double lo = v.domain_lo[0];
    const double dx = (v.domain_hi[0] - v.domain_lo[0]) / static_cast<double>(bins_);
    std::string csv = "height [m],x [m],vz_mean [m/s],vz_std [m/s],vx_mean [m/s],vx_std [m/s],samples [1]\n";
    for (size_t h = 0; h < heights_.size(); ++h)
      for (size_t b = 0; b < bins_; ++b) {
        const double *a = sums(h * bins_ + b);
        csv += csv_row({heights_[h], lo + (static_cast<double>(b) + 0.5) * dx, mean(a, 1), stdev(a, 1),
                        mean(a, 3), stdev(a, 3), a[0]});
      }
    host().write_file("velocity_profiles_profile.csv", csv);
  }

  std::string observables() const {
    nlohmann::json prof = nlohmann::json::array();
    for (size_t h = 0; h < heights_.size(); ++h) {
      double vmax = -HUGE_VAL, vmin = HUGE_VAL, n = 0;
      for (size_t b = 0; b < bins_; ++b) {
        const double *a = sums(h * bins_ + b);
        n += a[0];
        if (a[0] > 0) vmax = std::max(vmax, mean(a, 1)), vmin = std::min(vmin, mean(a, 1));
      }
      nlohmann::json e = {{"height", heights_[h]}, {"particle_samples", n}};
      e["vz_max"] = n > 0 ? nlohmann::json(vmax) : nlohmann::json();
      e["vz_min"] = n > 0 ? nlohmann::json(vmin) : nlohmann::json();
      prof.push_back(e);
    }
    return nlohmann::json{{"samples", samples()}, {"profiles", prof}}.dump();
  }

  std::vector<double> heights_;
  double band_;
  size_t bins_;
};

}  // namespace

wb_model_desc velocity_profiles_model() {
  return wb::sdk::analysis_model<VelocityProfiles>("velocity_profiles", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
