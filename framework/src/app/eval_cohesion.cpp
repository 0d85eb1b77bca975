// `wetbed eval cohesion MODEL --set radius=.. gap=.. volume=.. surface_tension=.. ...`:
// one liquid-bridge law for one pair, through the plugin's own compute_pairs on a batch of
// one pair — the same call the cohesion stage makes in a run, with the bridge fields.
//
// Inputs: radius (each particle's radius), radius_j (the partner's, default = radius),
// wall (true/1: the partner is a plane), gap (surface to surface, < 0 in overlap), volume
// (bridge liquid), v_n (approach speed, > 0 approaching), v_t (tangential speed). The law's
// parameters (surface_tension, contact_angle_deg, viscosity, min_gap, ...) go to the plugin.
// Outputs (N, m): capillary (attractive positive), viscous_normal (the lubrication force
// resisting v_n, repulsive positive when approaching), viscous_tangential (resisting v_t,
// positive for v_t > 0), rupture_distance. The step is dt = 0, so the lubrication is its
// closed form 6 pi mu R_l^2 v_n / S (the run's implicit update tends to it as dt -> 0).
#include "app/eval.hpp"

#include <wetbed/kernel/errors.hpp>

#include <cmath>
#include <string>

namespace wetbed {
namespace {

class CohesionEvaluator final : public Evaluator {
 public:
  wb_stage stage() const override { return WB_STAGE_COHESION; }

  std::vector<EvalInput> inputs() const override {
    const double inf = HUGE_VAL;
    return {
        {"radius", "m", "radius of particle i (default: Tang et al. 2017, 1.5 mm)", 1.5e-3, false, 0, inf,
         true, false},
        {"radius_j", "m", "radius of particle j (default: radius); not with wall", std::nullopt, false, 0,
         inf, true, false},
        {"wall", "1", "1 or true: the partner is a wall (plane)", 0.0, false, 0, 1, false, false},
        {"gap", "m", "surface-to-surface gap S, < 0 in overlap", std::nullopt, true, -inf, inf, false, false},
        {"volume", "m^3", "liquid volume V of the bridge (0: no bridge)", std::nullopt, true, 0, inf, false,
         false},
        {"v_n", "m/s", "relative normal velocity, > 0 approaching", 0.0, false, -inf, inf, false, false},
        {"v_t", "m/s", "relative tangential velocity of the contact points", 0.0, false, -inf, inf, false,
         false},
    };
  }

  std::vector<EvalOutput> outputs() const override {
    return {{"radius", "m"},
            {"radius_j", "m"},
            {"wall", "1"},
            {"gap", "m"},
            {"volume", "m^3"},
            {"v_n", "m/s"},
            {"v_t", "m/s"},
            {"capillary", "N"},
            {"viscous_normal", "N"},
            {"viscous_tangential", "N"},
            {"rupture_distance", "m"}};
  }

  std::vector<double> evaluate(const ModelInstance &model, const EvalPoint &point) const override {
    const double wall = point.at("wall");
    if (wall != 0.0 && wall != 1.0)
      throw InputError("wall must be true/false (1/0), got " + std::to_string(wall));
    const bool is_wall = wall == 1.0;
    if (is_wall && point.count("radius_j"))
      throw InputError("radius_j has no meaning with wall=true (the partner is a plane)");
    const double r_i = point.at("radius");
    const double r_j = is_wall ? 0.0 : (point.count("radius_j") ? point.at("radius_j") : r_i);
    const double r_eff = is_wall ? r_i : r_i * r_j / (r_i + r_j);

    // one pair along z; vt along x. m_eff only scales the implicit update, which dt = 0
    // turns into the closed form: any positive value gives the same forces
    const uint32_t i = 0, j = is_wall ? 0 : 1;
    double gap = point.at("gap"), volume = point.at("volume");
    double nx = 0, ny = 0, nz = 1, vn = 0, vtx = 0, vty = 0, vtz = 0, m_eff = 1.0;
    double fn = 0, ftx = 0, fty = 0, ftz = 0, tqx = 0, tqy = 0, tqz = 0, rupture = 0;
    wb_pair_batch b{};
    b.n = 1;
    b.is_wall = is_wall ? 1 : 0;
    b.dt = 0.0;
    b.i = &i;
    b.j = &j;
    b.gap = &gap;
    b.nx = &nx;
    b.ny = &ny;
    b.nz = &nz;
    b.vn = &vn;
    b.vtx = &vtx;
    b.vty = &vty;
    b.vtz = &vtz;
    b.rad_i = &r_i;
    b.rad_j = &r_j;
    b.r_eff = &r_eff;
    b.m_eff = &m_eff;
    b.hist_stride = 0;
    b.fn = &fn;
    b.ftx = &ftx;
    b.fty = &fty;
    b.ftz = &ftz;
    b.tqx = &tqx;
    b.tqy = &tqy;
    b.tqz = &tqz;
    b.bridge_volume = &volume;
    b.rupture_distance = &rupture;
    auto run = [&] {
      fn = ftx = fty = ftz = 0.0;
      model.compute_pairs(b, "cohesion");
    };
    run();                              // at rest: the capillary force alone
    const double capillary = 0.0 - fn;  // +0, not -0, for a pair without force
    vn = point.at("v_n");
    vtx = point.at("v_t");
    run();
    return {r_i, r_j, wall, gap, volume, vn, vtx, capillary, fn + capillary, 0.0 - ftx, rupture};
  }
};

}  // namespace
}  // namespace wetbed

WETBED_REGISTER_EVALUATOR("cohesion", wetbed::CohesionEvaluator)
