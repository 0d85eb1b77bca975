// force_ratio: liquid-bridge force over contact force as a function of the local solids
// fraction (Tang et al. 2017, Fig. 10), time-averaged.
#include "analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Ratio of liquid-bridge force to contact force against the local solids fraction "
    "(Tang et al. 2017 Fig. 10), averaged over the run's samples. Per sample and "
    "particle i: F_lb,i = |sum of the cohesion stage's pair forces on i| (capillary + "
    "lubrication) and F_c,i = |sum of the contact stages' pair forces on i| (normal + "
    "tangential + rolling), from the state view's force split; the local solids fraction "
    "phi_i is the solid volume of the particles whose centres lie in i's cell of a grid "
    "over the domain (cells of about CELL_SIZE, default 4 x the mean diameter, sized to "
    "fit the domain exactly) over the cell volume. Particles are binned by phi into BINS "
    "equal bins on [0, PHI_MAX]; per bin the output is ratio = sum F_lb / sum F_c over "
    "all particles and samples in the bin (the ratio of the time-averaged mean forces; "
    "bins without contact force give ratio nan), with the mean forces and the "
    "sample count. Written at the end to FILE (default force_ratio_profile.csv): "
    "phi [1] (bin centre), ratio [1], mean_liquid_force [N], mean_contact_force [N], "
    "samples [1]. Observables: overall_ratio (all particles), samples.";

const wb_param kParams[] = {
    wb::sdk::text("file", "\"force_ratio_profile.csv\"", "CSV file below the run's output folder."),
    wb::sdk::number("cell_size", "m", 0.0, HUGE_VAL, "0",
                    "edge of the solids-fraction cells; 0: 4 x the mean particle diameter"),
    wb::sdk::integer("bins", "1", 1, 1000, "13", "number of solids-fraction bins"),
    wb::sdk::number("phi_max", "1", 0.0, 1.0, "0.65", "upper end of the solids-fraction axis", true),
};

class ForceRatio {
 public:
  ForceRatio(const wb::sdk::Params &p, const wb_host *host)
      : host_(host),
        file_(p.text("file")),
        cell_(p.number("cell_size")),
        bins_(static_cast<size_t>(p.integer("bins"))),
        phi_max_(p.number("phi_max")),
        lb_(bins_, 0.0),
        c_(bins_, 0.0),
        count_(bins_, 0) {
    check_relative("force_ratio", "file", file_);
  }

  const char *analyze(const wb_state_view &v) {
    const char *m = "force_ratio";
    need(m, "contact_fx", v.contact_fx, v.n), need(m, "cohesion_fx", v.cohesion_fx, v.n);
    need(m, "radius", v.radius, v.n);
    if (v.n > 0 && (!called_ || v.step != last_step_)) sample(v);
    called_ = true;
    last_step_ = v.step;
    if (v.final_call) write_profile();
    const double total_c = sum(c_), total_lb = sum(lb_);
    observables_ = "{\"overall_ratio\":" + (total_c > 0 ? fmt_g17(total_lb / total_c) : std::string("null")) +
                   ",\"samples\":" + std::to_string(samples_) + "}";
    return observables_.c_str();
  }

  std::string wb_state_buffer_;
  std::string save_state() const {
    return nlohmann::json{{"called", called_}, {"last_step", last_step_}, {"samples", samples_}, {"lb", lb_},
                          {"c", c_},           {"count", count_}}
        .dump();
  }
  void load_state(const std::string &s) {
    const auto j = nlohmann::json::parse(s);
    called_ = j.at("called").get<bool>();
    last_step_ = j.at("last_step").get<uint64_t>();
    samples_ = j.at("samples").get<uint64_t>();
    lb_ = j.at("lb").get<std::vector<double>>();
    c_ = j.at("c").get<std::vector<double>>();
    count_ = j.at("count").get<std::vector<uint64_t>>();
  }

 private:
  static double sum(const std::vector<double> &a) {
    double s = 0;
    for (double x : a) s += x;
    return s;
  }

  void sample(const wb_state_view &v) {
    double h = cell_;
    if (!(h > 0)) {
      double d = 0;
      for (size_t k = 0; k < v.n; ++k) d += 2 * v.radius[k];
      h = 4 * d / static_cast<double>(v.n);
    }
    size_t nc[3];
    double dx[3];
    for (int a = 0; a < 3; ++a) {
      const double len = v.domain_hi[a] - v.domain_lo[a];
      nc[a] = static_cast<size_t>(std::max(1.0, std::round(len / h)));
      dx[a] = len / static_cast<double>(nc[a]);
    }
    const double cell_volume = dx[0] * dx[1] * dx[2];
    std::vector<double> solid(nc[0] * nc[1] * nc[2], 0.0);
    std::vector<size_t> cell_of(v.n);
    const double *pos[3] = {v.x, v.y, v.z};
    for (size_t k = 0; k < v.n; ++k) {
      size_t c = 0;
      for (int a = 2; a >= 0; --a) {
        const double f = std::floor((pos[a][k] - v.domain_lo[a]) / dx[a]);
        const size_t i = static_cast<size_t>(std::clamp(f, 0.0, static_cast<double>(nc[a] - 1)));
        c = c * nc[a] + i;
      }
      cell_of[k] = c;
      const double r = v.radius[k];
      solid[c] += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
    for (size_t k = 0; k < v.n; ++k) {
      const double phi = solid[cell_of[k]] / cell_volume;
      const size_t b = std::min(
          bins_ - 1, static_cast<size_t>(std::max(0.0, phi / phi_max_ * static_cast<double>(bins_))));
      lb_[b] += std::hypot(v.cohesion_fx[k], v.cohesion_fy[k], v.cohesion_fz[k]);
      c_[b] += std::hypot(v.contact_fx[k], v.contact_fy[k], v.contact_fz[k]);
      ++count_[b];
    }
    ++samples_;
  }

  void write_profile() const {
    std::string out = "phi [1],ratio [1],mean_liquid_force [N],mean_contact_force [N],samples [1]\n";
    for (size_t b = 0; b < bins_; ++b) {
      const double centre = (static_cast<double>(b) + 0.5) * phi_max_ / static_cast<double>(bins_);
      const double n = static_cast<double>(count_[b]);
      out += fmt_g17(centre) + ',' + (c_[b] > 0 ? fmt_g17(lb_[b] / c_[b]) : std::string("nan")) + ',' +
             (count_[b] ? fmt_g17(lb_[b] / n) : std::string("nan")) + ',' +
             (count_[b] ? fmt_g17(c_[b] / n) : std::string("nan")) + ',' + std::to_string(count_[b]) + '\n';
    }
    wb::sdk::Host(host_).write_file(file_, out);
  }

  const wb_host *host_;
  std::string file_;
  double cell_;
  size_t bins_;
  double phi_max_;
  std::vector<double> lb_, c_;
  std::vector<uint64_t> count_;
  bool called_ = false;
  uint64_t last_step_ = 0, samples_ = 0;
  std::string observables_ = "{}";
};

}  // namespace

wb_model_desc force_ratio_model() {
  return wb::sdk::analysis_model<ForceRatio>("force_ratio", "1.0.0", kDoc, kParams, WB_VIEW_FORCE_SPLIT);
}

}  // namespace wb::analysis
