// Stage timers: every stage of the time loop is timed (calls, items, seconds).
// Seconds are summed over threads for the threaded stages (thread-seconds).
#pragma once

#include <wetbed/plugin_abi.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace wetbed {

class Timers {
 public:
  using clock = std::chrono::steady_clock;
  int add(const std::string &name);  // returns the timer index
  void record(int t, double seconds, std::uint64_t items, std::uint64_t calls = 1) {
    auto &e = entries_[static_cast<std::size_t>(t)];
    e.seconds += seconds;
    e.items += items;
    e.calls += calls;
  }
  struct Entry {
    std::string name;
    std::uint64_t calls = 0, items = 0;
    double seconds = 0;
  };
  const std::vector<Entry> &entries() const { return entries_; }
  // Checkpoints: restores an entry's totals (the timer of the same index and name).
  void restore(int t, const Entry &e) { entries_[static_cast<std::size_t>(t)] = e; }
  double total_seconds() const;
  // {"name": {"calls", "items", "seconds", "share", "ns_per_item"}, ...}
  nlohmann::json to_json() const;
  // views for wb_state_view (names point into this object)
  void fill_views(std::vector<wb_stage_timing> &out) const;

 private:
  std::vector<Entry> entries_;
};

// Seconds of the steady clock since t0: every elapsed time the kernel and the app measure.
inline double seconds_since(Timers::clock::time_point t0) {
  return std::chrono::duration<double>(Timers::clock::now() - t0).count();
}

// Scoped measurement: Timers::record on destruction.
class ScopedTimer {
 public:
  ScopedTimer(Timers &t, int idx, std::uint64_t items = 0)
      : t_(t), idx_(idx), items_(items), start_(Timers::clock::now()) {}
  ~ScopedTimer() { t_.record(idx_, seconds_since(start_), items_); }
  void set_items(std::uint64_t n) { items_ = n; }
  ScopedTimer(const ScopedTimer &) = delete;
  ScopedTimer &operator=(const ScopedTimer &) = delete;

 private:
  Timers &t_;
  int idx_;
  std::uint64_t items_;
  Timers::clock::time_point start_;
};

}  // namespace wetbed
