// wetbed_cohesion: the liquid-bridge family (cohesion stage). Each model is one capillary
// law (its own header) wrapped in the shared per-pair machinery of bridge_pair.hpp
// (radius convention, gap clamp, rupture, implicit viscous lubrication). This file holds
// the parameter table, the doc strings and the descriptor table.
#include "bridge_pair.hpp"
#include "capillary_rabinovich.hpp"
#include "capillary_soulie.hpp"
#include "capillary_weigert.hpp"
#include "capillary_willett.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <cmath>

namespace {

using wb::sdk::choice;
using wb::sdk::integer;
using wb::sdk::number;
constexpr double kInf = HUGE_VAL;

// Every law takes the same parameters (the contract of effects.cohesion).
const wb_param kBridgeParams[] = {
    number("surface_tension", "N/m", 0, kInf, nullptr,
           "liquid surface tension gamma (water 0.072 N/m at 20 C)", true),
    number("contact_angle_deg", "deg", 0, 90, "0",
           "liquid-solid contact angle theta in degrees (converted to radians for every "
           "formula); 0: perfect wetting"),
    number("viscosity", "Pa s", 0, kInf, "0",
           "liquid dynamic viscosity mu of the lubrication force; 0 (default): no "
           "lubrication force. Do not combine mu > 0 with the wet-restitution contact law "
           "linear_spring_dashpot_wet: both model the same viscous loss"),
    number("min_gap", "m", 0, kInf, "1e-5",
           "the capillary law sees max(gap, min_gap): the force at any overlap depth is the "
           "force at this gap (Tang et al. 2017 use 1e-5 m); 0: the S -> 0+ limit"),
    number("lubrication_min_gap", "m", 0, kInf, "1e-6",
           "the lubrication force sees max(gap, lubrication_min_gap): the 1/S divergence is "
           "cut at the surface-roughness scale (1e-6 m, typical asperities of glass beads; "
           "Tang et al. 2017 use 1e-5 m)",
           true),
    choice("rupture", "lian|willett", "\"lian\"",
           "rupture distance: lian = Lian et al. 1993, S_c = (1 + theta/2) V^(1/3) (Tang "
           "Eq. 12-13); willett = Willett et al. 2000 eq. 15, S_c = R (1 + theta/2) "
           "(V*^(1/3) + 0.1 V*^(2/3)), V* = V/R^3, R = 2 r_eff"),
    choice("lubrication_radius", "reduced|particle", "\"reduced\"",
           "radius R_l of the lubrication forces: reduced = r_eff = R_i R_j/(R_i + R_j) "
           "(lubrication theory; R_i for a wall); particle = the particle radius as Tang "
           "et al. 2017 Eq. 10-11 write it (2 r_eff, i.e. R for equal spheres; R_i for a "
           "wall): 4x the normal and ~2x the tangential force of 'reduced'"),
    integer("lubrication_coordination", "1", 1, 64, "6",
            "z: each bridge's implicit lubrication update removes at most 1/z of its "
            "pair's relative momentum per step, so a particle holding up to 2z stiff "
            "bridges stays stable (up to z: monotone). 1: the exact exponential decay of "
            "an isolated pair"),
};

#define WB_BRIDGE_COMMON_DOC                                                               \
  " Radius convention: R = 2 r_eff = 2 R_i R_j/(R_i + R_j) (R for equal spheres; a wall "  \
  "is the limit R_j -> inf, R = 2 R_i). The capillary formula is evaluated at "             \
  "S = max(gap, min_gap), so any overlap gives the bounded force at min_gap; it is zero "  \
  "for a pair without a bridge (bridge_volume = 0) and beyond the rupture distance "        \
  "(Lian 1993 S_c = (1 + theta/2) V^(1/3) by default, or Willett 2000 eq. 15), which is "   \
  "written to rupture_distance for every bridge. Attraction: fn -= F. Lubrication "         \
  "(viscosity > 0): F_n = 6 pi mu R_l^2 v_n / S, F_t = 6 pi mu R_l v_t (8/15 ln(R_l/S) + "  \
  "0.9588), bracket clipped at 0, S = max(gap, lubrication_min_gap), R_l = r_eff "          \
  "(or Tang's particle radius); integrated as the exact exponential decay of the pair's "  \
  "relative velocity over the step, F = c v (1 - exp(-x))/x, x = z c dt/m (m = m_eff "      \
  "normal, 2/7 m_eff tangential for solid spheres, z = lubrication_coordination): "        \
  "unconditionally stable, never reverses the pair's velocity, no time-step bound. Not "   \
  "to be combined with the wet restitution of linear_spring_dashpot_wet (double counting " \
  "of the viscous loss)."

constexpr const char *kRabinovichDoc =
    "Rabinovich et al. 2005 capillary force: F = 2 pi R gamma cos(theta)/(1 + S/(2d)) + "
    "2 pi gamma R_s sin(a) sin(theta + a), immersion height d = (S/2)(-1 + sqrt(1 + "
    "2V/(pi R S^2))) (its S -> 0+ limit sqrt(V/(2 pi R)) at S = 0), half-filling angle "
    "a = sqrt(2 R d)/R_s on the smaller sphere R_s (capped at pi/2). Equal spheres: Tang "
    "et al. 2017 Eq. 8; wall: Tang Eq. 9 (4 pi R_i gamma cos(theta)/(1 + S/d_w) + "
    "2 pi R_i gamma sin(a) sin(a + theta), d_w = -S + sqrt(S^2 + V/(pi R_i)))." WB_BRIDGE_COMMON_DOC;
constexpr const char *kLambertDoc =
    "Lambert et al. 2008 (Rabinovich's first term): F = 2 pi R gamma cos(theta)/(1 + "
    "S/(2d)), d = (S/2)(-1 + sqrt(1 + 2V/(pi R S^2))), sqrt(V/(2 pi R)) at S = 0." WB_BRIDGE_COMMON_DOC;
constexpr const char *kWillettDoc =
    "Willett et al. 2000 closed form: F = 2 pi R gamma cos(theta)/(1 + 2.1 s + 10 s^2), "
    "s = (S/2) sqrt(R/V)." WB_BRIDGE_COMMON_DOC;
constexpr const char *kWillettRegressionDoc =
    "Willett et al. 2000 full regression: F = 2 pi R gamma F*, ln F* = f1 - f2 exp(f3 ln s "
    "+ f4 ln^2 s), s = (S/2) sqrt(R/V), f_k polynomials in ln(V/R^3) with coefficients "
    "linear and quadratic in theta (radians), from the paper's appendix (as in Yade's "
    "Willett_numeric). Outside the fit (f4 > 0, f2 < 0) ln s is held at >= -700 and "
    "f2 exp(..) at >= 0, so F* <= exp(f1) stays finite." WB_BRIDGE_COMMON_DOC;
constexpr const char *kSoulieDoc =
    "Mikami et al. 1998 / Soulie et al. 2006 fit: F = pi gamma sqrt(R1 R2) [c + exp(a S/R2 "
    "+ b)], a = -1.1 V*^-0.53, b = (-0.148 ln V* - 0.96) theta^2 - 0.0082 ln V* + 0.48, "
    "c = 0.0018 ln V* + 0.078, V* = V/R2^3, R2 the larger radius, natural logs (the "
    "physically bounded coefficient set: F < 2 pi gamma sqrt(R1 R2) at theta = 0; the "
    "base-10 set times ln 10 with 2 pi R gamma exceeds it). A wall is the "
    "Derjaguin-equivalent pair R1 = R2 = 2 R_i. Fitted for V* = 1e-3 ... 0.1." WB_BRIDGE_COMMON_DOC;
constexpr const char *kWeigertDoc =
    "Weigert & Ripperger 1999 toroidal approximation: Ca = 1 + 6S/(2R), Ct = 1 + 1.1 "
    "sin(theta), sin(beta) = [V/(0.12 Ca Ct (2R)^3)]^(1/4) (<= 1), r1 = (2R(1 - cos beta) "
    "+ S)/(2 cos(beta + theta)), r2 = R sin(beta) - r1 (1 - sin(beta + theta)), F = pi R^2 "
    "sin^2(beta) gamma (1/r1 - 1/r2) + 2 pi gamma R sin(beta) sin(beta + theta); 0 where "
    "the toroid degenerates (r2 <= 0) or the total turns negative." WB_BRIDGE_COMMON_DOC;

#undef WB_BRIDGE_COMMON_DOC

const wb_knob kBridgeKnobs[] = {
    {"min_gap", "capillary gap clamp: the force of overlapping pairs (smaller: closer to "
                "the S -> 0 limit)"},
    {"lubrication_min_gap", "lubrication cut-off: stiffer, more dissipative near contact"},
};

template <class Law>
constexpr wb_model_desc bridge(const char *name, const char *doc) {
  return wb::sdk::pair_model<wb::cohesion::BridgeModel<Law>>(
      WB_STAGE_COHESION, name, "1.1.0", doc, kBridgeParams, WB_FIELD_BRIDGE,
      wb::cohesion::BridgeModel<Law>::kSlots, kBridgeKnobs,
      sizeof kBridgeKnobs / sizeof kBridgeKnobs[0]);
}

const wb_model_desc kModels[] = {
    bridge<wb::cohesion::Rabinovich>("rabinovich", kRabinovichDoc),
    bridge<wb::cohesion::Willett>("willett", kWillettDoc),
    bridge<wb::cohesion::WillettRegression>("willett_regression", kWillettRegressionDoc),
    bridge<wb::cohesion::Lambert>("lambert", kLambertDoc),
    bridge<wb::cohesion::Soulie>("soulie", kSoulieDoc),
    bridge<wb::cohesion::Weigert>("weigert", kWeigertDoc),
};

}  // namespace

WB_DEFINE_PLUGIN("cohesion", kModels)
