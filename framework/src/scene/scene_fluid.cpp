// The `fluid` object of a scene: gas grid, gas properties, boundaries per face (inlet
// patches), coupling interval, void-fraction scheme, guards and coupling mode. Every issue
// is collected with its JSON path, the value and what is allowed (scene_check.hpp).
#include "scene/scene_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wetbed::detail {

namespace {

const std::vector<Key> kFluidKeys = {{"cells", true}, {"density", true},    {"viscosity", true},
                                     {"every", true}, {"boundaries"},       {"void_fraction"},
                                     {"guards"},      {"coupling"},         {"model"},
                                     {"solver"},      {"initial_velocity"}, {"convection"}};
const std::vector<Key> kVoidKeys = {{"scheme", true}, {"smoothing"}, {"width"}};
const std::vector<Key> kGuardKeys = {{"min_eps"}, {"max_drag_relaxation"}};
const std::vector<Key> kSolverKeys = {{"linear_solver"}, {"tolerance"}, {"max_iterations"}};
const std::vector<Key> kFaceObjKeys = {{"type", true}, {"patches"}, {"velocity"}, {"rest"}, {"pressure"}};
const std::vector<Key> kScheduleKeys = {{"ramp", true}};

const std::vector<std::string> kFaces = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
const std::vector<std::string> kFaceKinds = {"no_slip", "free_slip", "pressure_outlet", "velocity_inlet"};
const std::vector<std::string> kWallKinds = {"no_slip", "free_slip"};
const std::vector<std::string> kSchemes = {"pcm", "divided", "smoothed"};
const std::vector<std::string> kSmoothings = {"gaussian", "diffusion"};
const std::vector<std::string> kCouplings = {"semi_implicit", "explicit"};
const std::vector<std::string> kModels = {"A", "B"};
const std::vector<std::string> kLinearSolvers = {"cg", "bicgstab"};

// Gas CFL of the coupling interval (max inlet speed * every * dt / smallest cell): above
// kMaxGasCfl (scene_check.hpp) the jet crosses several cells per gas step: refused unless
// time.allow_unstable (the start-up time-step check reports it as limit gas_cfl).
constexpr double kMaxCfl = kMaxGasCfl;

const char *axis_name(int k) { return k == 0 ? "x" : k == 1 ? "y" : "z"; }

// The two tangential axes of a face, in x, y, z order (gas.hpp InletPatch convention).
std::array<int, 2> tangential_axes(int face_axis) {
  if (face_axis == 0) return {1, 2};
  if (face_axis == 1) return {0, 2};
  return {0, 1};
}

std::optional<std::string> one_of(Checker &c, const json &v, const std::string &path,
                                  const std::vector<std::string> &allowed) {
  if (!v.is_string()) {
    c.error(path, &v, "expected a string: one of " + join(allowed));
    return std::nullopt;
  }
  const auto s = v.get<std::string>();
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    c.error(path, &v, "unknown value '" + s + "'" + suggestion(s, allowed) + " Allowed: " + join(allowed));
    return std::nullopt;
  }
  return s;
}

gas::FaceKind kind_of(const std::string &s) {
  if (s == "free_slip") return gas::FaceKind::free_slip;
  if (s == "pressure_outlet") return gas::FaceKind::pressure_outlet;
  if (s == "velocity_inlet") return gas::FaceKind::velocity_inlet;
  return gas::FaceKind::no_slip;
}

// The fastest gas speed the scene prescribes (inlets, initial field) and the smallest cell.
struct CflParts {
  double umax = 0, dxmin = 0;
};
CflParts cfl_parts(const FluidScene &f) {
  CflParts c;
  c.umax = std::hypot(f.initial_velocity[0], f.initial_velocity[1], f.initial_velocity[2]);
  c.umax = std::max(c.umax, gas::max_inlet_speed(f.gas));
  c.dxmin = HUGE_VAL;
  for (std::size_t k = 0; k < 3; ++k)
    c.dxmin = std::min(c.dxmin, (f.gas.hi[k] - f.gas.lo[k]) / f.gas.cells[k]);
  return c;
}

class FluidResolver {
 public:
  FluidResolver(Checker &c, const Scene &s) : c_(c), s_(s) {}

  std::optional<FluidScene> run(const Obj &fl) {
    FluidScene f;
    bool ok = true;
    gas::GasSettings &g = f.gas;
    g.lo = s_.domain.lo;
    g.hi = s_.domain.hi;
    g.gravity = s_.gravity;
    if (const json *cells = fl.get("cells")) {
      const std::string p = fl.at("cells");
      if (!cells->is_array() || cells->size() != 3) {
        c_.error(p, cells, "expected three positive integers [nx, ny, nz]");
        ok = false;
      } else {
        for (std::size_t k = 0; k < 3; ++k) {
          auto n = c_.integer((*cells)[k], path_index(p, k), {1, 1e6});
          if (n)
            g.cells[k] = static_cast<int>(*n);
          else
            ok = false;
        }
      }
    } else {
      ok = false;
    }
    if (auto rho = c_.number(fl, "density", Bound::positive()))
      g.density = *rho;
    else
      ok = false;
    if (auto mu = c_.number(fl, "viscosity", Bound::positive()))
      g.viscosity = *mu;
    else
      ok = false;
    if (auto e = c_.integer(fl, "every", {1, 1e9}))
      f.every = static_cast<int>(*e);
    else
      ok = false;
    if (const json *v = fl.get("coupling")) {
      if (auto s = one_of(c_, *v, fl.at("coupling"), kCouplings))
        f.semi_implicit = *s == "semi_implicit";
      else
        ok = false;
    }
    if (const json *v = fl.get("model")) {
      if (auto s = one_of(c_, *v, fl.at("model"), kModels))
        g.model = (*s)[0];
      else
        ok = false;
    }
    if (auto v = c_.vec3(fl, "initial_velocity")) f.initial_velocity = *v;
    if (auto b = c_.boolean(fl, "convection")) g.convection = *b;
    ok &= solver(fl, g);
    ok &= void_fraction(fl, f);
    ok &= guards(fl, f);
    ok &= boundaries(fl, g);
    if (!ok) return std::nullopt;
    cfl(fl, f);
    return f;
  }

 private:
  bool solver(const Obj &fl, gas::GasSettings &g) {
    Obj so = c_.object(fl, "solver", kSolverKeys);
    if (!so) return !fl.has("solver");
    bool ok = true;
    if (const json *v = so.get("linear_solver")) {
      if (auto s = one_of(c_, *v, so.at("linear_solver"), kLinearSolvers))
        g.linear_solver = *s;
      else
        ok = false;
    }
    if (so.has("tolerance")) {
      if (auto t = c_.number(so, "tolerance", {0, 1, true, true}))
        g.tolerance = *t;
      else
        ok = false;
    }
    if (so.has("max_iterations")) {
      if (auto n = c_.integer(so, "max_iterations", {1, 1e7}))
        g.max_iterations = static_cast<int>(*n);
      else
        ok = false;
    }
    return ok;
  }

  bool void_fraction(const Obj &fl, FluidScene &f) {
    const json *v = fl.get("void_fraction");
    if (!v) return true;
    const std::string p = fl.at("void_fraction");
    if (v->is_string()) {  // shorthand: the scheme alone
      auto s = one_of(c_, *v, p, kSchemes);
      if (!s) return false;
      if (*s == "smoothed") {
        c_.error(p, v,
                 "the smoothed scheme needs a width: write {\"scheme\": \"smoothed\", \"smoothing\": "
                 "\"gaussian\"|\"diffusion\", \"width\": METRES}");
        return false;
      }
      f.scheme = *s == "pcm" ? FluidScene::VoidScheme::pcm : FluidScene::VoidScheme::divided;
      return true;
    }
    Obj vo = c_.object(v, p, kVoidKeys);
    if (!vo) return false;
    auto s = vo.has("scheme") ? one_of(c_, *vo.get("scheme"), vo.at("scheme"), kSchemes) : std::nullopt;
    if (!s) return false;
    bool ok = true;
    if (*s == "smoothed") {
      f.scheme = FluidScene::VoidScheme::smoothed;
      if (const json *sm = vo.get("smoothing")) {
        if (auto k = one_of(c_, *sm, vo.at("smoothing"), kSmoothings))
          f.smoothing = *k == "gaussian" ? FluidScene::Smoothing::gaussian : FluidScene::Smoothing::diffusion;
        else
          ok = false;
      }
      if (!vo.has("width")) {
        c_.error(vo.at("width"), nullptr,
                 "missing required key 'width' for the smoothed scheme (m: the Gaussian standard deviation "
                 "or the diffusion length)");
        ok = false;
      } else if (auto w = c_.number(vo, "width", Bound::positive())) {
        f.smoothing_width = *w;
      } else {
        ok = false;
      }
    } else {
      f.scheme = *s == "pcm" ? FluidScene::VoidScheme::pcm : FluidScene::VoidScheme::divided;
      for (const char *k : {"smoothing", "width"})
        if (vo.has(k)) {
          c_.error(vo.at(k), vo.get(k), std::string("'") + k + "' applies only to the smoothed scheme");
          ok = false;
        }
    }
    return ok;
  }

  bool guards(const Obj &fl, FluidScene &f) {
    Obj go = c_.object(fl, "guards", kGuardKeys);
    if (!go) return !fl.has("guards");
    bool ok = true;
    if (go.has("min_eps")) {
      if (auto e = c_.number(go, "min_eps", {0, 1, true, true}))
        f.min_eps = *e;
      else
        ok = false;
    }
    if (go.has("max_drag_relaxation")) {
      if (auto r = c_.number(go, "max_drag_relaxation", Bound::positive()))
        f.max_drag_relaxation = *r;
      else
        ok = false;
    }
    return ok;
  }

  // A wall kind for faces not named, then each named face.
  bool boundaries(const Obj &fl, gas::GasSettings &g) {
    std::vector<Key> keys;
    for (const auto &f : kFaces) keys.push_back({f.c_str()});
    keys.push_back({"walls"});
    Obj bo = c_.object(fl, "boundaries", keys);
    if (!bo) {
      if (fl.has("boundaries")) return false;
      for (auto &face : g.faces) face.kind = gas::FaceKind::no_slip;
      return true;
    }
    bool ok = true;
    gas::FaceKind walls = gas::FaceKind::no_slip;
    if (const json *w = bo.get("walls")) {
      if (auto s = one_of(c_, *w, bo.at("walls"), kWallKinds))
        walls = kind_of(*s);
      else
        ok = false;
    }
    for (std::size_t fi = 0; fi < 6; ++fi) {
      gas::FaceBC &bc = g.faces[fi];
      bc = gas::FaceBC{};
      bc.kind = walls;
      if (const json *v = bo.get(kFaces[fi])) ok &= face(*v, bo.at(kFaces[fi]), static_cast<int>(fi), bc);
    }
    if (!ok) return false;
    // mass: an inflow needs somewhere to go
    double inflow = 0;
    bool outlet = false;
    for (std::size_t fi = 0; fi < 6; ++fi) {
      const gas::FaceBC &bc = g.faces[fi];
      outlet |= bc.kind == gas::FaceKind::pressure_outlet;
      for (const auto &pt : bc.patches) inflow += pt.velocity * (pt.hi[0] - pt.lo[0]) * (pt.hi[1] - pt.lo[1]);
    }
    if (inflow > 0 && !outlet) {
      c_.error(
          bo.path, nullptr,
          "the inlets bring " + num_text(inflow) +
              " m^3/s of gas but no face is a pressure_outlet: the incompressible gas has nowhere to go");
      return false;
    }
    return true;
  }

  bool face(const json &v, const std::string &p, int fi, gas::FaceBC &bc) {
    if (v.is_string()) {
      auto s = one_of(c_, v, p, kFaceKinds);
      if (!s) return false;
      if (*s == "velocity_inlet") {
        c_.error(
            p, &v,
            "a velocity_inlet needs its velocity: write [{PATCH}, ...] or {\"type\": \"velocity_inlet\", "
            "\"velocity\": M_PER_S} or {\"type\": \"velocity_inlet\", \"patches\": [...]}");
        return false;
      }
      bc.kind = kind_of(*s);
      return true;
    }
    if (v.is_array()) {  // shorthand: inlet patches, the rest of the face a no-slip wall
      bc.kind = gas::FaceKind::velocity_inlet;
      bc.rest = gas::FaceKind::no_slip;
      return patches(v, p, fi, bc);
    }
    Obj o = c_.object(&v, p, kFaceObjKeys);
    if (!o) return false;
    auto type = o.has("type") ? one_of(c_, *o.get("type"), o.at("type"), kFaceKinds) : std::nullopt;
    if (!type) return false;
    bc.kind = kind_of(*type);
    bool ok = true;
    auto only_for = [&](const char *key, const char *kind) {
      if (o.has(key) && *type != kind) {
        c_.error(o.at(key), o.get(key), std::string("'") + key + "' applies only to type " + kind);
        ok = false;
      }
    };
    only_for("patches", "velocity_inlet");
    only_for("velocity", "velocity_inlet");
    only_for("rest", "velocity_inlet");
    only_for("pressure", "pressure_outlet");
    if (!ok) return false;
    if (bc.kind == gas::FaceKind::pressure_outlet && o.has("pressure")) {
      if (auto pr = c_.number(o, "pressure"))
        bc.pressure = *pr;
      else
        return false;
    }
    if (bc.kind != gas::FaceKind::velocity_inlet) return true;
    if (const json *r = o.get("rest")) {
      if (auto s = one_of(c_, *r, o.at("rest"), kWallKinds))
        bc.rest = kind_of(*s);
      else
        return false;
    }
    if (o.has("patches") == o.has("velocity")) {
      c_.error(
          p, &v,
          "a velocity_inlet takes either \"velocity\" (the whole face) or \"patches\", exactly one of them");
      return false;
    }
    if (o.has("velocity")) {
      gas::InletPatch whole;
      if (!inlet_velocity(*o.get("velocity"), o.at("velocity"), whole)) return false;
      const auto ax = tangential_axes(fi / 2);
      for (int t = 0; t < 2; ++t) {
        whole.lo[static_cast<std::size_t>(t)] =
            s_.domain.lo[static_cast<std::size_t>(ax[static_cast<std::size_t>(t)])];
        whole.hi[static_cast<std::size_t>(t)] =
            s_.domain.hi[static_cast<std::size_t>(ax[static_cast<std::size_t>(t)])];
      }
      bc.patches = {whole};
      return true;
    }
    return patches(*o.get("patches"), o.at("patches"), fi, bc);
  }

  // Patches {"x": [lo, hi], "y": [lo, hi], "velocity": v}: the axes are the face's two
  // tangential axes; an axis left out spans the whole face. Inside the face, not
  // overlapping each other.
  bool patches(const json &v, const std::string &p, int fi, gas::FaceBC &bc) {
    if (!v.is_array() || v.empty()) {
      c_.error(p, &v, "expected a non-empty array of inlet patches");
      return false;
    }
    const auto ax = tangential_axes(fi / 2);
    const std::vector<Key> keys = {{axis_name(ax[0])}, {axis_name(ax[1])}, {"velocity", true}};
    bool ok = true;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string pp = path_index(p, i);
      Obj po = c_.object(&v[i], pp, keys,
                         std::string("for a patch of face ") + kFaces[static_cast<std::size_t>(fi)]);
      if (!po) {
        ok = false;
        continue;
      }
      gas::InletPatch pt;
      for (std::size_t t = 0; t < 2; ++t) {
        const auto a = static_cast<std::size_t>(ax[t]);
        const double dlo = s_.domain.lo[a], dhi = s_.domain.hi[a];
        pt.lo[t] = dlo;
        pt.hi[t] = dhi;
        const json *r = po.get(axis_name(ax[t]));
        if (!r) continue;
        const std::string rp = po.at(axis_name(ax[t]));
        if (!r->is_array() || r->size() != 2 || !(*r)[0].is_number() || !(*r)[1].is_number()) {
          c_.error(rp, r, "expected [lo, hi] (m)");
          ok = false;
          continue;
        }
        const double lo = (*r)[0].get<double>(), hi = (*r)[1].get<double>();
        const double tol = 1e-12 * (dhi - dlo);
        if (!(hi > lo) || lo < dlo - tol || hi > dhi + tol) {
          c_.error(rp, r,
                   std::string("must satisfy ") + num_text(dlo) + " <= lo < hi <= " + num_text(dhi) +
                       " (the domain's " + axis_name(ax[t]) + " extent)");
          ok = false;
          continue;
        }
        pt.lo[t] = std::max(lo, dlo);
        pt.hi[t] = std::min(hi, dhi);
      }
      if (const json *u = po.get("velocity")) ok &= inlet_velocity(*u, po.at("velocity"), pt);
      for (std::size_t j = 0; j < bc.patches.size(); ++j) {
        const auto &q = bc.patches[j];
        const double ox = std::min(pt.hi[0], q.hi[0]) - std::max(pt.lo[0], q.lo[0]);
        const double oy = std::min(pt.hi[1], q.hi[1]) - std::max(pt.lo[1], q.lo[1]);
        const double scale = 1e-9 * std::max(pt.hi[0] - pt.lo[0], pt.hi[1] - pt.lo[1]);
        if (ox > scale && oy > scale) {
          c_.error(pp, &v[i], "overlaps " + path_index(p, j) + ": inlet patches must not overlap");
          ok = false;
        }
      }
      bc.patches.push_back(pt);
    }
    return ok;
  }

  // An inlet velocity: a number (m/s, > 0) or a piecewise-linear schedule
  // {"ramp": [[t0, v0], [t1, v1], ...]} (s, m/s; times strictly increasing, velocities
  // >= 0 and not all 0; constant outside). The patch's `velocity` becomes the schedule's
  // maximum, which the start-up checks use (gas.hpp InletPatch).
  bool inlet_velocity(const json &v, const std::string &p, gas::InletPatch &pt) {
    if (v.is_number()) {
      auto u = c_.number(v, p, Bound::positive());
      if (u) pt.velocity = *u;
      return u.has_value();
    }
    if (!v.is_object()) {
      c_.error(p, &v, "expected a number (m/s) or a schedule {\"ramp\": [[t0, v0], [t1, v1], ...]} (s, m/s)");
      return false;
    }
    Obj o = c_.object(&v, p, kScheduleKeys, "for an inlet velocity schedule");
    if (!o || !o.has("ramp")) return false;
    const std::string rp = o.at("ramp");
    const json *r = c_.array(o.get("ramp"), rp);
    if (!r) return false;
    if (r->empty()) {
      c_.error(rp, r, "a schedule needs at least one point [t (s), v (m/s)]");
      return false;
    }
    bool ok = true;
    for (std::size_t i = 0; i < r->size(); ++i) {
      const std::string pp = path_index(rp, i);
      const json &e = (*r)[i];
      if (!e.is_array() || e.size() != 2) {
        c_.error(pp, &e, "expected a point [t (s), v (m/s)]");
        ok = false;
        continue;
      }
      auto t = c_.number(e[0], path_index(pp, 0));
      auto u = c_.number(e[1], path_index(pp, 1), Bound::non_negative());
      if (!t || !u) {
        ok = false;
        continue;
      }
      if (!pt.ramp.empty() && !(*t > pt.ramp.back()[0])) {
        c_.error(path_index(pp, 0), &e[0],
                 "the times of a schedule must increase strictly: the previous point is at " +
                     num_text(pt.ramp.back()[0]) + " s");
        ok = false;
        continue;
      }
      pt.ramp.push_back({*t, *u});
    }
    if (!ok) return false;
    pt.velocity = 0;
    for (const auto &q : pt.ramp) pt.velocity = std::max(pt.velocity, q[1]);
    if (!(pt.velocity > 0)) {
      c_.error(rp, r, "every velocity of the schedule is 0: an inlet must bring gas at some time");
      return false;
    }
    return true;
  }

  void cfl(const Obj &fl, const FluidScene &f) {
    const CflParts cp = cfl_parts(f);
    const double c = cp.umax * f.every * s_.dt / cp.dxmin;
    if (c > kMaxCfl && !s_.allow_unstable) {
      const double most = std::floor(kMaxCfl * cp.dxmin / (cp.umax * s_.dt));
      c_.error(fl.at("every"), fl.get("every"),
               "the gas step every*dt = " + num_text(f.every * s_.dt) + " s moves the fastest inlet gas (" +
                   num_text(cp.umax) + " m/s) " + num_text(c) + " cells (CFL > " + num_text(kMaxCfl) +
                   "): allowed every <= " + num_text(std::max(most, 1.0)) +
                   " at this dt and grid (or time.allow_unstable: true)");
    }
  }

  Checker &c_;
  const Scene &s_;
};

json velocity_json(const gas::InletPatch &pt) {
  if (pt.ramp.empty()) return pt.velocity;
  json r = json::array();
  for (const auto &q : pt.ramp) r.push_back({q[0], q[1]});
  return {{"ramp", r}};
}

const char *kind_text(gas::FaceKind k) {
  switch (k) {
    case gas::FaceKind::no_slip:
      return "no_slip";
    case gas::FaceKind::free_slip:
      return "free_slip";
    case gas::FaceKind::pressure_outlet:
      return "pressure_outlet";
    case gas::FaceKind::velocity_inlet:
      return "velocity_inlet";
  }
  return "?";
}

}  // namespace

std::optional<FluidScene> resolve_fluid(const Obj &root, Checker &c, const Scene &s, bool domain_ok) {
  Obj fl = c.object(root, "fluid", kFluidKeys);
  if (!fl || !domain_ok || !(s.dt > 0)) return std::nullopt;
  return FluidResolver(c, s).run(fl);
}

double fluid_cfl(const FluidScene &f, double dt) {
  const CflParts c = cfl_parts(f);
  return c.umax * f.every * dt / c.dxmin;
}

json fluid_json(const FluidScene &f) {
  const gas::GasSettings &g = f.gas;
  json j;
  j["cells"] = {g.cells[0], g.cells[1], g.cells[2]};
  j["density"] = g.density;
  j["viscosity"] = g.viscosity;
  j["every"] = f.every;
  j["coupling"] = f.semi_implicit ? "semi_implicit" : "explicit";
  j["model"] = std::string(1, g.model);
  j["convection"] = g.convection;
  j["initial_velocity"] = {f.initial_velocity[0], f.initial_velocity[1], f.initial_velocity[2]};
  j["solver"] = {
      {"linear_solver", g.linear_solver}, {"tolerance", g.tolerance}, {"max_iterations", g.max_iterations}};
  json vf = {{"scheme", f.scheme == FluidScene::VoidScheme::pcm       ? "pcm"
                        : f.scheme == FluidScene::VoidScheme::divided ? "divided"
                                                                      : "smoothed"}};
  if (f.scheme == FluidScene::VoidScheme::smoothed) {
    vf["smoothing"] = f.smoothing == FluidScene::Smoothing::gaussian ? "gaussian" : "diffusion";
    vf["width"] = f.smoothing_width;
  }
  j["void_fraction"] = vf;
  j["guards"] = {{"min_eps", f.min_eps}, {"max_drag_relaxation", f.max_drag_relaxation}};
  json b = json::object();
  for (std::size_t fi = 0; fi < 6; ++fi) {
    const gas::FaceBC &bc = g.faces[fi];
    json fj = {{"type", kind_text(bc.kind)}};
    if (bc.kind == gas::FaceKind::pressure_outlet) fj["pressure"] = bc.pressure;
    if (bc.kind == gas::FaceKind::velocity_inlet) {
      fj["rest"] = kind_text(bc.rest);
      const auto ax = tangential_axes(static_cast<int>(fi) / 2);
      json ps = json::array();
      for (const auto &pt : bc.patches)
        ps.push_back({{axis_name(ax[0]), {pt.lo[0], pt.hi[0]}},
                      {axis_name(ax[1]), {pt.lo[1], pt.hi[1]}},
                      {"velocity", velocity_json(pt)}});
      fj["patches"] = ps;
    }
    b[kFaces[fi]] = fj;
  }
  j["boundaries"] = b;
  return j;
}

}  // namespace wetbed::detail
