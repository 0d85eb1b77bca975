// Test helper for pair-stage models: owns the structure-of-arrays storage of a
// wb_pair_batch, and loads/creates models of libwetbed_contact.so through the registry.
//
//   auto m = contact::make("linear_spring_dashpot", {{"k", 1e3}, {"restitution", 0.9}});
//   contact::Batch b(1);
//   b.set_pair(0, {.gap = -1e-4, .vn = 0.5, .r_eff = 1.5e-3, .m_eff = 1.8e-5});
//   b.run(*m);               // clears the outputs first; keeps history
//   b.fn[0] ...
#pragma once

#include <wetbed/kernel/output.hpp>
#include <wetbed/plugin_abi.h>
#include <wetbed/kernel/registry.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace contact {

using Vec3 = std::array<double, 3>;

inline double dot(const Vec3 &a, const Vec3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3 &a) { return std::sqrt(dot(a, a)); }
inline Vec3 scaled(const Vec3 &a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline Vec3 cross(const Vec3 &a, const Vec3 &b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// A registry with one plugin library of the build loaded ("libwetbed_contact.so"); never
// freed (libraries are never unloaded).
inline wetbed::PluginRegistry *load_test_library(const std::string &file) {
  auto *r = new wetbed::PluginRegistry();
  const std::string path = std::string(WETBED_TEST_PLUGIN_DIR) + "/" + file;
  if (!r->load_library(path)) {
    std::string why;
    for (const auto &f : r->failures()) why += f.path + ": " + f.reason + "; ";
    throw std::runtime_error("cannot load " + path + ": " + why);
  }
  return r;
}

// The registry with libwetbed_contact.so loaded, once per test process.
inline wetbed::PluginRegistry &registry() {
  static wetbed::PluginRegistry *reg = load_test_library("libwetbed_contact.so");
  return *reg;
}

// Names of the contact-family pair models (normal, tangential, rolling stages) that
// libwetbed_contact.so lists, in its order: the invariant suites iterate these.
inline std::vector<std::string> pair_models() {
  std::vector<std::string> names;
  for (const wetbed::LoadedModel *m : registry().models())
    if (m->desc->stage == WB_STAGE_CONTACT_NORMAL || m->desc->stage == WB_STAGE_CONTACT_TANGENTIAL ||
        m->desc->stage == WB_STAGE_ROLLING)
      names.emplace_back(m->desc->name);
  return names;
}

inline const wetbed::LoadedModel &model(const std::string &name) {
  const wetbed::LoadedModel *m = registry().find(name);
  if (!m) throw std::runtime_error("model '" + name + "' not found in libwetbed_contact.so");
  return *m;
}

// Parameters as the host hands them to create: the given ones plus every default.
inline nlohmann::json with_defaults(const wb_model_desc &d, nlohmann::json params) {
  for (size_t k = 0; k < d.n_params; ++k)
    if (!params.contains(d.params[k].name) && !d.params[k].required)
      params[d.params[k].name] = wetbed::param_default(d.params[k]);
  return params;
}

inline std::unique_ptr<wetbed::ModelInstance> make(const std::string &name, const nlohmann::json &params) {
  const auto &m = model(name);
  return std::make_unique<wetbed::ModelInstance>(m, with_defaults(*m.desc, params), wetbed::null_host());
}

// One pair's inputs. n is normalised by set_pair.
struct Pair {
  double gap = 0.0;
  Vec3 n{0.0, 0.0, 1.0};
  double vn = 0.0;
  Vec3 vt{0.0, 0.0, 0.0};
  Vec3 wr{0.0, 0.0, 0.0};
  double rad_i = 1.5e-3, rad_j = 1.5e-3;
  double r_eff = 0.75e-3, m_eff = 1.77e-5;
  uint32_t i = 0, j = 1;
};

class Batch {
 public:
  explicit Batch(size_t n, size_t hist_slots = 3, bool is_wall = false, double dt = 1e-5)
      : n_(n), slots_(std::max<size_t>(hist_slots, 1)), is_wall_(is_wall), dt_(dt) {
    for (auto *v : {&gap,   &nx,    &ny,    &nz, &vn,  &vtx, &vty, &vtz, &wrx, &wry, &wrz,      &rad_i,
                    &rad_j, &r_eff, &m_eff, &fn, &ftx, &fty, &ftz, &tqx, &tqy, &tqz, &e_elastic})
      v->assign(n, 0.0);
    nz.assign(n, 1.0);
    i.assign(n, 0);
    j.assign(n, 1);
    hist.assign(n * slots_, 0.0);
  }

  void set_pair(size_t p, const Pair &q) {
    const double l = norm(q.n);
    gap[p] = q.gap;
    nx[p] = q.n[0] / l;
    ny[p] = q.n[1] / l;
    nz[p] = q.n[2] / l;
    vn[p] = q.vn;
    vtx[p] = q.vt[0];
    vty[p] = q.vt[1];
    vtz[p] = q.vt[2];
    wrx[p] = q.wr[0];
    wry[p] = q.wr[1];
    wrz[p] = q.wr[2];
    rad_i[p] = q.rad_i;
    rad_j[p] = q.rad_j;
    r_eff[p] = q.r_eff;
    m_eff[p] = q.m_eff;
    i[p] = q.i;
    j[p] = q.j;
  }

  void clear_outputs() {
    for (auto *v : {&fn, &ftx, &fty, &ftz, &tqx, &tqy, &tqz, &e_elastic})
      std::fill(v->begin(), v->end(), 0.0);
  }

  wb_pair_batch view(bool with_energy = true) {
    wb_pair_batch b{};
    b.n = n_;
    b.is_wall = is_wall_ ? 1 : 0;
    b.dt = dt_;
    b.i = i.data();
    b.j = j.data();
    b.gap = gap.data();
    b.nx = nx.data();
    b.ny = ny.data();
    b.nz = nz.data();
    b.vn = vn.data();
    b.vtx = vtx.data();
    b.vty = vty.data();
    b.vtz = vtz.data();
    b.wrx = wrx.data();
    b.wry = wry.data();
    b.wrz = wrz.data();
    b.rad_i = rad_i.data();
    b.rad_j = rad_j.data();
    b.r_eff = r_eff.data();
    b.m_eff = m_eff.data();
    b.wall_friction = is_wall_ && !wall_friction.empty() ? wall_friction.data() : nullptr;
    b.bridge_volume = bridge_volume.empty() ? nullptr : bridge_volume.data();
    b.hist = hist.data();
    b.hist_stride = slots_;
    b.fn = fn.data();
    b.ftx = ftx.data();
    b.fty = fty.data();
    b.ftz = ftz.data();
    b.tqx = tqx.data();
    b.tqy = tqy.data();
    b.tqz = tqz.data();
    b.e_elastic = with_energy ? e_elastic.data() : nullptr;
    return b;
  }

  // Calls the model on the whole batch; outputs ADD (as in the kernel's stage chain).
  void add(const wetbed::ModelInstance &m, bool with_energy = true) {
    wb_pair_batch b = view(with_energy);
    wb_error err{};
    if (m.desc().compute_pairs(m.self(), &b, &err) != 0)
      throw std::runtime_error(m.label() + ": " + err.message);
  }
  // Clears the outputs, then runs the given stages in order (history is kept).
  void run(const wetbed::ModelInstance &m, bool with_energy = true) {
    clear_outputs();
    add(m, with_energy);
  }

  Vec3 ft(size_t p) const { return {ftx[p], fty[p], ftz[p]}; }
  Vec3 tq(size_t p) const { return {tqx[p], tqy[p], tqz[p]}; }
  Vec3 slot3(size_t p) const { return {hist[p * slots_], hist[p * slots_ + 1], hist[p * slots_ + 2]}; }
  double *slots(size_t p) { return hist.data() + p * slots_; }
  size_t size() const { return n_; }
  void set_dt(double dt) { dt_ = dt; }

  std::vector<uint32_t> i, j;
  std::vector<double> gap, nx, ny, nz, vn, vtx, vty, vtz, wrx, wry, wrz, rad_i, rad_j, r_eff, m_eff, fn, ftx,
      fty, ftz, tqx, tqy, tqz, e_elastic, hist;
  std::vector<double> wall_friction;  // wall batches: per-wall override (NaN = model's)
  std::vector<double> bridge_volume;  // per pair (m^3); empty: the batch has no bridge field

 private:
  size_t n_, slots_;
  bool is_wall_;
  double dt_;
};

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mass of a solid sphere.
inline double sphere_mass(double r, double rho) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho; }

}  // namespace contact
