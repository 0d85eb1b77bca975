// circulation_rate: solids circulation rate by the Geldart counter-current model
// (Geldart et al. 1986; Tang et al. 2017, Eq. 26, Fig. 25).
#include "time_average.hpp"

#include <algorithm>
#include <cmath>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Solids circulation rate by the counter-current model of Geldart et al. (1986) as "
    "Tang et al. 2017 Eq. 26 write it: m_dot = rho_p eps_s,b f_neg |v_neg| A_d (kg/s). The "
    "parts, per sample: the bed region is the particles with centre below the expanded bed "
    "height H, measured as bed_height does (slabs of thickness dz, threshold on the "
    "laterally averaged solids fraction); A_d = Lx Ly, the domain's cross-section (the "
    "distributor plate); eps_s,b = V_b / (A_d H), the bulk solids fraction of the bed, V_b "
    "the particle volume of the bed region; f_neg = V_neg / V_b, the fraction of the bed "
    "(by particle volume) moving downward (vz < 0); |v_neg| = sum over downward bed "
    "particles of V_k |vz_k| / V_neg, their volume-weighted mean downward speed; rho_p = "
    "the bed's particle mass / V_b. For equal densities m_dot = sum over downward bed "
    "particles of m_k |vz_k| / H: the downward solids flow averaged over the bed height. "
    "A sample without a bed (H = 0) has a rate of 0. Output circulation_rate.csv, header "
    "'t [s],rate [kg/s],bed_height [m],eps_s_bulk [1],f_neg [1],v_neg [m/s]'. The final "
    "call takes no sample. Observables: means over the samples at t >= average_start of "
    "rate, bed_height, eps_s_bulk, f_neg, v_neg, and samples. Accumulators are saved in "
    "checkpoints.";

const wb_param kParams[] = {
    wb::sdk::number("dz", "m", 0, HUGE_VAL, "0.005",
                    "Slab thickness of the solids-fraction profile giving the bed height.", true),
    wb::sdk::number("threshold", "1", 0, 1, "0.3",
                    "Solids fraction that marks the bed surface (as bed_height).", true),
    average_start_param(),
};

// one bin of time sums: rate, bed_height, eps_s_bulk, f_neg, v_neg (the observables are
// their means)
class CirculationRate : public TimeAverage {
 public:
  CirculationRate(const wb::sdk::Params &p, const wb_host *host)
      : TimeAverage(p, host, 1, 5), dz_(p.number("dz")), threshold_(p.number("threshold")) {}

  const char *analyze(const wb_state_view &v) {
    if (!v.final_call) sample(v);
    return publish(observables());
  }

  std::string save_state() const {
    StateOut o(kTag);
    save_header(o);
    save_samples(o);
    save_sums(o);
    return o.take();
  }
  void load_state(const std::string &s) {
    StateIn in(s, kTag);
    load_header(in);
    load_samples(in);
    load_sums(in, "mean");
    in.done();
  }

 private:
  static constexpr const char *kTag = "circulation_rate/1";

  void sample(const wb_state_view &v) {
    const char *m = "circulation_rate";
    need(m, "x", v.x, v.n), need(m, "y", v.y, v.n), need(m, "z", v.z, v.n);
    need(m, "vz", v.vz, v.n), need(m, "radius", v.radius, v.n), need(m, "mass", v.mass, v.n);
    const size_t layers = layers_for(v, dz_);
    const double dz = (v.domain_hi[2] - v.domain_lo[2]) / static_cast<double>(layers);
    const double h = bed_height_of(solids_profile(v, layers), v.domain_lo[2], dz, threshold_);
    const double area = (v.domain_hi[0] - v.domain_lo[0]) * (v.domain_hi[1] - v.domain_lo[1]);
    double vb = 0, mb = 0, vneg = 0, vneg_speed = 0;
    for (size_t k = 0; k < v.n; ++k) {
      if (!(v.z[k] < h) || v.x[k] < v.domain_lo[0] || v.x[k] > v.domain_hi[0] || v.y[k] < v.domain_lo[1] ||
          v.y[k] > v.domain_hi[1] || v.z[k] < v.domain_lo[2])
        continue;
      const double vol = sphere_volume(v.radius[k]);
      vb += vol, mb += v.mass[k];
      if (v.vz[k] < 0) vneg += vol, vneg_speed -= vol * v.vz[k];
    }
    double eps = 0, f_neg = 0, v_neg = 0, rate = 0;
    if (h > 0 && vb > 0) {
      eps = vb / (area * h);
      f_neg = vneg / vb;
      v_neg = vneg > 0 ? vneg_speed / vneg : 0.0;
      rate = (mb / vb) * eps * f_neg * v_neg * area;
    }
    if (in_window(v)) {
      count_sample();
      const double parts[5] = {rate, h, eps, f_neg, v_neg};
      for (size_t q = 0; q < 5; ++q) sums(0)[q] += parts[q];
    }
    append_row("circulation_rate.csv",
               "t [s],rate [kg/s],bed_height [m],eps_s_bulk [1],f_neg [1],v_neg [m/s]\n",
               csv_row({v.time, rate, h, eps, f_neg, v_neg}));
  }

  std::string observables() const {
    nlohmann::json o = {{"samples", samples()}};
    const char *names[5] = {"rate", "bed_height", "eps_s_bulk", "f_neg", "v_neg"};
    for (size_t q = 0; q < 5; ++q)
      o[names[q]] =
          samples() ? nlohmann::json(sums(0)[q] / static_cast<double>(samples())) : nlohmann::json();
    return o.dump();
  }

  double dz_, threshold_;
};

}  // namespace

wb_model_desc circulation_rate_model() {
  return wb::sdk::analysis_model<CirculationRate>("circulation_rate", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
