// Test-only cohesion plugin: two probes of the free-film columns the host hands a
// cohesion law (liquid_i/liquid_j, WB_FIELD_LIQUID). Neither applies a force; each keeps
// every bridge (rupture_distance = 1 m) and, at the first batch with both a pair that
// holds a bridge and a pair without one whose films are given, stops the run with what it
// saw, which the test reads from the error message:
//   "films seen: bridged (i, j) liquid_i L liquid_j L; unbridged (i, j) liquid_i L liquid_j L"
//  - film_probe_every_pair declares WB_FIELD_LIQUID: the films of every pair;
//  - film_probe_unbridged adds WB_FIELD_LIQUID_UNBRIDGED: it reads the films of pairs
//    without a bridge only, so the host may give 0 for the others.
#include <wetbed/plugin_sdk.hpp>

#include <cstdio>

namespace {

class FilmProbe {
 public:
  FilmProbe(const wb::sdk::Params &, const wb_host *) {}

  double bridge_range(double, double, double) const { return 1e-4; }

  void compute(const wb_pair_batch &b) const {
    long bridged = -1, unbridged = -1;
    for (size_t q = 0; q < b.n; ++q) {
      if (b.bridge_volume[q] > 0) {
        b.rupture_distance[q] = 1.0;
        if (bridged < 0) bridged = static_cast<long>(q);
      } else if (unbridged < 0 && b.liquid_i && b.liquid_i[q] > 0) {
        unbridged = static_cast<long>(q);
      }
    }
    if (bridged < 0 || unbridged < 0 || b.is_wall) return;
    const auto p = static_cast<size_t>(bridged), u = static_cast<size_t>(unbridged);
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "films seen: bridged (%u, %u) liquid_i %.17g liquid_j %.17g; unbridged (%u, %u) "
                  "liquid_i %.17g liquid_j %.17g",
                  b.i[p], b.j[p], b.liquid_i[p], b.liquid_j[p], b.i[u], b.j[u], b.liquid_i[u], b.liquid_j[u]);
    throw wb::sdk::Failure(msg);
  }
};

const wb_param kParams[] = {
    wb::sdk::number("surface_tension", "N/m", 0.0, HUGE_VAL, "0.0721", "unused"),
    wb::sdk::number("contact_angle_deg", "deg", 0.0, 90.0, "30", "unused"),
    wb::sdk::number("viscosity", "Pa s", 0.0, HUGE_VAL, "0", "unused"),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<FilmProbe>(WB_STAGE_COHESION, "film_probe_every_pair", "1.0.0",
                                   "test probe: the free films of every pair", kParams,
                                   WB_FIELD_BRIDGE | WB_FIELD_LIQUID, 0),
    wb::sdk::pair_model<FilmProbe>(WB_STAGE_COHESION, "film_probe_unbridged", "1.0.0",
                                   "test probe: the free films of pairs without a bridge", kParams,
                                   WB_FIELD_BRIDGE | WB_FIELD_LIQUID | WB_FIELD_LIQUID_UNBRIDGED, 0),
};

}  // namespace

WB_DEFINE_PLUGIN("film_probe", kModels)
