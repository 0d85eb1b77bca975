// bridges: liquid-bridge count, liquid budget and coordination over time.
#include "analysis.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Liquid bridges over time as CSV (FILE, default bridges.csv), one row per call: "
    "t [s], bridges [1] (particle-particle + particle-wall), wall_bridges [1], "
    "liquid_bridges [m^3] (sum of the bridge volumes), liquid_films [m^3] (free films), "
    "liquid_removed [m^3] (carried out through outlets), liquid_total [m^3] = bridges + "
    "films + removed, coordination [1] = (2 N_pp + N_pw) / N, the mean number of bridges "
    "per particle (N particles in the domain), conservation_error [1] = |liquid_total - "
    "liquid_initial| / liquid_initial (round-off only: the kernel moves liquid between "
    "films and bridges, never creates or loses it). Needs a cohesion stage "
    "(effects.cohesion). Observables: liquid_initial, final_bridges, mean_bridges, "
    "final_coordination, mean_coordination, max_conservation_error. A final call at the "
    "step of the previous call adds no duplicate row.";

const wb_param kParams[] = {
    wb::sdk::text("file", "\"bridges.csv\"", "CSV file below the run's output folder."),
};

class Bridges {
 public:
  Bridges(const wb::sdk::Params &p, const wb_host *host) : host_(host), file_(p.text("file")) {
    check_relative("bridges", "file", file_);
  }

  const char *analyze(const wb_state_view &v) {
    if (called_ && v.step == last_step_) return observables_.c_str();
    if (!v.liquid && v.n > 0)
      throw wb::sdk::Failure("bridges: the scene has no liquid (it needs effects.cohesion)");
    need("bridges", "pair_bridge_volume", v.pair_bridge_volume, v.n_pairs);
    size_t wall = 0;
    for (size_t k = 0; k < v.n_pairs; ++k)
      if (v.pair_is_wall[k] && v.pair_bridge_volume[k] > 0) ++wall;
    const size_t pp = v.n_bridges - std::min(wall, v.n_bridges);
    const double coord =
        v.n > 0 ? (2.0 * static_cast<double>(pp) + static_cast<double>(wall)) / static_cast<double>(v.n)
                : 0.0;
    const double total = v.liquid_in_bridges + v.liquid_in_films + v.liquid_removed;
    const double err = v.liquid_initial > 0 ? std::abs(total - v.liquid_initial) / v.liquid_initial : 0.0;
    max_err_ = std::max(max_err_, err);
    ++samples_;
    sum_bridges_ += static_cast<double>(v.n_bridges);
    sum_coord_ += coord;

    std::string row;
    if (!called_)
      row =
          "t [s],bridges [1],wall_bridges [1],liquid_bridges [m^3],liquid_films [m^3],"
          "liquid_removed [m^3],liquid_total [m^3],coordination [1],conservation_error [1]\n";
    row += fmt_g17(v.time) + ',' + std::to_string(v.n_bridges) + ',' + std::to_string(wall) + ',' +
           fmt_g17(v.liquid_in_bridges) + ',' + fmt_g17(v.liquid_in_films) + ',' + fmt_g17(v.liquid_removed) +
           ',' + fmt_g17(total) + ',' + fmt_g17(coord) + ',' + fmt_g17(err) + '\n';
    wb::sdk::Host(host_).append_file(file_, row);
    called_ = true;
    last_step_ = v.step;
    const double ns = static_cast<double>(samples_);
    observables_ = "{\"liquid_initial\":" + fmt_g17(v.liquid_initial) +
                   ",\"final_bridges\":" + std::to_string(v.n_bridges) +
                   ",\"mean_bridges\":" + fmt_g17(sum_bridges_ / ns) +
                   ",\"final_coordination\":" + fmt_g17(coord) +
                   ",\"mean_coordination\":" + fmt_g17(sum_coord_ / ns) +
                   ",\"max_conservation_error\":" + fmt_g17(max_err_) + "}";
    return observables_.c_str();
  }

  // checkpoints: the running sums and where the CSV stands
  std::string wb_state_buffer_;
  std::string save_state() const {
    return nlohmann::json{{"called", called_},           {"last_step", last_step_},
                          {"samples", samples_},         {"max_err", max_err_},
                          {"sum_bridges", sum_bridges_}, {"sum_coord", sum_coord_},
                          {"observables", observables_}}
        .dump();
  }
  void load_state(const std::string &s) {
    const auto j = nlohmann::json::parse(s);
    called_ = j.at("called").get<bool>();
    last_step_ = j.at("last_step").get<uint64_t>();
    samples_ = j.at("samples").get<uint64_t>();
    max_err_ = j.at("max_err").get<double>();
    sum_bridges_ = j.at("sum_bridges").get<double>();
    sum_coord_ = j.at("sum_coord").get<double>();
    observables_ = j.at("observables").get<std::string>();
  }

 private:
  const wb_host *host_;
  std::string file_;
  bool called_ = false;
  uint64_t last_step_ = 0, samples_ = 0;
  double max_err_ = 0, sum_bridges_ = 0, sum_coord_ = 0;
  std::string observables_ = "{}";
};

}  // namespace

wb_model_desc bridges_model() { return wb::sdk::analysis_model<Bridges>("bridges", "1.0.0", kDoc, kParams); }

}  // namespace wb::analysis
