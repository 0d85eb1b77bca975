// Shadow closures (shadow.hpp).
#include "engine/shadow.hpp"

#include <wetbed/kernel/checkpoint.hpp>
#include <wetbed/kernel/errors.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace wetbed::shadow {

namespace {
constexpr std::size_t kPairBatch = 1024;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One sample: the ratio shadow / driving of a per-item quantity (f_hat, F_cap) and the
// force magnitudes of both.
void add(Bin &b, double shadow_value, double driving, double force_driving, double force_shadow) {
  b.samples += 1;
  b.sum_driving += force_driving;
  b.sum_shadow += force_shadow;
  if (driving > 0) {
    const double r = shadow_value / driving;
    b.rated += 1;
    b.sum_ratio += r;
    b.sum_ratio2 += r * r;
  }
}

double mean_ratio(const Bin &b) { return b.rated > 0 ? b.sum_ratio / b.rated : kNaN; }
double std_ratio(const Bin &b) {
  if (!(b.rated > 1)) return kNaN;
  const double m = b.sum_ratio / b.rated;
  return std::sqrt(std::max(0.0, b.sum_ratio2 / b.rated - m * m));
}
double sum_ratio(double s, double d) { return d > 0 ? s / d : kNaN; }

// Numbers as CSV text ("nan" where undefined: Python's float() reads it).
std::string num(double x) {
  if (!std::isfinite(x)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// JSON has no NaN: null where undefined.
nlohmann::json jnum(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

void PairColumns::clear() {
  i.clear();
  j.clear();
  wall.clear();
  for (auto *v :
       {&gap, &nx, &ny, &nz, &vn, &vtx, &vty, &vtz, &rad_i, &rad_j, &r_eff, &m_eff, &volume, &li, &lj})
    v->clear();
}

long bin_of(const std::vector<double> &edges, double x) {
  if (!(x >= edges.front()) || !(x <= edges.back())) return -1;  // NaN too
  const auto it = std::upper_bound(edges.begin(), edges.end(), x);
  const long k = static_cast<long>(it - edges.begin()) - 1;
  return std::min(k, static_cast<long>(edges.size()) - 2);  // x == last edge: last bin
}

Shadow::Shadow(const ShadowScene &s, const ModelInstance *driving_cohesion, const wb_host *host,
               Timers &timers)
    : s_(s), driving_cohesion_(driving_cohesion), timers_(timers) {
  timer_ = timers_.add("shadow");
  auto build = [&](const std::vector<ModelChoice> &choices, std::size_t nbins) {
    std::vector<Model> out;
    for (const ModelChoice &mc : choices) {
      Model m;
      m.name = mc.name;
      m.instance = std::make_unique<ModelInstance>(*mc.model, mc.params, host);
      m.bins.assign(nbins, Bin{});
      out.push_back(std::move(m));
    }
    return out;
  };
  drag_ = build(s.drag, (s.eps.edges.size() - 1) * (s.re.edges.size() - 1));
  cohesion_ = build(s.cohesion, (s.gap.edges.size() - 1) * (s.volume.edges.size() - 1));
  if (!cohesion_.empty() && !driving_cohesion_)
    throw InputError(
        {Issue{"effects.shadow.cohesion", "", "shadow bridge laws need a driving one (effects.cohesion)"}});
  next_drag_ = next_cohesion_ = s.start;
}

Shadow::~Shadow() = default;

double Shadow::next_time(double t, double dt) const {
  if (!(s_.every > 0)) return t + dt;
  const double k = std::floor((t - s_.start + 0.5 * dt) / s_.every) + 1;
  return s_.start + k * s_.every;
}

// ---- drag ------------------------------------------------------------------------------
void Shadow::observe(const wb_particle_batch &d) {
  const std::size_t n = d.n;
  fhat_.resize(n);
  // F = 3 pi mu d eps W f_hat
  const double c = 3.0 * std::numbers::pi * d.gas_viscosity;
  const std::size_t ne = s_.eps.edges.size() - 1;
  for (Model &m : drag_) {
    wb_particle_batch b = d;
    std::fill(fhat_.begin(), fhat_.end(), 0.0);
    b.f_hat = fhat_.data();
    m.instance->compute_particles(b, "shadow drag");
    for (std::size_t q = 0; q < n; ++q) {
      const double fs = fhat_[q], fd = d.f_hat[q];
      if (!std::isfinite(fs) || fs < 0) {
        std::ostringstream msg;
        msg << "shadow drag model " << m.instance->label() << " returned f_hat = " << fs << " for particle "
            << d.index[q] << ": eps = " << d.eps[q] << ", slip = " << d.slip[q] << " m/s, Re = " << d.re[q]
            << " (f_hat must be finite and >= 0)";
        throw NonFiniteError(msg.str());
      }
      const double scale = c * d.diameter[q] * d.eps[q] * d.slip[q];
      const double Fd = scale * fd, Fs = scale * fs;
      // the ratio of f_hat (= the ratio of the forces, also defined at W = 0)
      add(m.total, fs, fd, Fd, Fs);
      const long e = bin_of(s_.eps.edges, d.eps[q]), r = bin_of(s_.re.edges, d.re[q]);
      if (e < 0 || r < 0) {
        m.outside += 1;
        continue;
      }
      add(m.bins[static_cast<std::size_t>(e) + ne * static_cast<std::size_t>(r)], fs, fd, Fd, Fs);
    }
  }
}

void Shadow::drag_sampled(double t, double dt) {
  ++drag_samples_;
  next_drag_ = next_time(t, dt);
}

// ---- bridges ---------------------------------------------------------------------------
// The law on batch b twice: at rest (capillary only) and with the pair's velocities.
void Shadow::evaluate_pairs(const ModelInstance &m, wb_pair_batch &b, Forces &f) {
  const std::size_t k = b.n, stride = m.desc().history_slots;
  const double *vn = b.vn, *vtx = b.vtx, *vty = b.vty, *vtz = b.vtz;
  for (auto *v : {&f.cap, &f.lub_n, &f.lub_t, &f.rupture}) v->resize(k);
  hist_.resize(k * std::max<std::size_t>(stride, 1));
  b.hist = stride ? hist_.data() : nullptr;
  b.hist_stride = stride;
  for (int pass = 0; pass < 2; ++pass) {
    const bool at_rest = pass == 0;
    b.vn = at_rest ? zeros_.data() : vn;
    b.vtx = at_rest ? zeros_.data() : vtx;
    b.vty = at_rest ? zeros_.data() : vty;
    b.vtz = at_rest ? zeros_.data() : vtz;
    for (auto *v : {&fn_, &ftx_, &fty_, &ftz_, &tqx_, &tqy_, &tqz_}) std::fill_n(v->begin(), k, 0.0);
    std::fill_n(rd_.begin(), k, kNaN);
    std::fill(hist_.begin(), hist_.end(), 0.0);
    m.compute_pairs(b, "shadow cohesion");
    for (std::size_t q = 0; q < k; ++q) {
      if (at_rest) {
        f.cap[q] = -fn_[q];  // attraction positive
        f.rupture[q] = rd_[q];
      } else {
        f.lub_n[q] = std::abs(fn_[q] + f.cap[q]);
        f.lub_t[q] = std::sqrt(ftx_[q] * ftx_[q] + fty_[q] * fty_[q] + ftz_[q] * ftz_[q]);
      }
      const double v = at_rest ? f.cap[q] : f.lub_n[q] + f.lub_t[q];
      if (!std::isfinite(v)) {
        std::ostringstream msg;
        msg << "cohesion model " << m.label() << " (shadow pass) returned a non-finite force on the "
            << (b.is_wall ? "wall" : "particle") << " pair (" << b.i[q] << ", " << b.j[q] << "): gap "
            << b.gap[q] << " m, bridge volume " << b.bridge_volume[q] << " m^3";
        throw NonFiniteError(msg.str());
      }
    }
  }
  b.vn = vn;
  b.vtx = vtx;
  b.vty = vty;
  b.vtz = vtz;
}

void Shadow::sample_cohesion(std::span<const PairColumns *const> ranges, double dt,
                             const double *wall_friction, double t) {
  std::size_t total = 0;
  for (const PairColumns *c : ranges) total += c->size();
  ScopedTimer tm(timers_, timer_, total);
  for (auto *v : {&zeros_, &fn_, &ftx_, &fty_, &ftz_, &tqx_, &tqy_, &tqz_, &rd_}) v->assign(kPairBatch, 0.0);
  const std::size_t ng = s_.gap.edges.size() - 1;
  for (const PairColumns *cp : ranges) {
    const PairColumns &c = *cp;
    for (std::size_t b0 = 0; b0 < c.size();) {
      // a batch is all particle pairs or all wall pairs
      std::size_t m = 0;
      while (b0 + m < c.size() && m < kPairBatch && c.wall[b0 + m] == c.wall[b0]) ++m;
      wb_pair_batch b{};
      b.n = m;
      b.is_wall = c.wall[b0];
      b.dt = dt;
      b.i = c.i.data() + b0;
      b.j = c.j.data() + b0;
      b.gap = c.gap.data() + b0;
      b.nx = c.nx.data() + b0;
      b.ny = c.ny.data() + b0;
      b.nz = c.nz.data() + b0;
      b.vn = c.vn.data() + b0;
      b.vtx = c.vtx.data() + b0;
      b.vty = c.vty.data() + b0;
      b.vtz = c.vtz.data() + b0;
      b.rad_i = c.rad_i.data() + b0;
      b.rad_j = c.rad_j.data() + b0;
      b.r_eff = c.r_eff.data() + b0;
      b.m_eff = c.m_eff.data() + b0;
      b.liquid_i = c.li.data() + b0;
      b.liquid_j = c.lj.data() + b0;
      b.wall_friction = b.is_wall ? wall_friction : nullptr;
      b.fn = fn_.data();
      b.ftx = ftx_.data();
      b.fty = fty_.data();
      b.ftz = ftz_.data();
      b.tqx = tqx_.data();
      b.tqy = tqy_.data();
      b.tqz = tqz_.data();
      b.bridge_volume = c.volume.data() + b0;
      b.rupture_distance = rd_.data();
      evaluate_pairs(*driving_cohesion_, b, fd_);
      for (Model &mo : cohesion_) {
        evaluate_pairs(*mo.instance, b, fs_);
        for (std::size_t q = 0; q < m; ++q) {
          const std::size_t p = b0 + q;
          const double R = 2.0 * c.r_eff[p];
          const bool beyond = c.gap[p] > fs_.rupture[q];
          auto accumulate = [&](Bin &bin) {
            add(bin, fs_.cap[q], fd_.cap[q], fd_.cap[q], fs_.cap[q]);
            bin.beyond_rupture += beyond ? 1 : 0;
            bin.lub_n_driving += fd_.lub_n[q];
            bin.lub_n_shadow += fs_.lub_n[q];
            bin.lub_t_driving += fd_.lub_t[q];
            bin.lub_t_shadow += fs_.lub_t[q];
          };
          accumulate(mo.total);
          const long g = bin_of(s_.gap.edges, c.gap[p] / R),
                     v = bin_of(s_.volume.edges, c.volume[p] / (R * R * R));
          if (g < 0 || v < 0) {
            mo.outside += 1;
            continue;
          }
          accumulate(mo.bins[static_cast<std::size_t>(g) + ng * static_cast<std::size_t>(v)]);
        }
      }
      b0 += m;
    }
  }
  ++cohesion_samples_;
  next_cohesion_ = next_time(t, dt);
}

// ---- output ----------------------------------------------------------------------------
void Shadow::write(OutputDir &out) const {
  const std::size_t ne = s_.eps.edges.size() - 1, nr = s_.re.edges.size() - 1;
  for (const Model &m : drag_) {
    std::string csv =
        "eps_lo [1],eps_hi [1],re_lo [1],re_hi [1],samples [1],mean_ratio [1],std_ratio [1],force_ratio [1],"
        "mean_force_driving [N],mean_force_shadow [N]\n";
    for (std::size_t r = 0; r < nr; ++r)
      for (std::size_t e = 0; e < ne; ++e) {
        const Bin &b = m.bins[e + ne * r];
        if (!(b.samples > 0)) continue;
        csv += num(s_.eps.edges[e]) + "," + num(s_.eps.edges[e + 1]) + "," + num(s_.re.edges[r]) + "," +
               num(s_.re.edges[r + 1]) + "," + num(b.samples) + "," + num(mean_ratio(b)) + "," +
               num(std_ratio(b)) + "," + num(sum_ratio(b.sum_shadow, b.sum_driving)) + "," +
               num(b.sum_driving / b.samples) + "," + num(b.sum_shadow / b.samples) + "\n";
      }
    out.write("shadow_drag_" + m.name + ".csv", csv);
  }
  const std::size_t ng = s_.gap.edges.size() - 1, nv = s_.volume.edges.size() - 1;
  for (const Model &m : cohesion_) {
    std::string csv =
        "gap_lo [1],gap_hi [1],volume_lo [1],volume_hi [1],samples [1],mean_ratio [1],std_ratio [1],"
        "force_ratio [1],mean_capillary_driving [N],mean_capillary_shadow [N],beyond_rupture [1],"
        "lubrication_normal_ratio [1],lubrication_tangential_ratio [1]\n";
    for (std::size_t v = 0; v < nv; ++v)
      for (std::size_t g = 0; g < ng; ++g) {
        const Bin &b = m.bins[g + ng * v];
        if (!(b.samples > 0)) continue;
        csv += num(s_.gap.edges[g]) + "," + num(s_.gap.edges[g + 1]) + "," + num(s_.volume.edges[v]) + "," +
               num(s_.volume.edges[v + 1]) + "," + num(b.samples) + "," + num(mean_ratio(b)) + "," +
               num(std_ratio(b)) + "," + num(sum_ratio(b.sum_shadow, b.sum_driving)) + "," +
               num(b.sum_driving / b.samples) + "," + num(b.sum_shadow / b.samples) + "," +
               num(b.beyond_rupture) + "," + num(sum_ratio(b.lub_n_shadow, b.lub_n_driving)) + "," +
               num(sum_ratio(b.lub_t_shadow, b.lub_t_driving)) + "\n";
      }
    out.write("shadow_cohesion_" + m.name + ".csv", csv);
  }
}

nlohmann::json Shadow::observables() const {
  nlohmann::json o = nlohmann::json::object();
  if (!drag_.empty()) {
    nlohmann::json d = nlohmann::json::object();
    for (const Model &m : drag_) {
      const Bin &t = m.total;
      d[m.name] = {{"samples", t.samples},
                   {"mean_ratio", jnum(mean_ratio(t))},
                   {"std_ratio", jnum(std_ratio(t))},
                   {"force_ratio", jnum(sum_ratio(t.sum_shadow, t.sum_driving))},
                   {"outside_bins", m.outside}};
    }
    o["drag"] = d;
    o["drag_sample_times"] = drag_samples_;
  }
  if (!cohesion_.empty()) {
    nlohmann::json c = nlohmann::json::object();
    for (const Model &m : cohesion_) {
      const Bin &t = m.total;
      c[m.name] = {{"samples", t.samples},
                   {"mean_ratio", jnum(mean_ratio(t))},
                   {"std_ratio", jnum(std_ratio(t))},
                   {"force_ratio", jnum(sum_ratio(t.sum_shadow, t.sum_driving))},
                   {"beyond_rupture", t.beyond_rupture},
                   {"lubrication_normal_ratio", jnum(sum_ratio(t.lub_n_shadow, t.lub_n_driving))},
                   {"lubrication_tangential_ratio", jnum(sum_ratio(t.lub_t_shadow, t.lub_t_driving))},
                   {"outside_bins", m.outside}};
    }
    o["cohesion"] = c;
    o["cohesion_sample_times"] = cohesion_samples_;
  }
  return o;
}

// ---- checkpoints -----------------------------------------------------------------------
std::string Shadow::save_state() const {
  ckpt::Writer w;
  w.pod(next_drag_);
  w.pod(next_cohesion_);
  w.pod(drag_samples_);
  w.pod(cohesion_samples_);
  for (const auto *ms : {&drag_, &cohesion_})
    for (const Model &m : *ms) {
      w.str(m.name);
      w.vec(m.bins);
      w.pod(m.total);
      w.pod(m.outside);
    }
  return w.take();
}

void Shadow::load_state(const std::string &bytes) {
  ckpt::Reader r(bytes, "shadow");
  next_drag_ = r.pod<double>();
  next_cohesion_ = r.pod<double>();
  drag_samples_ = r.pod<std::uint64_t>();
  cohesion_samples_ = r.pod<std::uint64_t>();
  for (auto *ms : {&drag_, &cohesion_})
    for (Model &m : *ms) {
      const std::string name = r.str();
      if (name != m.name) r.fail("shadow model '" + name + "' where the scene has '" + m.name + "'");
      std::vector<Bin> bins = r.vec<Bin>();
      if (bins.size() != m.bins.size())
        r.fail("other bins than the scene's for shadow model '" + m.name + "'");
      m.bins = std::move(bins);
      m.total = r.pod<Bin>();
      m.outside = r.pod<double>();
    }
  r.expect_done();
}

}  // namespace wetbed::shadow
