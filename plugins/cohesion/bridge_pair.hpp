// The per-pair machinery every liquid-bridge law shares: parameters, radius conventions,
// rupture distance, the capillary gap clamp, the viscous lubrication update and the batch
// loop. A law only supplies its capillary formula (a class with
// `double force(const BridgeShape&, double S, double V) const`), so the laws cannot drift
// apart in how they treat walls, overlap, rupture or lubrication.
//
// Conventions (docs/closures.md):
//  - Radii: R = 2 r_eff = 2 R_i R_j / (R_i + R_j), the Derjaguin-equivalent radius (R for
//    two equal spheres of radius R; 2 R_i for a wall, i.e. the wall is the limit
//    R_j -> inf). Laws written for two equal spheres of radius R are evaluated with this R,
//    which keeps the whole meniscus (gap profile S + rho^2 / (2 r_eff)) of the pair.
//  - Gaps: S = gap (surface to surface, < 0 in overlap). The capillary law sees
//    max(S, min_gap), the lubrication max(S, lubrication_min_gap): any overlap depth gives
//    the force at the clamp, finite and bounded.
//  - A pair with bridge_volume = 0 has no bridge and gets no force. A pair with a bridge
//    gets rupture_distance written; beyond it (S > S_c) the force is zero (the kernel
//    ruptures the bridge).
//  - Signs: fn > 0 is repulsive, so the capillary attraction is subtracted; the viscous
//    normal force c v_n is added (resists approach and separation alike); the tangential
//    viscous force opposes v_t.
#pragma once

#include "pair_math.hpp"
#include "squeeze_film.hpp"

#include <wetbed/plugin_sdk.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>

namespace wb::cohesion {

inline constexpr double kPi = std::numbers::pi;

// The radii a capillary law may need for one pair.
struct BridgeShape {
  double R;        // Derjaguin-equivalent radius 2 r_eff (2 R_i for a wall)
  double r_small;  // the smaller sphere's radius (R_i for a wall)
  // the two sphere radii the unequal-sphere fits use (r1 <= r2); for a wall the
  // Derjaguin-equivalent pair r1 = r2 = 2 R_i (same r_eff, same meniscus)
  double r1, r2;
};

enum class Rupture { lian, willett };

// Rupture distance (m) of a bridge of volume V between spheres of Derjaguin radius R,
// from c = V^(1/3) (std::cbrt on the scalar paths, cbrt_positive in the bridge loop):
//   Lian et al. 1993 (Tang et al. 2017 Eq. 12-13): S_c = (1 + theta/2) V^(1/3)
//   Willett et al. 2000 eq. 15: S_c = R (1 + theta/2) (V*^(1/3) + 0.1 V*^(2/3)), V* = V/R^3
WB_BRIDGE_INLINE double rupture_distance(Rupture rule, double theta, double R, double c) {
  const double k = 1.0 + 0.5 * theta;
  return rule == Rupture::lian ? k * c : k * (c + 0.1 * c * c / R);
}

// The bridge loop's vector code for AVX-512 (x86-64-v4, 8 lanes) and AVX2 machines next
// to the baseline, chosen at load time. All clones compute the same values: no FMA
// contraction (-ffp-contract=off) and elementwise IEEE arithmetic only. GCC only: clang (14 at least, the
// fuzz preset's) rejects target_clones on the member templates below, so a clang build has one clone.
#if defined(__x86_64__) && defined(__has_attribute) && !defined(__clang__)
#if __has_attribute(target_clones) && !defined(WETBED_NO_TARGET_CLONES)
#define WB_BRIDGE_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
#endif
#ifndef WB_BRIDGE_CLONES
#define WB_BRIDGE_CLONES
#endif

// Viscous lubrication (Reynolds normal, Goldman-Cox-Brenner tangential):
//   F_n = 6 pi mu R_l^2 v_n / S,  F_t = 6 pi mu R_l v_t (8/15 ln(R_l/S) + 0.9588)
// with S = max(gap, lubrication_min_gap) and the bracket clipped at 0 (it turns negative
// for S > 6.04 R_l, where the lubrication asymptote no longer holds). R_l is r_eff
// ("reduced", the lubrication-theory radius R*) or the particle radius as in Tang et al.
// 2017 Eq. 10-11 ("particle": 2 r_eff, the particle radius for equal spheres; R_i for a
// wall).
//
// The update is the exact decay of the relative velocity of an isolated pair over one
// step, dv/dt = -c v / m  =>  v(dt) = v exp(-c dt / m), i.e. the force
//   F = c v (1 - exp(-x)) / x,  x = c dt / m,
// which is c v when the pair resolves the relaxation time (x << 1) and m v / dt when it
// does not: it never reverses the pair's relative velocity, so it cannot inject energy
// however stiff c = 6 pi mu R_l^2 / S_min is. m is m_eff for the normal direction and
// (2/7) m_eff for the tangential one: a tangential impulse J at the contact changes the
// contact points' relative velocity by J (1/m_i + 1/m_j) through translation and by
// J (l_i^2/I_i + l_j^2/I_j) = J (5/2)(1/m_i + 1/m_j) through rotation (solid spheres,
// I = 2/5 m R^2, lever arm l = R + gap/2 ~ R: exact at gap = 0, within gap/R otherwise),
// together J (7/2)/m_eff.
//
// A particle holding several bridges sees their forces summed; stiff bridges each
// removing all of their pair's relative velocity would then over-correct (the per-pair
// update is explicit in the coupling between pairs). `lubrication_coordination` z caps
// each bridge at 1/z of its pair's relative momentum per step (m -> m/z in x and in the
// saturated force): the summed update stays non-expansive (Gershgorin: sum of per-bridge
// masses <= the particle's mass) for up to 2z bridges per particle and monotone for up
// to z. z = 1 is the exact isolated-pair exponential.
struct Lubrication {
  double six_pi_mu;
  double min_gap;
  double inv_coordination;  // 1/z
  bool particle_radius;     // Tang Eq. 10-11 reading

  struct Coefficients {
    double normal, tangential;  // N s/m: F_n = normal v_n, F_t = -tangential v_t
  };
  static constexpr double kTangentialMass = 2.0 / 7.0;
  // The closed forms c_n, c_t (the coefficients at dt = 0, eval).
  WB_BRIDGE_INLINE Coefficients closed_form(double R, double gap) const {
    const double inv_S = 1.0 / std::max(gap, min_gap);
    const double bracket = 8.0 / 15.0 * log_positive(R * inv_S) + 0.9588;
    return {six_pi_mu * R * R * inv_S, six_pi_mu * R * std::max(bracket, 0.0)};
  }
  // The coefficients for the pair's m_eff over a step dt > 0: c_eff = c (1 - e^-x)/x with
  // x = c dt/m_cap, written as (m_cap/dt)(1 - e^-x) (no division by x; exact at the
  // small-x end), m_cap = m/z normal, (2/7) m/z tangential. In two parts, so that a batch
  // can take the cheaper 1 - e^-x when all its x are small (BridgeModel::forces): the
  // arguments x_n, x_t ...
  struct StepArguments {
    double m_cap, x_n, x_t;
  };
  WB_BRIDGE_INLINE StepArguments step_arguments(const Coefficients &c, double m, double dt) const {
    const double m_cap = m * inv_coordination, x_per_c = dt / m_cap;
    return {m_cap, c.normal * x_per_c, c.tangential * x_per_c * (1.0 / kTangentialMass)};
  }
  // ... and the coefficients from 1 - e^-x_n and 1 - e^-x_t. Branch-free and without libm
  // calls (pair_math.hpp), so the bridge loop vectorises.
  WB_BRIDGE_INLINE static Coefficients step(double m_cap, double inv_dt, double decay_n, double decay_t) {
    return {m_cap * inv_dt * decay_n, kTangentialMass * m_cap * inv_dt * decay_t};
  }
};

// How the viscous liquid acts (effects.cohesion.lubrication, with viscosity > 0):
//  - squeeze_film (default): the normal film integrated by the gap it closes in the step
//    (squeeze_film.hpp), from where the liquid layers meet (or the bridge's rupture
//    distance) down to the cut-off lubrication_min_gap, none in solid overlap; the
//    tangential force likewise only where the gap is open (0 < S < h_end).
//  - clamped (the first wave's treatment, kept to reproduce its results): both forces at
//    S = max(gap, lubrication_min_gap) for every pair with a bridge, solid overlap
//    included, each integrated as an exponential at the step's frozen coefficient.
enum class LubricationModel { squeeze_film, clamped };
// The bridge loop's variant: no viscous force, or one of the two models.
enum class Lub { off, clamped, squeeze };

// Parameters every law shares (the scene's effects.cohesion object).
struct BridgeParams {
  double gamma, theta, cos_theta, sin_theta;
  double min_gap;
  Rupture rupture;
  double viscosity;
  Lubrication lub;
  LubricationModel lub_model;
  double inv_squeeze_coordination;  // 1/z_n of the squeeze film's solve (M = m_eff/z_n)
  // rabinovich only (its filling_angle_radius): the half-filling angle and the second
  // term's radius on the Derjaguin radius R instead of the smaller sphere's R_s
  bool filling_on_derjaguin;

  explicit BridgeParams(const wb::sdk::Params &p)
      : gamma(p.number("surface_tension")),
        theta(p.number("contact_angle_deg") * kPi / 180.0),
        cos_theta(std::cos(theta)),
        sin_theta(std::sin(theta)),
        min_gap(p.number("min_gap")),
        rupture(p.text("rupture") == "willett" ? Rupture::willett : Rupture::lian),
        viscosity(p.number("viscosity")),
        lub{6.0 * kPi * p.number("viscosity"), p.number("lubrication_min_gap"),
            1.0 / static_cast<double>(p.integer("lubrication_coordination")),
            p.text("lubrication_radius") == "particle"},
        lub_model(p.text("lubrication") == "clamped" ? LubricationModel::clamped
                                                     : LubricationModel::squeeze_film),
        inv_squeeze_coordination(1.0 / static_cast<double>(p.integer("squeeze_film_coordination"))),
        filling_on_derjaguin(p.has("filling_angle_radius") && p.text("filling_angle_radius") == "derjaguin") {
    // the film's impulse c0 ln(h_0/h_min) is unbounded without a cut-off
    if (viscosity > 0.0 && lub_model == LubricationModel::squeeze_film && !(lub.min_gap > 0.0))
      throw wb::sdk::Failure(
          "lubrication_min_gap = 0 with lubrication \"squeeze_film\": the squeeze film's impulse "
          "6 pi mu R^2 ln(h_0/h_min) is infinite without a cut-off; give the surface roughness "
          "(e.g. 1e-6 m) or use lubrication \"clamped\"");
  }
};

// One liquid-bridge model: a capillary law plus the shared machinery.
template <class Law>
class BridgeModel {
 public:
  BridgeModel(const wb::sdk::Params &p, const wb_host *) : bp_(p), law_(bp_) {}
  BridgeModel(const BridgeModel &) = delete;  // law_ refers to bp_
  BridgeModel &operator=(const BridgeModel &) = delete;

  void compute(const wb_pair_batch &b) const {
    if (!b.bridge_volume || !b.rupture_distance)
      throw wb::sdk::Failure(std::string(Law::kName) +
                             ": the host passed no bridge_volume/rupture_distance "
                             "(the model declares WB_FIELD_BRIDGE)");
    // the per-batch options become template arguments: no per-pair test of them
    const Lub lub = !(bp_.viscosity > 0.0)                       ? Lub::off
                    : bp_.lub_model == LubricationModel::clamped ? Lub::clamped
                                                                 : Lub::squeeze;
    if (b.is_wall)
      dispatch<true>(b, lub);
    else
      dispatch<false>(b, lub);
  }

  // One history slot: the squeeze film's x*_ref (squeeze_film.hpp), 0 for a pair that
  // was not live last step. The rupture distance is recomputed every step (a vectorised cube root is
  // cheaper than carrying two more history slots through every candidate pair).
  static constexpr size_t kSlots = 1;

  // The kernel sizes the neighbour range from the largest bridge the liquid allows.
  double bridge_range(double r_i, double r_j, double volume) const {
    if (!(volume > 0.0)) return 0.0;
    const double r_eff = r_j > 0.0 ? r_i * r_j / (r_i + r_j) : r_i;
    return rupture_distance(bp_.rupture, bp_.theta, 2.0 * r_eff, std::cbrt(volume));
  }

  // No step bound (HUGE_VAL: the host lists none): both lubrication updates are
  // unconditionally stable (see SqueezeFilm and Lubrication), so the relaxation time
  // m_eff S / (6 pi mu R_l^2) does not limit dt, and the capillary force is a smooth,
  // bounded function of the clamped gap.
  double time_scale(double, double, double *steps_wanted) const {
    if (steps_wanted) *steps_wanted = 1.0;
    return HUGE_VAL;
  }

 private:
  template <bool Wall>
  void dispatch(const wb_pair_batch &b, Lub lub) const {
    switch (lub) {
      case Lub::off:
        return run<Wall, Lub::off>(b);
      case Lub::clamped:
        return run<Wall, Lub::clamped>(b);
      case Lub::squeeze:
        return run_squeeze<Wall>(b);
    }
  }

  // Per chunk of the batch: (1) the rupture distance of every bridge (vectorised); (2)
  // the inputs of the pairs that act this step (a bridge with the gap not beyond S_c;
  // squeeze_film: also a pair without a bridge whose liquid layers have met) compacted
  // into contiguous columns, branch-free (having a bridge is a coin flip in a wet bed);
  // (3) their forces, a loop without branches or calls that the compiler vectorises (the
  // capillary law and the lubrication), then the rare squeeze-film steps that need the
  // general solve; (4) the forces added to the pairs.
  static constexpr std::size_t kChunk = 256;
  // the law's inputs: the compacted columns, or the batch's own when every pair acts
  struct Inputs {
    const double *__restrict S,
        *__restrict V, *__restrict ri, *__restrict rj, *__restrict r_eff,
                                                           *__restrict m, *__restrict vn, *__restrict h_end,
                                                                                              *__restrict ref;
  };
  // (two column sets, so that each variant's working set stays within the L1 cache)
  struct Columns {  // no lubrication, clamped: the compacted inputs and the results
    double S[kChunk], V[kChunk], ri[kChunk], rj[kChunk], r_eff[kChunk], m[kChunk];
    double fcap[kChunk], cn[kChunk], ct[kChunk], xn[kChunk], xt[kChunk], m_cap[kChunk];
    std::uint32_t at[kChunk];
  };
  struct FilmColumns {  // squeeze_film: the batch's own inputs plus these
    double h_end[kChunk], ref[kChunk];
    double fcap[kChunk], ct[kChunk], xt[kChunk], m_cap[kChunk], fl[kChunk], ref_out[kChunk], xf[kChunk],
        ref_used[kChunk];
    std::uint32_t hard[kChunk];  // 1 for a lane whose step touches the film
    std::uint32_t act[kChunk];   // 1 for a pair that acts this step
  };

  // squeeze_film: every pair of the batch through the vectorised loop, in order (no
  // compaction: a pair without a bridge may act through its films), with the pairs that
  // do not act this step masked to zero. Per chunk: the rupture distances, where each
  // pair's liquid ends and whether it acts (film_ends), the forces, their sum into the
  // pairs, and the films' x*_ref back into the history.
  template <bool Wall>
  void run_squeeze(const wb_pair_batch &b) const {
    const double *__restrict gap = b.gap;
    double *__restrict hist = b.hist;  // slot 0: x*_ref (none without history)
    const std::size_t hs = b.hist_stride;
    FilmColumns c;
    bool finite = true;
    for (std::size_t p0 = 0; p0 < b.n; p0 += kChunk) {
      const std::size_t n = std::min(b.n, p0 + kChunk) - p0;
      film_ends<Wall>(b, p0, n, c);
      forces<Wall, Lub::squeeze>({gap + p0, b.bridge_volume + p0, b.rad_i + p0, b.rad_j + p0, b.r_eff + p0,
                                  b.m_eff + p0, b.vn + p0, c.h_end, c.ref},
                                 c, n, b.dt);
      finite = add_forces<Lub::squeeze>(b, c, p0, n) && finite;
      if (hist)
        for (std::size_t q = 0; q < n; ++q) hist[(p0 + q) * hs] = c.ref_out[q];
    }
    if (!finite) report_non_finite(b);
  }

  // Where each pair's liquid ends (h_end) and whether it acts this step (act): a bridge
  // up to its rupture distance S_c (written to the batch here, in the same loop); a pair
  // without one through the squeeze film of its particles' free films, from where the
  // layers meet, h_i + h_j with h = L / (4 pi R^2) (a film spread evenly; walls are dry),
  // now or within the step's drift (a fast pair crosses the film in less than a step: its
  // impulse is still the film's).
  template <bool Wall>
  void film_ends(const wb_pair_batch &b, std::size_t p0, std::size_t n, FilmColumns &c) const {
    static const double kNoFilm[kChunk] = {};
    const double *li = b.liquid_i ? b.liquid_i + p0 : kNoFilm;
    const double *lj = b.liquid_j && !Wall ? b.liquid_j + p0 : kNoFilm;
    static const double kNoHistory[kChunk] = {};  // no history: no x*_ref ("none")
    const double *ref = b.hist ? b.hist + p0 * b.hist_stride : kNoHistory;
    const std::size_t ref_stride = b.hist ? b.hist_stride : 1;
    // one loop per rule, as in rupture_distances
    const auto loop = bp_.rupture == Rupture::lian ? &BridgeModel::film_ends<Wall, Rupture::lian>
                                                   : &BridgeModel::film_ends<Wall, Rupture::willett>;
    (this->*loop)(n, b.dt, b.bridge_volume + p0, b.gap + p0, b.vn + p0, b.rad_i + p0, b.rad_j + p0,
                  b.r_eff + p0, li, lj, ref, ref_stride, b.rupture_distance + p0, c.h_end, c.act, c.ref);
  }
  // (the columns as __restrict parameters, which GCC honours, unlike __restrict locals:
  // the loop vectorises)
  template <bool Wall, Rupture Rule>
  WB_BRIDGE_CLONES void film_ends(std::size_t n, double dt, const double *__restrict vol,
                                  const double *__restrict gap, const double *__restrict vn,
                                  const double *__restrict ri, const double *__restrict rj,
                                  const double *__restrict r_eff, const double *__restrict li,
                                  const double *__restrict lj, const double *__restrict ref_in,
                                  std::size_t ref_stride, double *__restrict Sc, double *__restrict h_end,
                                  std::uint32_t *__restrict act, double *__restrict ref) const {
    const double h_min = bp_.lub.min_gap, k = 1.0 / (4.0 * kPi), theta = bp_.theta;
    for (std::size_t q = 0; q < n; ++q) {
      const bool bridge = vol[q] > 0.0;
      const double S_c = lane_rupture_distance<Wall, Rule>(theta, vol[q], ri[q], rj[q], r_eff[q]);
      Sc[q] = bridge ? S_c : Sc[q];  // written for bridges only (a blend, no branch)
      double onset = k * li[q] / (ri[q] * ri[q]);
      if constexpr (!Wall) onset += k * lj[q] / (rj[q] * rj[q]);
      h_end[q] = bridge ? S_c : onset;
      // (a bridge with a NaN gap acts: its NaN force stops the run)
      const bool film = (onset > h_min) & (gap[q] - dt * std::max(vn[q], 0.0) < onset);
      act[q] = static_cast<std::uint32_t>(bridge ? !(gap[q] > S_c) : film);
      ref[q] = ref_in[q * ref_stride];  // the carried x*_ref (the law's history slot)
    }
  }

  template <bool Wall, Lub L>
  void run(const wb_pair_batch &b) const {
    static_assert(L != Lub::squeeze, "squeeze_film runs in run_squeeze");
    constexpr bool kLub = L != Lub::off;
    const double *__restrict gap = b.gap;
    const double *__restrict vol = b.bridge_volume;
    const double *__restrict ri = b.rad_i;
    const double *__restrict rj = b.rad_j;
    const double *__restrict r_eff = b.r_eff;
    const double *__restrict m_eff = b.m_eff;
    double *__restrict fn = b.fn;
    double *__restrict rupture = b.rupture_distance;
    Columns c;
    bool finite = true;
    for (std::size_t p0 = 0; p0 < b.n; p0 += kChunk) {
      const std::size_t p1 = std::min(b.n, p0 + kChunk);
      const bool all_act =
          rupture_distances<Wall>(gap + p0, vol + p0, ri + p0, rj + p0, r_eff + p0, rupture + p0, p1 - p0);
      if (all_act) {
        // every pair of the chunk has a bridge that acts (a settled wet bed): the law
        // reads the batch's columns, and the forces are added in order (vectorised)
        forces<Wall, L>(
            {gap + p0, vol + p0, ri + p0, rj + p0, r_eff + p0, m_eff + p0, nullptr, nullptr, nullptr}, c,
            p1 - p0, b.dt);
        finite = add_forces<L>(b, c, p0, p1 - p0) && finite;
        continue;
      }
      std::size_t live = 0;
      for (std::size_t p = p0; p < p1; ++p) {
        c.at[live] = static_cast<std::uint32_t>(p);
        c.S[live] = gap[p];
        c.V[live] = vol[p];
        c.ri[live] = ri[p];
        if constexpr (!Wall) c.rj[live] = rj[p];
        c.r_eff[live] = r_eff[p];
        if constexpr (kLub) c.m[live] = m_eff[p];
        // a NaN gap acts (and its NaN force stops the run below); beyond S_c the kernel
        // ruptures the bridge
        live += (vol[p] > 0.0) & !(gap[p] > rupture[p]);
      }
      forces<Wall, L>({c.S, c.V, c.ri, c.rj, c.r_eff, c.m, nullptr, nullptr, nullptr}, c, live, b.dt);
      for (std::size_t q = 0; q < live; ++q) {
        const std::size_t p = c.at[q];
        double f = -c.fcap[q];
        if constexpr (L == Lub::clamped) f += c.cn[q] * b.vn[p];
        if constexpr (kLub) {
          b.ftx[p] -= c.ct[q] * b.vtx[p];
          b.fty[p] -= c.ct[q] * b.vty[p];
          b.ftz[p] -= c.ct[q] * b.vtz[p];
          finite = finite && std::isfinite(c.ct[q]);
        }
        finite = finite && std::isfinite(f);
        fn[p] += f;
      }
    }
    if (!finite) report_non_finite(b);
  }

  // The forces of a chunk whose pairs all act, added to pairs p0 ... p0 + n - 1 (the same
  // operations as the compacted path's scatter); whether they are all finite.
  template <Lub L, class Cols>
  static bool add_forces(const wb_pair_batch &b, const Cols &c, std::size_t p0, std::size_t n) {
    const double *normal = nullptr;  // cn (clamped) or the squeeze film's force fl
    if constexpr (L == Lub::squeeze)
      normal = c.fl;
    else if constexpr (L == Lub::clamped)
      normal = c.cn;
    return add_forces<L>(n, b.fn + p0, b.ftx + p0, b.fty + p0, b.ftz + p0, b.vn + p0, b.vtx + p0, b.vty + p0,
                         b.vtz + p0, c.fcap, c.ct, normal);
  }
  // (the columns as __restrict parameters: GCC ignores __restrict on local pointers here,
  // and then did not vectorise the loop for either lubrication model)
  template <Lub L>
  WB_BRIDGE_CLONES static bool add_forces(std::size_t n, double *__restrict fn, double *__restrict ftx,
                                          double *__restrict fty, double *__restrict ftz,
                                          const double *__restrict vn, const double *__restrict vtx,
                                          const double *__restrict vty, const double *__restrict vtz,
                                          const double *__restrict fcap, const double *__restrict ct,
                                          const double *__restrict normal) {
    unsigned finite = 1;  // an AND of flags, no short-circuit: the loop stays vectorised
    for (std::size_t q = 0; q < n; ++q) {
      double f = -fcap[q];
      if constexpr (L == Lub::clamped) f += normal[q] * vn[q];
      if constexpr (L == Lub::squeeze) f += normal[q];
      if constexpr (L != Lub::off) {
        ftx[q] -= ct[q] * vtx[q];
        fty[q] -= ct[q] * vty[q];
        ftz[q] -= ct[q] * vtz[q];
        finite &= static_cast<unsigned>(std::isfinite(ct[q]));
      }
      finite &= static_cast<unsigned>(std::isfinite(f));
      fn[q] += f;
    }
    return finite != 0;
  }

  // The rupture distance of every bridge of a chunk (vectorised); whether every pair of
  // the chunk has a bridge that acts (gap not beyond S_c).
  template <bool Wall>
  WB_BRIDGE_CLONES bool rupture_distances(const double *__restrict gap, const double *__restrict vol,
                                          const double *__restrict ri, const double *__restrict rj,
                                          const double *__restrict r_eff, double *__restrict out,
                                          std::size_t n) const {
    // one loop per rule: GCC keeps a loop-invariant rule inside the vector loop and
    // computes both (Willett's division for Lian's bridges too)
    if (bp_.rupture == Rupture::lian)
      return rupture_distances<Wall, Rupture::lian>(gap, vol, ri, rj, r_eff, out, n);
    return rupture_distances<Wall, Rupture::willett>(gap, vol, ri, rj, r_eff, out, n);
  }
  template <bool Wall, Rupture Rule>
  WB_BRIDGE_INLINE bool rupture_distances(const double *__restrict gap, const double *__restrict vol,
                                          const double *__restrict ri, const double *__restrict rj,
                                          const double *__restrict r_eff, double *__restrict out,
                                          std::size_t n) const {
    const double theta = bp_.theta;
    unsigned all_act = 1;
    for (std::size_t p = 0; p < n; ++p) {
      const bool bridge = vol[p] > 0.0;
      const double Sc = lane_rupture_distance<Wall, Rule>(theta, vol[p], ri[p], rj[p], r_eff[p]);
      out[p] = bridge ? Sc : out[p];  // written for bridges only (a blend, no branch)
      all_act &= static_cast<unsigned>(bridge) & static_cast<unsigned>(!(gap[p] > Sc));
    }
    return all_act != 0;
  }

  template <bool Wall, Lub L, class Cols>
  WB_BRIDGE_CLONES void forces(const Inputs in, Cols &c, std::size_t live, double dt) const {
    constexpr bool kLub = L != Lub::off;
    constexpr bool kSqueeze = L == Lub::squeeze;
    const double min_gap = bp_.min_gap;
    const double h_min = bp_.lub.min_gap;
    const double inv_dt = dt > 0.0 ? 1.0 / dt : 0.0;
    // the lubrication radius from R = 2 r_eff (2 R_i for a wall): r_eff, or Tang's
    // particle radius 2 r_eff (a wall keeps R_i)
    const double lub_radius = bp_.lub.particle_radius && !Wall ? 1.0 : 0.5;
    // whether every lubrication update of the chunk has x <= 40/256 (an AND of flags, so
    // the loop stays vectorised; a NaN x clears it)
    unsigned small = 1;
    for (std::size_t q = 0; q < live; ++q) {
      // (the shape here, not in the compaction: a law's unused radii cost nothing)
      const BridgeShape s = shape<Wall>(in.ri[q], Wall ? 0.0 : in.rj[q], in.r_eff[q]);
      if constexpr (kSqueeze) {
        // a pair without a bridge (squeeze film only) has no capillary force
        const bool bridge = in.V[q] > 0.0;
        const double f = law_.force(s, std::max(in.S[q], min_gap), bridge ? in.V[q] : 1e-30);
        c.fcap[q] = bridge & (c.act[q] != 0) ? f : 0.0;
      } else {
        c.fcap[q] = law_.force(s, std::max(in.S[q], min_gap), in.V[q]);
      }
      if constexpr (kLub) {
        const double R_l = lub_radius * s.R;
        Lubrication::Coefficients k = bp_.lub.closed_form(R_l, in.S[q]);
        if constexpr (kSqueeze) {
          // the normal film is solved after this loop (squeeze_forces), only for the
          // lanes whose step touches it; here the lanes that do not get theirs
          const double S = in.S[q], h_end = in.h_end[q];
          const double xf = S - dt * in.vn[q];
          const double ref = in.ref[q] > 0.0 ? in.ref[q] : S;
          c.xf[q] = xf;
          c.ref_used[q] = ref;
          c.fl[q] = 0.0;
          // the next x*_ref: kept while the pair acts, also outside the film (a pair
          // that leaves solid overlap past h_min within a step still pays the film it
          // crossed), then never 0 (the history's "none"), which max(., h_min/2)
          // ensures without changing Phi (flat below h_min); "none" once it stops acting
          c.ref_out[q] = c.act[q] != 0 ? std::max(xf, 0.5 * h_min) : 0.0;
          c.hard[q] = static_cast<std::uint32_t>(SqueezeFilm::touches(ref, xf, h_min, h_end)) & c.act[q];
          // the tangential film only where the gap is open and liquid fills it
          k.tangential = (S > 0.0) & (S < h_end) & (c.act[q] != 0) ? k.tangential : 0.0;
          k.normal = 0.0;
        }
        const Lubrication::StepArguments a = bp_.lub.step_arguments(k, in.m[q], dt);
        c.ct[q] = k.tangential;
        c.m_cap[q] = a.m_cap;
        c.xt[q] = a.x_t;
        if constexpr (!kSqueeze) {  // (the squeeze film's normal force is c.fl)
          c.cn[q] = k.normal;
          c.xn[q] = a.x_n;
          small &= static_cast<unsigned>(a.x_n <= kExpm1SeriesRange);
        }
        small &= static_cast<unsigned>(a.x_t <= kExpm1SeriesRange);
      }
    }
    if constexpr (kSqueeze) squeeze_forces<Wall>(in, c, live, dt, lub_radius);
    // The step's coefficients (dt = 0, eval: the closed forms stay). A settled or slow
    // bed resolves the lubrication time (x << 1): the series alone, no doublings.
    if constexpr (kLub) {
      if (!(dt > 0.0)) return;
      if constexpr (kSqueeze) {  // the tangential film alone
        if (small)
          for (std::size_t q = 0; q < live; ++q)
            c.ct[q] = Lubrication::step(c.m_cap[q], inv_dt, 0.0, one_minus_exp_neg_small(c.xt[q])).tangential;
        else
          for (std::size_t q = 0; q < live; ++q)
            c.ct[q] = Lubrication::step(c.m_cap[q], inv_dt, 0.0, one_minus_exp_neg(c.xt[q])).tangential;
      } else if (small) {
        for (std::size_t q = 0; q < live; ++q) {
          const Lubrication::Coefficients k = Lubrication::step(
              c.m_cap[q], inv_dt, one_minus_exp_neg_small(c.xn[q]), one_minus_exp_neg_small(c.xt[q]));
          c.cn[q] = k.normal;
          c.ct[q] = k.tangential;
        }
      } else {
        for (std::size_t q = 0; q < live; ++q) {
          const Lubrication::Coefficients k =
              Lubrication::step(c.m_cap[q], inv_dt, one_minus_exp_neg(c.xn[q]), one_minus_exp_neg(c.xt[q]));
          c.cn[q] = k.normal;
          c.ct[q] = k.tangential;
        }
      }
    }
  }

  // The normal squeeze film of the lanes whose step touches it (c.hard = 1 from forces):
  // compacted into contiguous columns (in a settled bed most bridges sit in solid overlap
  // and skip all of this), the `fast` solve vectorised over them, then the rest (crossings
  // of the film's ends, large drifts, capped steps) by the general solve.
  struct Films {
    double c0[kChunk], ref[kChunk], xf[kChunk], M[kChunk], vn[kChunk], h_end[kChunk], force[kChunk],
        gap[kChunk];
    std::uint32_t at[kChunk], general[kChunk];
  };

  template <bool Wall>
  void squeeze_forces(const Inputs &in, FilmColumns &c, std::size_t live, double dt,
                      double lub_radius) const {
    const double h_min = bp_.lub.min_gap, inv_z = bp_.inv_squeeze_coordination;
    Films f;
    std::size_t n = 0;
    for (std::size_t q = 0; q < live; ++q) {  // branch-free compaction of the lane numbers
      f.at[n] = static_cast<std::uint32_t>(q);
      n += c.hard[q];
    }
    for (std::size_t k = 0; k < n; ++k) {  // and their inputs
      const std::size_t q = f.at[k];
      const BridgeShape s = shape<Wall>(in.ri[q], Wall ? 0.0 : in.rj[q], in.r_eff[q]);
      const double R_l = lub_radius * s.R;
      f.c0[k] = bp_.lub.six_pi_mu * R_l * R_l;
      f.ref[k] = c.ref_used[q];
      f.xf[k] = c.xf[q];
      f.M[k] = in.m[q] * inv_z;
      f.vn[k] = in.vn[q];
      f.h_end[k] = in.h_end[q];
    }
    if (!(dt > 0.0)) {  // eval: the closed form c0 v_n / S inside the film
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t q = f.at[k];
        const double S = in.S[q];
        c.fl[q] = S > h_min && S < f.h_end[k] ? f.c0[k] * f.vn[k] / S : 0.0;
        c.ref_out[q] = 0.0;
      }
      return;
    }
    squeeze_fast(f, n, dt, h_min);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t q = f.at[k];
      if (f.general[k]) {  // the general solve: a few per cent of the films of a bed
        const SqueezeFilm::Step st = SqueezeFilm::capped(
            SqueezeFilm::general(f.c0[k], h_min, f.h_end[k], f.ref[k], f.xf[k], f.M[k], dt), f.c0[k], h_min,
            f.h_end[k], f.ref[k], f.vn[k], f.M[k], dt);
        f.force[k] = st.force;
        f.gap[k] = st.gap;
      }
      c.fl[q] = f.force[k];
      c.ref_out[q] = std::max(f.gap[k], 0.5 * h_min);
    }
  }
  // The `fast` solve of the compacted films (vectorised); f.general = 1 where it does not
  // apply or its force would exceed the cap.
  WB_BRIDGE_CLONES static void squeeze_fast(Films &f, std::size_t n, double dt, double h_min) {
    // the films of a settled bed move by far less than 1/64 of their gap per step: two
    // Newton steps and the series then (an AND of flags; a NaN clears it)
    unsigned small = 1;
    for (std::size_t k = 0; k < n; ++k)
      small &= static_cast<unsigned>(std::abs(f.ref[k] - f.xf[k]) <= SqueezeFilm::kSeriesRange * f.ref[k]);
    if (small)
      squeeze_fast<true>(f, n, dt, h_min);
    else
      squeeze_fast<false>(f, n, dt, h_min);
  }
  template <bool Small>
  WB_BRIDGE_INLINE static void squeeze_fast(Films &f, std::size_t n, double dt, double h_min) {
    for (std::size_t k = 0; k < n; ++k) {
      const SqueezeFilm::Step st = Small ? SqueezeFilm::fast_small(f.c0[k], f.ref[k], f.xf[k], f.M[k], dt)
                                         : SqueezeFilm::fast(f.c0[k], f.ref[k], f.xf[k], f.M[k], dt);
      const bool ok = SqueezeFilm::fast_applies(f.ref[k], f.xf[k], dt, h_min, f.h_end[k]) &
                      SqueezeFilm::within_cap(st.force, f.vn[k], f.M[k], dt);
      f.force[k] = ok ? st.force : 0.0;
      f.gap[k] = ok ? st.gap : f.xf[k];
      f.general[k] = static_cast<std::uint32_t>(!ok);
    }
  }

  // One lane's rupture distance, for the vectorised loops (film_ends, rupture_distances):
  // a pair without a bridge (vol 0) gets a stand-in volume that keeps the cube root off
  // zero; its value is not used.
  template <bool Wall, Rupture Rule>
  WB_BRIDGE_INLINE static double lane_rupture_distance(double theta, double vol, double ri, double rj,
                                                       double r_eff) {
    const double root = cbrt_positive(vol > 0.0 ? vol : 1.0);
    return rupture_distance(Rule, theta, shape<Wall>(ri, rj, r_eff).R, root);
  }

  template <bool Wall>
  WB_BRIDGE_INLINE static BridgeShape shape(double r_i, double r_j, double r_eff) {
    if constexpr (Wall) {
      return {2.0 * r_i, r_i, 2.0 * r_i, 2.0 * r_i};
    } else {
      const double lo = std::min(r_i, r_j), hi = std::max(r_i, r_j);
      return {2.0 * r_eff, lo, lo, hi};
    }
  }

  // Stops the run with the first offending pair (never hand NaN/inf to the integrator).
  void report_non_finite(const wb_pair_batch &b) const {
    for (size_t p = 0; p < b.n; ++p) {
      if (std::isfinite(b.fn[p] + b.ftx[p] + b.fty[p] + b.ftz[p])) continue;
      char msg[512];
      std::snprintf(msg, sizeof msg,
                    "%s: non-finite bridge force (fn %g, ft %g %g %g) on %s pair (%u, %u): gap "
                    "%g m, bridge volume %g m^3, r_i %g m, r_j %g m, vn %g m/s",
                    Law::kName, b.fn[p], b.ftx[p], b.fty[p], b.ftz[p],
                    b.is_wall ? "particle-wall" : "particle-particle", b.i[p], b.j[p], b.gap[p],
                    b.bridge_volume[p], b.rad_i[p], b.rad_j[p], b.vn[p]);
      throw wb::sdk::Failure(msg);
    }
    throw wb::sdk::Failure(std::string(Law::kName) + ": non-finite bridge force");
  }

  BridgeParams bp_;
  Law law_;
};

}  // namespace wb::cohesion
