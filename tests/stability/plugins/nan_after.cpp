// Test-only plugin (built as a MODULE library in the test build folder, never installed
// or placed in the build's plugin folder): a contact.normal model that behaves as a
// linear spring, fn = k delta for overlap delta = -gap > 0, until its compute function
// has been called `after` times, and returns NaN for every pair from then on.
//
// The kernel calls a normal stage once per batch of pairs in range: once at start-up
// (the first force evaluation, "call 0") and once per step while one pair batch is in
// contact. For two particles in contact from t = 0, call c is the force evaluation of
// step c, so the kernel must report the non-finite force at step `after`.
#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace {

class NanAfter {
 public:
  NanAfter(const wb::sdk::Params &p, const wb_host *)
      : k_(p.number("k")), after_(static_cast<std::uint64_t>(p.integer("after"))) {}

  void compute(const wb_pair_batch &b) const {
    const bool poison = calls_++ >= after_;
    for (size_t q = 0; q < b.n; ++q)
      b.fn[q] += poison ? std::numeric_limits<double>::quiet_NaN() : k_ * std::max(-b.gap[q], 0.0);
  }

 private:
  double k_;
  std::uint64_t after_;
  mutable std::uint64_t calls_ = 0;  // compute is const in the SDK's adapter
};

const wb_param kParams[] = {
    wb::sdk::number("k", "N/m", 0.0, HUGE_VAL, "1000", "spring stiffness", true),
    wb::sdk::integer("after", "1", 0, 1e9, "10", "compute calls before the force turns NaN"),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<NanAfter>(WB_STAGE_CONTACT_NORMAL, "nan_after", "1.0.0",
                                  "test model: a linear spring that returns NaN after a number of calls",
                                  kParams),
};

}  // namespace

WB_DEFINE_PLUGIN("stability_test", kModels)
