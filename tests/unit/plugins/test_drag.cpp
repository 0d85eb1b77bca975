// Test-only drag closure (built as a MODULE library in the test build folder, never in the
// build's plugin folder): stage drag, f_hat = F_d / (3 pi mu d eps W) by `mode`
//   constant:  f_hat = value
//   stokes:    f_hat = 1 / eps         (K = 3 pi mu d: Stokes drag on an isolated sphere)
//   re_linear: f_hat = value (1 + Re / 24)   (checks that the host passes Re = rho eps d W / mu)
#include <wetbed/plugin_sdk.hpp>

#include <cmath>
#include <string>

namespace {

class TestDrag {
 public:
  TestDrag(const wb::sdk::Params &p, const wb_host *) : value_(p.number("value")) {
    const std::string m = p.text("mode");
    mode_ = m == "stokes" ? 1 : m == "re_linear" ? 2 : 0;
  }
  void compute(wb_particle_batch &b) const {
    for (size_t q = 0; q < b.n; ++q) {
      switch (mode_) {
        case 1:
          b.f_hat[q] = 1.0 / b.eps[q];
          break;
        case 2:
          b.f_hat[q] = value_ * (1.0 + b.re[q] / 24.0);
          break;
        default:
          b.f_hat[q] = value_;
      }
    }
  }

 private:
  double value_;
  int mode_ = 0;
};

const wb_param kParams[] = {
    wb::sdk::choice("mode", "constant|stokes|re_linear", "\"constant\"", "which f_hat"),
    wb::sdk::number("value", "1", 0.0, HUGE_VAL, "1", "f_hat (constant) or its factor (re_linear)"),
};

const wb_model_desc kModels[] = {
    wb::sdk::particle_model<TestDrag>(WB_STAGE_DRAG, "test_drag", "1.0.0",
                                      "test closure: constant, Stokes (1/eps) or 1 + Re/24 f_hat", kParams),
};

}  // namespace

WB_DEFINE_PLUGIN("coupling_test", kModels)
