// collisions: share of particles in contact with another particle and with a wall over
// time, and contact counts (Tang et al. 2017, Fig. 27b).
#include "time_average.hpp"

#include <algorithm>
#include <cmath>

namespace wb::analysis {
namespace {

const char kDoc[] =
    "Contacts per sample from the active pairs of the last force evaluation (the state "
    "view's pair list, particle pairs and wall pairs): a pair is a contact when its "
    "surface gap < contact_gap (default 0: overlapping; a liquid bridge across a positive "
    "gap is not a contact). Per sample: contacts_particle and contacts_wall (pair counts), "
    "share_particle = particles with at least one particle contact / N, share_wall = "
    "particles touching at least one wall / N, share_any = particles with any contact / N "
    "(Tang et al. 2017 Fig. 27b: the percentage of colliding particles), coordination = 2 "
    "contacts_particle / N (mean particle contacts per particle); N the particles in the "
    "domain. Output collisions.csv, header 't [s],particles [1],share_particle [1],"
    "share_wall [1],share_any [1],contacts_particle [1],contacts_wall [1],coordination "
    "[1]'. The final call takes no sample. Observables: means over the samples at t >= "
    "average_start of share_particle, share_wall, share_any, coordination, and samples. "
    "Accumulators are saved in checkpoints.";

const wb_param kParams[] = {
    wb::sdk::number("contact_gap", "m", -HUGE_VAL, HUGE_VAL, "0",
                    "A pair with surface gap below this is a contact."),
    average_start_param(),
};

// one bin of time sums: share_particle, share_wall, share_any, coordination (the
// observables are their means)
class Collisions : public TimeAverage {
 public:
  Collisions(const wb::sdk::Params &p, const wb_host *host)
      : TimeAverage(p, host, 1, 4), contact_gap_(p.number("contact_gap")) {}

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
  static constexpr const char *kTag = "collisions/1";

  void sample(const wb_state_view &v) {
    const char *m = "collisions";
    need(m, "pair_i", v.pair_i, v.n_pairs), need(m, "pair_j", v.pair_j, v.n_pairs);
    need(m, "pair_is_wall", v.pair_is_wall, v.n_pairs), need(m, "pair_gap", v.pair_gap, v.n_pairs);
    // bit 0: touches a particle, bit 1: touches a wall
    touch_.assign(v.n, 0);
    double pp = 0, pw = 0;
    for (size_t q = 0; q < v.n_pairs; ++q) {
      if (!(v.pair_gap[q] < contact_gap_)) continue;
      const uint32_t i = v.pair_i[q];
      if (i >= v.n)
        throw wb::sdk::Failure("collisions: pair " + std::to_string(q) + " names particle " +
                               std::to_string(i) + " of " + std::to_string(v.n));
      if (v.pair_is_wall[q]) {
        touch_[i] |= 2, pw += 1;
      } else {
        const uint32_t j = v.pair_j[q];
        if (j >= v.n)
          throw wb::sdk::Failure("collisions: pair " + std::to_string(q) + " names particle " +
                                 std::to_string(j) + " of " + std::to_string(v.n));
        touch_[i] |= 1, touch_[j] |= 1, pp += 1;
      }
    }
    double with_p = 0, with_w = 0, with_any = 0;
    for (uint8_t t : touch_) with_p += t & 1, with_w += (t >> 1) & 1, with_any += t != 0;
    const double n = static_cast<double>(v.n), inv = v.n ? 1.0 / n : 0.0;
    const double parts[4] = {with_p * inv, with_w * inv, with_any * inv, 2 * pp * inv};
    if (in_window(v)) {
      count_sample();
      for (size_t q = 0; q < 4; ++q) sums(0)[q] += parts[q];
    }
    append_row("collisions.csv",
               "t [s],particles [1],share_particle [1],share_wall [1],share_any [1],"
               "contacts_particle [1],contacts_wall [1],coordination [1]\n",
               csv_row({v.time, n, parts[0], parts[1], parts[2], pp, pw, parts[3]}));
  }

  std::string observables() const {
    nlohmann::json o = {{"samples", samples()}};
    const char *names[4] = {"share_particle", "share_wall", "share_any", "coordination"};
    for (size_t q = 0; q < 4; ++q)
      o[names[q]] =
          samples() ? nlohmann::json(sums(0)[q] / static_cast<double>(samples())) : nlohmann::json();
    return o.dump();
  }

  double contact_gap_;
  std::vector<uint8_t> touch_;  // scratch of one sample
};

}  // namespace

wb_model_desc collisions_model() {
  return wb::sdk::analysis_model<Collisions>("collisions", "1.0.0", kDoc, kParams);
}

}  // namespace wb::analysis
