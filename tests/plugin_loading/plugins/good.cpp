// A minimal valid plugin for the loader tests, built through the SDK like a real one.
//
// loader_test_spring (contact.normal): linear elastic spring, no damping,
//     fn = k * delta   for overlap delta = -gap > 0,   fn = 0 otherwise
//   (Cundall & Strack 1979 without the dashpot); elastic energy k delta^2 / 2.
// loader_test_probe (analysis): reports the particle count it last saw as the
//   observable {"n": n}.
// Its parameter table uses every parameter type, so the registry's JSON listing of
// schemas can be checked against it.
#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <string>

namespace {

class Spring {
 public:
  Spring(const wb::sdk::Params &p, const wb_host *) : k_(p.number("k")) {}
  void compute(const wb_pair_batch &b) const {
    for (size_t q = 0; q < b.n; ++q) {
      const double delta = std::max(0.0, -b.gap[q]);
      b.fn[q] += k_ * delta;
      if (b.e_elastic) b.e_elastic[q] += 0.5 * k_ * delta * delta;
    }
  }

 private:
  double k_;
};

class Probe {
 public:
  Probe(const wb::sdk::Params &, const wb_host *) {}
  const char *analyze(const wb_state_view &v) {
    text_ = "{\"n\": " + std::to_string(v.n) + "}";
    return text_.c_str();
  }

 private:
  std::string text_;
};

const char kSpringDoc[] = "fn = k * delta for overlap delta > 0 (Cundall & Strack 1979, no dashpot)";

const wb_param kSpringParams[] = {
    wb::sdk::number("k", "N/m", 0.0, HUGE_VAL, nullptr, "spring stiffness", true),
    wb::sdk::integer("order", "1", 1, 4, "1", "an integer knob within [1, 4]"),
    wb::sdk::flag("energy", "true", "report elastic energy"),
    wb::sdk::choice("mode", "linear|hertz", "\"linear\"", "a string with choices"),
    wb::sdk::number_list("weights", "1", 0.0, 1.0, "[0.25, 0.75]", "a number list"),
    wb::sdk::integer_list("ids", 0, 100, "[]", "an integer list"),
};
const wb_knob kSpringKnobs[] = {{"order", "higher is more accurate and slower"}};
const wb_param kProbeParams[] = {
    wb::sdk::text("label", "\"probe\"", "free text"),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<Spring>(WB_STAGE_CONTACT_NORMAL, "loader_test_spring", "1.2.3", kSpringDoc,
                                kSpringParams, WB_FIELD_LIQUID, 2, kSpringKnobs, 1),
    wb::sdk::analysis_model<Probe>("loader_test_probe", "0.1.0", "reports {\"n\": n}", kProbeParams),
};

}  // namespace

WB_DEFINE_PLUGIN("loader_test", kModels)
