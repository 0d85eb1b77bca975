// TimeAverage: the bookkeeping the time-averaging diagnostics share (velocity_profiles,
// mass_flux, granular_temperature, bed_height, circulation_rate, collisions): the
// averaging window (average_start), the sample count, per-bin time sums, the header of a
// per-sample CSV, the pieces of their checkpoint state and the observables' lifetime.
#pragma once

#include "particle_fields.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace wb::analysis {

class TimeAverage {
 public:
  std::string wb_state_buffer_;  // the SDK's checkpoint buffer (plugin_sdk.hpp, get_state)

 protected:
  // `bins` x `slots` time sums, all zero; the window starts at the parameter
  // average_start (average_start_param()).
  TimeAverage(const wb::sdk::Params &p, const wb_host *host, size_t bins, size_t slots)
      : host_(host), average_start_(p.number("average_start")), slots_(slots), sums_(bins * slots, 0.0) {}

  // Whether a sample taken at this call enters the time averages: t >= average_start,
  // half a step early so that a sample scheduled at average_start is not lost to the
  // rounding of t.
  bool in_window(const wb_state_view &v) const { return v.time >= average_start_ - 0.5 * v.dt; }

  // the `slots` sums of bin b
  double *sums(size_t b) { return &sums_[b * slots_]; }
  const double *sums(size_t b) const { return &sums_[b * slots_]; }

  // samples in the window so far
  uint64_t samples() const { return samples_; }
  void count_sample() { ++samples_; }

  // Appends one row to a per-sample CSV, after `header` on the first call (kept across a
  // resume: the flag is part of the checkpoint state).
  void append_row(const char *file, const char *header, const std::string &row) {
    std::string text;
    if (!header_) text = header;
    text += row;
    host().append_file(file, text);
    header_ = true;
  }

  // Checkpoint pieces; each model writes them in the order of its own format ("NAME/1").
  void save_samples(StateOut &o) const { o.u64(samples_); }
  void load_samples(StateIn &in) { samples_ = in.u64(); }
  void save_header(StateOut &o) const { o.u64(header_ ? 1 : 0); }
  void load_header(StateIn &in) { header_ = in.u64() != 0; }
  void save_sums(StateOut &o) const { o.vec(sums_); }
  void load_sums(StateIn &in, const char *what) { in.vec(sums_, sums_.size(), what); }

  // Returns the observables JSON text for analyze(), kept alive until the next call (the
  // lifetime plugin_abi.h gives it).
  const char *publish(std::string json) {
    observables_ = std::move(json);
    return observables_.c_str();
  }

  wb::sdk::Host host() const { return wb::sdk::Host(host_); }

 private:
  const wb_host *host_;
  double average_start_;
  size_t slots_;
  std::vector<double> sums_;
  uint64_t samples_ = 0;
  bool header_ = false;
  std::string observables_;
};

}  // namespace wb::analysis
