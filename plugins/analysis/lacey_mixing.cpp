// lacey_mixing: the Lacey mixing index of two labelled particle groups over time
// (Lacey 1954; Tang et al. 2017, Eq. 27-28, Fig. 26/27a).
#include "particle_fields.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Lacey mixing index M = (s0^2 - s^2) / (s0^2 - sR^2) (Lacey 1954; Tang et al. 2017 Eq. "
    "27 prints s where s^2 is meant). Labels: at the first sample at t >= label_time every "
    "particle then in the domain gets type 0 or 1 by `rule`: lower_upper (default) = the "
    "floor(N/2) particles with the lowest z are type 0, the rest type 1 (halves by "
    "particle count, ties by id); left_right = the same along x; set = type 0 for particle "
    "set 0, type 1 for any other set. Particles inserted later carry no label and are not "
    "counted. Estimator, per sample: labelled particles are binned by centre into the "
    "sample grid [nx, ny, nz] over the domain box; only cells with n_i >= min_particles "
    "are used (N of them); c_i = n_1,i / n_i the type-1 fraction of cell i, c = sum n_1,i / "
    "sum n_i over the used cells, s^2 = sum_i (c_i - c)^2 / (N - 1) (Tang Eq. 28), s0^2 = "
    "c (1 - c) (fully segregated), sR^2 = c (1 - c) / n_bar with n_bar = sum n_i / N the "
    "mean occupancy of the used cells (fully random). With this estimator a perfectly "
    "segregated bed with c = 1/2 in equally filled cells reads M = -1/((N-1)(1 - 1/n_bar)), "
    "slightly below 0, and a random binomial arrangement reads 1 up to sampling noise. A "
    "sample with N < 2 or c in {0, 1} has no M (empty fields). Output lacey_mixing.csv, "
    "header 't [s],M [1],s2 [1],s0_2 [1],sR_2 [1],c [1],cells [1],particles [1]', one row "
    "per sample from the labelling on. The final call takes no sample. Observables: "
    "final_M, equilibrium_M (mean of M over the samples at t >= settle_time, the dynamic "
    "balance after mixing), equilibrium_samples, label_time (the time labels were given), "
    "labelled (particles). Labels and averages are saved in checkpoints.";

const wb_param kParams[] = {
    wb::sdk::integer_list("cells", 1, 1e6, "[15, 1, 50]",
                          "Sample grid [nx, ny, nz] over the domain box (default: 10 mm cells "
                          "across Tang's 0.15 x 0.02 x 0.5 m single-spout bed)."),
    wb::sdk::integer("min_particles", "1", 2, 1e9, "5",
                     "Labelled particles a sample cell needs to be used (at least 2: with "
                     "one particle per cell sR^2 = s0^2 and M is undefined)."),
    wb::sdk::choice("rule", "lower_upper|left_right|set", "\"lower_upper\"",
                    "How particles are labelled at label_time (see the model's doc)."),
    wb::sdk::number("label_time", "s", 0, HUGE_VAL, "0",
                    "Labels are given at the first sample at t >= label_time."),
    wb::sdk::number("settle_time", "s", 0, HUGE_VAL, "0",
                    "equilibrium_M averages the samples at t >= settle_time (Tang: M is "
                    "constant after about 4 s)."),
};

class LaceyMixing {
 public:
  LaceyMixing(const wb::sdk::Params &p, const wb_host *host)
      : host_(host),
        cells_(cells_param("lacey_mixing", p)),
        min_n_(static_cast<double>(p.integer("min_particles"))),
        rule_(p.text("rule")),
        label_time_(p.number("label_time")),
        settle_time_(p.number("settle_time")) {
    if (min_n_ < 2)
      throw wb::sdk::Failure("lacey_mixing: parameter 'min_particles' = " + fmt_g17(min_n_) +
                             " must be >= 2 (with one particle per cell sR^2 = s0^2)");
  }

  const char *analyze(const wb_state_view &v) {
    if (!v.final_call && v.time >= label_time_ - 0.5 * v.dt) {
      if (!labelled_) label(v);
      sample(v);
    }
    observables_ = observables();
    return observables_.c_str();
  }

  std::string save_state() const {
    StateOut o(kTag);
    o.u64(labelled_ ? 1 : 0);
    o.u64(header_ ? 1 : 0);
    o.f64(labelled_at_);
    std::vector<uint64_t> flat;
    for (const auto &[id, t] : label_) flat.push_back(id), flat.push_back(t);
    o.u64(flat.size());
    o.vec(flat);
    o.f64(eq_sum_), o.u64(eq_n_), o.f64(last_m_);
    return o.take();
  }
  void load_state(const std::string &s) {
    StateIn in(s, kTag);
    labelled_ = in.u64() != 0;
    header_ = in.u64() != 0;
    labelled_at_ = in.f64();
    std::vector<uint64_t> flat;
    in.vec(flat, static_cast<size_t>(in.u64()), "label");
    label_.clear();
    for (size_t k = 0; k + 1 < flat.size(); k += 2) label_[flat[k]] = static_cast<uint8_t>(flat[k + 1]);
    eq_sum_ = in.f64(), eq_n_ = in.u64(), last_m_ = in.f64();
    in.done();
  }
  std::string wb_state_buffer_;

 private:
  static constexpr const char *kTag = "lacey_mixing/1";

  void label(const wb_state_view &v) {
    need("lacey_mixing", "id", v.id, v.n);
    if (rule_ == "set") {
      need("lacey_mixing", "set", v.set, v.n);
      for (size_t k = 0; k < v.n; ++k) label_[v.id[k]] = v.set[k] == 0 ? 0 : 1;
    } else {
      const double *coord = rule_ == "left_right" ? v.x : v.z;
      need("lacey_mixing", rule_ == "left_right" ? "x" : "z", coord, v.n);
      std::vector<size_t> order(v.n);
      std::iota(order.begin(), order.end(), size_t{0});
      std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return coord[a] != coord[b] ? coord[a] < coord[b] : v.id[a] < v.id[b];
      });
      for (size_t r = 0; r < order.size(); ++r) label_[v.id[order[r]]] = r < v.n / 2 ? 0 : 1;
    }
    labelled_ = true;
    labelled_at_ = v.time;
  }

  void sample(const wb_state_view &v) {
    const char *m = "lacey_mixing";
    need(m, "x", v.x, v.n), need(m, "y", v.y, v.n), need(m, "z", v.z, v.n);
    const SampleGrid g(cells_, v.domain_lo, v.domain_hi);
    count_.assign(2 * g.size(), 0.0);
    for (size_t k = 0; k < v.n; ++k) {
      const auto it = label_.find(v.id[k]);
      if (it == label_.end()) continue;
      const size_t c = g.cell(v.x[k], v.y[k], v.z[k]);
      if (c == SampleGrid::kOutside) continue;
      count_[2 * c] += 1, count_[2 * c + 1] += it->second;
    }
    double n_sum = 0, n1_sum = 0, used = 0;
    for (size_t c = 0; c < g.size(); ++c)
      if (count_[2 * c] >= min_n_) n_sum += count_[2 * c], n1_sum += count_[2 * c + 1], used += 1;
    double s2 = NAN, s02 = NAN, sr2 = NAN, c_bar = NAN, mix = NAN;
    if (used >= 2) {
      c_bar = n1_sum / n_sum;
      double dev = 0;
      for (size_t c = 0; c < g.size(); ++c)
        if (count_[2 * c] >= min_n_) {
          const double d = count_[2 * c + 1] / count_[2 * c] - c_bar;
          dev += d * d;
        }
      s2 = dev / (used - 1);
      s02 = c_bar * (1 - c_bar);
      sr2 = s02 / (n_sum / used);
      if (s02 > 0) mix = (s02 - s2) / (s02 - sr2);
    }
    if (std::isfinite(mix)) {
      last_m_ = mix;
      if (v.time >= settle_time_ - 0.5 * v.dt) eq_sum_ += mix, ++eq_n_;
    }
    std::string row;
    if (!header_) row = "t [s],M [1],s2 [1],s0_2 [1],sR_2 [1],c [1],cells [1],particles [1]\n";
    row += csv_row({v.time, mix, s2, s02, sr2, c_bar, used, n_sum});
    wb::sdk::Host(host_).append_file("lacey_mixing.csv", row);
    header_ = true;
  }

  std::string observables() const {
    auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    return nlohmann::json{{"final_M", num(last_m_)},
                          {"equilibrium_M", num(eq_n_ ? eq_sum_ / static_cast<double>(eq_n_) : NAN)},
                          {"equilibrium_samples", eq_n_},
                          {"label_time", labelled_ ? nlohmann::json(labelled_at_) : nlohmann::json()},
                          {"labelled", label_.size()}}
        .dump();
  }

  const wb_host *host_;
  std::array<size_t, 3> cells_;
  double min_n_;
  std::string rule_;
  double label_time_, settle_time_;
  bool labelled_ = false, header_ = false;
  double labelled_at_ = 0;
  std::unordered_map<uint64_t, uint8_t> label_;
  double eq_sum_ = 0, last_m_ = NAN;
  uint64_t eq_n_ = 0;
  std::vector<double> count_;  // scratch: per cell n, n_1
  std::string observables_;
};

}  // namespace

wb_model_desc lacey_mixing_model() {
  return wb::sdk::analysis_model<LaceyMixing>("lacey_mixing", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
