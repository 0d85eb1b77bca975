// bed_height: the expanded bed height from the laterally averaged solids-fraction
// profile (Tang et al. 2017, Sec. 3.4.2 / 3.5.2, Fig. 14, 20).
#include "time_average.hpp"

#include <algorithm>
#include <cmath>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Expanded bed height from the laterally averaged solids-fraction profile (Tang et al. "
    "2017, Sec. 3.4.2). Per sample the domain height is cut into slabs of thickness dz "
    "(the nearest whole number of slabs over the domain's z range), phi_k = sum of "
    "particle volumes (4/3) pi r^3 with centre in slab k / (Lx Ly dz) (Lx, Ly the domain's "
    "lateral extents). The bed height H is where the profile falls below `threshold` for "
    "the last time going up: with k the highest slab with phi_k >= threshold and slab "
    "centres z_k, H = z_k + dz (phi_k - threshold)/(phi_k - phi_{k+1}) (linear "
    "interpolation between the slab centres; the domain top when the last slab is above "
    "the threshold, 0 when none is). The default threshold 0.3 is about half the "
    "solids fraction of a random packing (0.6) and well above a fountain's or freeboard's: "
    "H is then the height of the packed/expanded bed surface. Outputs: bed_height.csv per "
    "sample, header 't [s],height [m]'; at the end bed_height_profile.csv 'z [m],eps_s [1]' "
    "(the profile averaged over the samples at t >= average_start). The final call takes "
    "no sample. Observables over the samples at t >= average_start: mean, std (population "
    "form), min, max, samples, and profile_height (H of the averaged profile). Accumulators "
    "are saved in checkpoints.";

const wb_param kParams[] = {
    wb::sdk::number("dz", "m", 0, HUGE_VAL, "0.005", "Slab thickness of the solids-fraction profile.", true),
    wb::sdk::number("threshold", "1", 0, 1, "0.3", "Solids fraction that marks the bed surface.", true),
    average_start_param(),
};

// no binned sums: the height's moments and the profile (its length known at the first
// call) are kept here
class BedHeight : public TimeAverage {
 public:
  BedHeight(const wb::sdk::Params &p, const wb_host *host)
      : TimeAverage(p, host, 0, 0), dz_(p.number("dz")), threshold_(p.number("threshold")) {}

  const char *analyze(const wb_state_view &v) {
    const size_t layers = layers_for(v, dz_);
    if (profile_.empty()) profile_.assign(layers, 0.0);
    if (profile_.size() != layers)
      throw wb::sdk::Failure("bed_height: the domain height changed during the run");
    const double dz = (v.domain_hi[2] - v.domain_lo[2]) / static_cast<double>(layers);
    if (!v.final_call) sample(v, layers, dz);
    if (v.final_call) write(v, dz);
    return publish(observables(v, dz));
  }

  std::string save_state() const {
    StateOut o(kTag);
    save_header(o);
    save_samples(o);
    o.f64(sum_), o.f64(sum2_), o.f64(min_), o.f64(max_);
    o.u64(profile_.size());
    o.vec(profile_);
    return o.take();
  }
  void load_state(const std::string &s) {
    StateIn in(s, kTag);
    load_header(in);
    load_samples(in);
    sum_ = in.f64(), sum2_ = in.f64(), min_ = in.f64(), max_ = in.f64();
    in.vec(profile_, static_cast<size_t>(in.u64()), "profile");
    in.done();
  }

 private:
  static constexpr const char *kTag = "bed_height/1";

  void sample(const wb_state_view &v, size_t layers, double dz) {
    need("bed_height", "z", v.z, v.n), need("bed_height", "radius", v.radius, v.n);
    need("bed_height", "x", v.x, v.n), need("bed_height", "y", v.y, v.n);
    const std::vector<double> phi = solids_profile(v, layers);
    const double h = bed_height_of(phi, v.domain_lo[2], dz, threshold_);
    if (in_window(v)) {
      count_sample();
      sum_ += h, sum2_ += h * h;
      min_ = std::min(min_, h), max_ = std::max(max_, h);
      for (size_t k = 0; k < layers; ++k) profile_[k] += phi[k];
    }
    append_row("bed_height.csv", "t [s],height [m]\n", csv_row({v.time, h}));
  }

  std::vector<double> mean_profile() const {
    std::vector<double> p = profile_;
    for (double &x : p) x = samples() ? x / static_cast<double>(samples()) : 0.0;
    return p;
  }

  void write(const wb_state_view &v, double dz) const {
    std::string csv = "z [m],eps_s [1]\n";
    const std::vector<double> p = mean_profile();
    for (size_t k = 0; k < p.size(); ++k)
      csv += csv_row({v.domain_lo[2] + (static_cast<double>(k) + 0.5) * dz, samples() ? p[k] : NAN});
    host().write_file("bed_height_profile.csv", csv);
  }

  std::string observables(const wb_state_view &v, double dz) const {
    if (samples() == 0) return nlohmann::json{{"samples", 0}}.dump();
    const double n = static_cast<double>(samples()), mean = sum_ / n;
    return nlohmann::json{{"samples", samples()},
                          {"mean", mean},
                          {"std", std::sqrt(std::max(0.0, sum2_ / n - mean * mean))},
                          {"min", min_},
                          {"max", max_},
                          {"profile_height", bed_height_of(mean_profile(), v.domain_lo[2], dz, threshold_)}}
        .dump();
  }

  double dz_, threshold_;
  double sum_ = 0, sum2_ = 0, min_ = HUGE_VAL, max_ = -HUGE_VAL;
  std::vector<double> profile_;
};

}  // namespace

wb_model_desc bed_height_model() {
  return wb::sdk::analysis_model<BedHeight>("bed_height", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
