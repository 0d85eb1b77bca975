// effects.shadow: validation and the resolved form (shadow_scene.hpp).
#include "scene/shadow_scene.hpp"

#include <cmath>
#include <set>

namespace wetbed::detail {

namespace {
const std::vector<Key> kShadowKeys = {{"drag"},     {"cohesion"}, {"start"},    {"every"},
                                      {"eps_bins"}, {"re_bins"},  {"gap_bins"}, {"volume_bins"}};
const std::vector<Key> kBinKeys = {{"n", true}, {"lo", true}, {"hi", true}, {"spacing"}};
const std::vector<std::string> kSpacings = {"linear", "log"};

struct BinDefault {
  int n;
  double lo, hi;
  bool log;
};
// eps: packed (~0.35) to empty; Re: creeping to the spout's jet; gap S/R: overlap to
// about the rupture distance of a 1 % bridge; V/R^3: 0.01 % to 1 % liquid bridges.
constexpr BinDefault kEpsBins{13, 0.35, 1.0, false};
constexpr BinDefault kReBins{12, 1e-2, 1e4, true};
constexpr BinDefault kGapBins{12, -0.02, 0.1, false};
constexpr BinDefault kVolumeBins{8, 1e-5, 1e-1, true};

ShadowBins spaced(int n, double lo, double hi, bool log) {
  ShadowBins b;
  b.log = log;
  b.edges.resize(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    b.edges[static_cast<std::size_t>(k)] = log ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t;
  }
  b.edges.back() = hi;  // exact end points
  return b;
}

std::optional<ShadowBins> bins(const Obj &sh, const char *key, Checker &c, const BinDefault &d) {
  const json *v = sh.get(key);
  const std::string path = sh.at(key);
  if (!v) return spaced(d.n, d.lo, d.hi, d.log);
  if (v->is_array()) {
    ShadowBins b;
    bool ok = true;
    for (std::size_t i = 0; i < v->size(); ++i) {
      auto x = c.number((*v)[i], path_index(path, i));
      if (!x) {
        ok = false;
        continue;
      }
      if (!b.edges.empty() && !(*x > b.edges.back())) {
        c.error(path_index(path, i), &(*v)[i],
                "bin edges must be strictly ascending (previous edge " + num_text(b.edges.back()) + ")");
        ok = false;
      }
      b.edges.push_back(*x);
    }
    if (v->size() < 2) {
      c.error(path, v, "at least two bin edges (one bin)");
      ok = false;
    }
    return ok ? std::optional<ShadowBins>(b) : std::nullopt;
  }
  if (!v->is_object()) {
    c.error(path, v,
            "expected bin edges [e0, e1, ...] or {\"n\": N, \"lo\": x, \"hi\": y, \"spacing\": "
            "\"linear\"|\"log\"}");
    return std::nullopt;
  }
  Obj o = c.object(v, path, kBinKeys);
  if (!o) return std::nullopt;
  auto n = c.integer(o, "n", {1, 10000});
  auto lo = c.number(o, "lo");
  auto hi = c.number(o, "hi");
  bool log = false;
  if (auto s = c.string(o, "spacing")) {
    if (*s == "log") {
      log = true;
    } else if (*s != "linear") {
      c.error(o.at("spacing"), o.get("spacing"),
              "unknown value '" + *s + "'" + suggestion(*s, kSpacings) + " Allowed: " + join(kSpacings));
      return std::nullopt;
    }
  }
  if (!n || !lo || !hi) return std::nullopt;
  if (!(*hi > *lo)) {
    c.error(o.at("hi"), o.get("hi"), "must be > lo (" + num_text(*lo) + ")");
    return std::nullopt;
  }
  if (log && !(*lo > 0)) {
    c.error(o.at("lo"), o.get("lo"), "must be > 0 for \"spacing\": \"log\"");
    return std::nullopt;
  }
  return spaced(static_cast<int>(*n), *lo, *hi, log);
}

std::vector<ModelChoice> models(const Obj &sh, const char *key, wb_stage stage, Checker &c,
                                const ModelResolver &model) {
  std::vector<ModelChoice> out;
  const json *a = c.array(sh.get(key), sh.at(key));
  if (!a) return out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string p = path_index(sh.at(key), i);
    auto mc = model(&(*a)[i], p, stage);
    if (!mc) continue;
    // the output file is named after the model
    if (!seen.insert(mc->name).second) {
      c.error(path_key(p, "model"), &(*a)[i].at("model"),
              "model '" + mc->name + "' is shadowed twice; each shadow model once (shadow_" +
                  std::string(stage == WB_STAGE_DRAG ? "drag" : "cohesion") + "_" + mc->name + ".csv)");
      continue;
    }
    out.push_back(std::move(*mc));
  }
  if (a->empty()) c.error(sh.at(key), a, "an empty list: name at least one model, or remove the key");
  return out;
}
}  // namespace

std::optional<ShadowScene> resolve_shadow(const Obj &effects, Checker &c, const ModelResolver &model,
                                          bool driving_drag, bool driving_cohesion) {
  if (!effects.has("shadow")) return std::nullopt;
  Obj sh = c.object(effects, "shadow", kShadowKeys);
  if (!sh) return std::nullopt;
  ShadowScene s;
  bool ok = true;
  if (!sh.has("drag") && !sh.has("cohesion")) {
    c.error(effects.at("shadow"), effects.get("shadow"),
            "names no closure: give \"drag\": [{\"model\": NAME, ...}] and/or \"cohesion\": [...]");
    ok = false;
  }
  if (sh.has("drag") && !driving_drag) {
    c.error(sh.at("drag"), sh.get("drag"), "shadow drag closures need a driving one (effects.drag)");
    ok = false;
  }
  if (sh.has("cohesion") && !driving_cohesion) {
    c.error(sh.at("cohesion"), sh.get("cohesion"),
            "shadow bridge laws need a driving one (effects.cohesion)");
    ok = false;
  }
  s.drag = models(sh, "drag", WB_STAGE_DRAG, c, model);
  s.cohesion = models(sh, "cohesion", WB_STAGE_COHESION, c, model);
  if (auto v = c.number(sh, "start", Bound::non_negative())) s.start = *v;
  if (auto v = c.number(sh, "every", Bound::non_negative())) s.every = *v;
  auto eps = bins(sh, "eps_bins", c, kEpsBins), re = bins(sh, "re_bins", c, kReBins);
  auto gap = bins(sh, "gap_bins", c, kGapBins), vol = bins(sh, "volume_bins", c, kVolumeBins);
  if (!eps || !re || !gap || !vol) return std::nullopt;
  s.eps = *eps;
  s.re = *re;
  s.gap = *gap;
  s.volume = *vol;
  if (!ok) return std::nullopt;
  return s;
}

json shadow_json(const ShadowScene &s) {
  auto list = [](const std::vector<ModelChoice> &ms) {
    json a = json::array();
    for (const ModelChoice &m : ms) {
      json j = m.params;
      j["model"] = m.name;
      a.push_back(j);
    }
    return a;
  };
  json j = {{"start", s.start},      {"every", s.every},        {"eps_bins", s.eps.edges},
            {"re_bins", s.re.edges}, {"gap_bins", s.gap.edges}, {"volume_bins", s.volume.edges}};
  if (!s.drag.empty()) j["drag"] = list(s.drag);
  if (!s.cohesion.empty()) j["cohesion"] = list(s.cohesion);
  return j;
}

}  // namespace wetbed::detail
