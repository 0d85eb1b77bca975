// The descriptor parts every liquid-bridge law shares: the parameter table (the contract
// of effects.cohesion), the knobs, and the doc text on the machinery of bridge_pair.hpp
// that each law's doc string ends with.
#pragma once

#include <wetbed/plugin_sdk.hpp>

#include <cmath>
#include <cstddef>

namespace wb::cohesion {

// Every law takes the same parameters (the contract of effects.cohesion).
inline constexpr wb_param kBridgeParams[] = {
    wb::sdk::number("surface_tension", "N/m", 0, HUGE_VAL, nullptr,
                    "liquid surface tension gamma (water 0.072 N/m at 20 C)", true),
    wb::sdk::number("contact_angle_deg", "deg", 0, 90, "0",
                    "liquid-solid contact angle theta in degrees (converted to radians for every "
                    "formula); 0: perfect wetting"),
    wb::sdk::number("viscosity", "Pa s", 0, HUGE_VAL, "0",
                    "liquid dynamic viscosity mu of the lubrication force; 0 (default): no "
                    "lubrication force. Do not combine mu > 0 with the wet-restitution contact law "
                    "linear_spring_dashpot_wet: both model the same viscous loss"),
    wb::sdk::number("min_gap", "m", 0, HUGE_VAL, "1e-5",
                    "the capillary law sees max(gap, min_gap): the force at any overlap depth is the "
                    "force at this gap (Tang et al. 2017 use 1e-5 m); 0: the S -> 0+ limit"),
    wb::sdk::number("lubrication_min_gap", "m", 0, HUGE_VAL, "1e-6",
                    "the film's cut-off h_min, the surface-roughness scale (1e-6 m, typical asperities "
                    "of glass beads; Tang et al. 2017 use 1e-5 m): squeeze_film: no normal "
                    "lubrication below it (the solid contact takes over), the tangential force at "
                    "max(gap, h_min) while the gap is open; clamped: both forces at max(gap, h_min)",
                    true),
    wb::sdk::choice("lubrication", "squeeze_film|clamped", "\"squeeze_film\"",
                    "how the viscous liquid acts (viscosity > 0): squeeze_film = the normal film "
                    "integrated across each step by the gap it closes (impulse 6 pi mu R_l^2 "
                    "ln(S_1/S_2), exact for an isolated pair at any dt), from where the liquid layers "
                    "meet (a pair without a bridge: h_i + h_j, h = free film volume / (4 pi R^2)) or "
                    "the bridge's rupture distance down to lubrication_min_gap, none in solid "
                    "overlap; clamped = the first wave's model: both forces at max(gap, "
                    "lubrication_min_gap) for bridged pairs, overlap included, as an exponential at "
                    "the step's frozen coefficient (over-damps every contact; kept to reproduce "
                    "earlier results)"),
    wb::sdk::choice("rupture", "lian|willett", "\"lian\"",
                    "rupture distance: lian = Lian et al. 1993, S_c = (1 + theta/2) V^(1/3) (Tang "
                    "Eq. 12-13); willett = Willett et al. 2000 eq. 15, S_c = R (1 + theta/2) "
                    "(V*^(1/3) + 0.1 V*^(2/3)), V* = V/R^3, R = 2 r_eff"),
    wb::sdk::choice("lubrication_radius", "reduced|particle", "\"reduced\"",
                    "radius R_l of the lubrication forces: reduced = r_eff = R_i R_j/(R_i + R_j) "
                    "(lubrication theory; R_i for a wall); particle = the particle radius as Tang "
                    "et al. 2017 Eq. 10-11 write it (2 r_eff, i.e. R for equal spheres; R_i for a "
                    "wall): 4x the normal and ~2x the tangential force of 'reduced'"),
    wb::sdk::integer("lubrication_coordination", "1", 1, 64, "6",
                     "z: each bridge's implicit tangential lubrication update (and, with "
                     "lubrication clamped, the normal one) removes at most 1/z of its pair's "
                     "relative momentum per step, so a particle holding up to 2z stiff bridges "
                     "stays stable (up to z: monotone). 1: the exact exponential decay of an "
                     "isolated pair. The squeeze_film normal update has its own z_n "
                     "(squeeze_film_coordination)"),
    wb::sdk::integer("squeeze_film_coordination", "1", 1, 64, "1",
                     "z_n of the squeeze film (lubrication squeeze_film): its solve uses M = "
                     "m_eff / z_n, so each step removes at most 1/z_n of the pair's relative "
                     "momentum. 1 (default): the exact isolated pair at any dt (impacts and "
                     "captures as lubrication theory gives them); the summed update of a particle "
                     "whose films are all stiff (c0 dt/(m_eff S) >> 1) can then over-correct, "
                     "which an artificial cluster of 12 such films without solid contacts shows "
                     "and a settled wet pack at mu = 10 Pa s does not. z_n = 6: non-expansive for "
                     "up to 12 stiff films per particle, at the cost of stiff captures spread over "
                     "z_n steps (the pair travels further into the film than the theory says)"),
};

// A law's own parameters after the shared ones: the descriptor takes one C array.
template <std::size_t N>
struct ParamTable {
  wb_param p[N];
};
template <std::size_t N, std::size_t M>
constexpr ParamTable<N + M> join_params(const wb_param (&a)[N], const wb_param (&b)[M]) {
  ParamTable<N + M> t{};
  for (std::size_t k = 0; k < N; ++k) t.p[k] = a[k];
  for (std::size_t k = 0; k < M; ++k) t.p[N + k] = b[k];
  return t;
}

// A macro, not a constant: each law's doc is one string literal, the law's own formula
// followed by this text.
#define WB_BRIDGE_COMMON_DOC                                                              \
  " Radius convention: R = 2 r_eff = 2 R_i R_j/(R_i + R_j) (R for equal spheres; a wall " \
  "is the limit R_j -> inf, R = 2 R_i). The capillary formula is evaluated at "           \
  "S = max(gap, min_gap), so any overlap gives the bounded force at min_gap; it is zero " \
  "for a pair without a bridge (bridge_volume = 0) and beyond the rupture distance "      \
  "(Lian 1993 S_c = (1 + theta/2) V^(1/3) by default, or Willett 2000 eq. 15), which is " \
  "written to rupture_distance for every bridge. Attraction: fn -= F. Lubrication "       \
  "(viscosity > 0), R_l = r_eff (or Tang's particle radius): normal F_n = 6 pi mu R_l^2 " \
  "v_n / S (Reynolds), tangential F_t = 6 pi mu R_l v_t (8/15 ln(R_l/S) + 0.9588) "       \
  "(Goldman-Cox-Brenner, bracket clipped at 0). lubrication squeeze_film (default): the " \
  "normal film integrated by the gap the step closes, impulse 6 pi mu R_l^2 ln(S_1/S_2) " \
  "(exact for an isolated pair at any dt: capture for St < ln(h_0/h_min)), acting from "  \
  "where the liquid layers meet (h_i + h_j, h = film volume/(4 pi R^2); a bridge: its "   \
  "rupture distance) down to lubrication_min_gap, none in solid overlap; tangential at "  \
  "max(S, lubrication_min_gap) while 0 < S < that end. clamped: both at S = max(gap, "    \
  "lubrication_min_gap) for bridged pairs. Tangential (and clamped normal) updates: the " \
  "exact exponential decay at the step's coefficient, F = c v (1 - exp(-x))/x, x = z c "  \
  "dt/m (2/7 m_eff tangential for solid spheres, m_eff normal, z = "                      \
  "lubrication_coordination). Unconditionally stable, never reverses the pair's "         \
  "velocity, no time-step bound. Not to be combined with the wet restitution of "         \
  "linear_spring_dashpot_wet (double counting of the viscous loss)."

// What every law reads besides the pair: its bridge, and the particles' free films (the
// squeeze film's onset gap), for pairs without a bridge only.
inline constexpr unsigned kBridgeFields = WB_FIELD_BRIDGE | WB_FIELD_LIQUID | WB_FIELD_LIQUID_UNBRIDGED;

inline constexpr wb_knob kBridgeKnobs[] = {
    {"min_gap",
     "capillary gap clamp: the force of overlapping pairs (smaller: closer to "
     "the S -> 0 limit)"},
    {"lubrication_min_gap", "lubrication cut-off: stiffer, more dissipative near contact"},
};

}  // namespace wb::cohesion
