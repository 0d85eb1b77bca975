// A valid library whose models fail at run time, through the SDK adapters:
//   throws_in_create: the constructor throws; create must return non-zero with the
//                     message, which the host turns into a wetbed::PluginError.
//   fails_in_compute: compute throws for a pair with a positive gap; compute_pairs
//                     must return non-zero with the message and leave the process alive.
#include <wetbed/plugin_sdk.hpp>

#include <string>

namespace {

class ThrowsInCreate {
 public:
  ThrowsInCreate(const wb::sdk::Params &p, const wb_host *) {
    throw wb::sdk::Failure("refusing k = " + std::to_string(p.number("k")) + " on purpose");
  }
  void compute(const wb_pair_batch &) const {}
};

class FailsInCompute {
 public:
  FailsInCompute(const wb::sdk::Params &, const wb_host *) {}
  void compute(const wb_pair_batch &b) const {
    for (size_t q = 0; q < b.n; ++q)
      if (b.gap[q] > 0) throw wb::sdk::Failure("pair " + std::to_string(q) + " is not in contact");
  }
};

const wb_param kParams[] = {
    wb::sdk::number("k", "N/m", 0.0, HUGE_VAL, "1000", "stiffness", true),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<ThrowsInCreate>(WB_STAGE_CONTACT_NORMAL, "throws_in_create", "1.0.0",
                                        "test model: throws in its constructor", kParams),
    wb::sdk::pair_model<FailsInCompute>(WB_STAGE_CONTACT_NORMAL, "fails_in_compute", "1.0.0",
                                        "test model: fails for pairs with a positive gap", kParams),
};

}  // namespace

WB_DEFINE_PLUGIN("faulty", kModels)
