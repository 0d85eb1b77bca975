// `wetbed eval drag MODEL --set eps=.. re=..`: one drag closure at one (eps, Re) point,
// through the plugin's own compute_particles on a batch of one particle — the same call
// the coupling makes in a run.
//
// Conventions (docs/closures.md, plugin_abi.h wb_particle_batch):
//   Re = rho_g eps d W / mu  (given as `re`, or formed from the slip speed `slip` = W)
//   f_hat = F_d / (3 pi mu d eps W)     (the closure's result)
//   beta  = 18 mu eps phi f_hat / d^2   (kg m^-3 s^-1, phi = 1 - eps)
//   force = 3 pi mu d eps W f_hat       (N, on one particle)
#include "app/eval.hpp"

#include <wetbed/kernel/errors.hpp>

#include <cmath>
#include <numbers>

namespace wetbed {
namespace {

class DragEvaluator final : public Evaluator {
 public:
  wb_stage stage() const override { return WB_STAGE_DRAG; }

  std::vector<EvalInput> inputs() const override {
    const double inf = HUGE_VAL;
    EvalInput eps{"eps", "1", "gas (void) fraction at the particle", std::nullopt, true, 0, 1, true, false};
    EvalInput re{"re",         "1",   "particle Reynolds number rho_g eps d W / mu; or give slip",
                 std::nullopt, false, 0,
                 inf,          false, false};
    EvalInput slip{"slip", "m/s", "slip speed W = |u_g - v_p|; or give re", std::nullopt, false, 0, inf,
                   false,  false};
    EvalInput d{"diameter", "m",  "particle diameter (default: Tang et al. 2017, 3 mm)", 3e-3, false, 0, inf,
                true,       false};
    EvalInput rho{"gas_density", "kg/m^3", "gas density (default: air)", 1.2, false, 0, inf, true, false};
    EvalInput mu{
        "gas_viscosity", "Pa s", "gas dynamic viscosity (default: air)", 1.8e-5, false, 0, inf, true, false};
    return {eps, re, slip, d, rho, mu};
  }

  std::vector<EvalOutput> outputs() const override {
    return {{"eps", "1"},
            {"re", "1"},
            {"slip", "m/s"},
            {"diameter", "m"},
            {"gas_density", "kg/m^3"},
            {"gas_viscosity", "Pa s"},
            {"f_hat", "1"},
            {"beta", "kg/(m^3 s)"},
            {"force", "N"}};
  }

  std::vector<double> evaluate(const ModelInstance &model, const EvalPoint &point) const override {
    const double eps = point.at("eps"), d = point.at("diameter");
    const double rho = point.at("gas_density"), mu = point.at("gas_viscosity");
    const bool has_re = point.count("re") != 0, has_slip = point.count("slip") != 0;
    if (has_re == has_slip)
      throw InputError(has_re ? "give either re or slip, not both (re = rho_g eps d slip / mu)"
                              : "missing input: give re=VALUE (rho_g eps d W / mu) or slip=VALUE (m/s)");
    const double re = has_re ? point.at("re") : rho * eps * d * point.at("slip") / mu;
    const double slip = has_slip ? point.at("slip") : re * mu / (rho * eps * d);

    const uint32_t index = 0;
    double f_hat = std::nan("");
    wb_particle_batch b{};
    b.n = 1;
    b.dt = 0;
    b.gas_density = rho;
    b.gas_viscosity = mu;
    b.index = &index;
    b.diameter = &d;
    b.eps = &eps;
    b.slip = &slip;
    b.re = &re;
    b.f_hat = &f_hat;
    model.compute_particles(b, "drag");
    const double phi = 1 - eps;
    const double beta = 18 * mu * eps * phi * f_hat / (d * d);
    const double force = 3 * std::numbers::pi * mu * d * eps * slip * f_hat;
    return {eps, re, slip, d, rho, mu, f_hat, beta, force};
  }
};

}  // namespace
}  // namespace wetbed

WETBED_REGISTER_EVALUATOR("drag", wetbed::DragEvaluator)
