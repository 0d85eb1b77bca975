// Test-only cohesion plugin (built as a MODULE library in the test build folder, never
// placed in the build's plugin folder): a small, fully documented liquid-bridge law for
// the kernel's bridge bookkeeping tests, independent of plugins/cohesion.
//
//   capillary (Willett et al. 2000 closed form), attractive:
//     F_cap = 2 pi R gamma cos(theta) / (1 + 2.1 s + 10 s^2),  s = (S/2) sqrt(R / V),
//     R = 2 R_i R_j / (R_i + R_j) (2 R_i for a wall), S = max(gap, 0)
//   normal lubrication, implicit (backward Euler in the relative normal velocity, so the
//   force can never reverse the approach within one step, whatever mu):
//     c = 6 pi mu R*^2 / max(S, min_gap),  F_lub = c v_n / (1 + c dt / m_eff),
//     R* = r_eff of the batch (R_i R_j / (R_i + R_j); R_i for a wall)
//   rupture distance (Lian et al. 1993): S_c = (1 + theta/2) V^(1/3), theta in radians.
// A pair with bridge_volume 0 gets no force; beyond S_c none either. The volume of a
// bridge is fixed for its life, so S_c and sqrt(R/V) are cached in three history slots
// (V, S_c, sqrt(R/V)), recomputed when the slot's V differs (a new bridge): no cube
// root per pair and step.
#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace {

class TestBridge {
 public:
  TestBridge(const wb::sdk::Params &p, const wb_host *)
      : gamma_(p.number("surface_tension")),
        theta_(p.number("contact_angle_deg") * std::numbers::pi / 180),
        mu_(p.number("viscosity")),
        smin_(p.number("min_gap")) {}

  double bridge_range(double, double, double volume) const { return (1 + 0.5 * theta_) * std::cbrt(volume); }

  void compute(const wb_pair_batch &b) const {
    const double cos_t = std::cos(theta_);
    for (size_t q = 0; q < b.n; ++q) {
      const double v = b.bridge_volume[q];
      if (!(v > 0)) continue;
      double *h = b.hist + q * b.hist_stride;
      const double ri = b.rad_i[q], rj = b.rad_j[q];
      const double R = b.is_wall ? 2 * ri : 2 * ri * rj / (ri + rj);
      if (h[0] != v) {
        h[0] = v;
        h[1] = (1 + 0.5 * theta_) * std::cbrt(v);
        h[2] = 0.5 * std::sqrt(R / v);
      }
      const double sc = h[1];
      b.rupture_distance[q] = sc;
      if (b.gap[q] > sc) continue;
      const double S = std::max(b.gap[q], 0.0);
      const double s = S * h[2];
      const double fcap = 2 * std::numbers::pi * R * gamma_ * cos_t / (1 + 2.1 * s + 10 * s * s);
      const double rs = b.r_eff[q];
      const double c = 6 * std::numbers::pi * mu_ * rs * rs / std::max(S, smin_);
      const double flub = c * b.vn[q] / (1 + c * b.dt / b.m_eff[q]);
      b.fn[q] += flub - fcap;
    }
  }

 private:
  double gamma_, theta_, mu_, smin_;
};

const wb_param kParams[] = {
    wb::sdk::number("surface_tension", "N/m", 0.0, HUGE_VAL, "0.0721", "gamma"),
    wb::sdk::number("contact_angle_deg", "deg", 0.0, 90.0, "30", "theta"),
    wb::sdk::number("viscosity", "Pa s", 0.0, HUGE_VAL, "0", "mu; 0: no lubrication"),
    wb::sdk::number("min_gap", "m", 0.0, HUGE_VAL, "1e-6", "lubrication gap clamp", true),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<TestBridge>(WB_STAGE_COHESION, "test_bridge", "1.0.0",
                                    "test model: Willett closed-form capillary force, implicit "
                                    "normal lubrication, Lian rupture distance",
                                    kParams, WB_FIELD_BRIDGE, 3),
};

}  // namespace

WB_DEFINE_PLUGIN("wet_test", kModels)
