// The gas solver's public side (gas.hpp): validation of the settings, the boundary
// patches laid on the grid, inputs, outputs and checkpoints. The step itself is in
// solver_step.cpp.
#include "gas/solver_impl.hpp"

#include <wetbed/kernel/errors.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace wetbed::gas {

namespace {

constexpr const char *kFaceNames[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};

std::string num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

// "[i]" (built by appending: GCC 12 warns falsely on "[" + to_string(i) + "]", -Wrestrict)
std::string bracket(std::size_t i) {
  std::string b(1, '[');
  b += std::to_string(i);
  b += ']';
  return b;
}

std::string kind_name(FaceKind k) {
  switch (k) {
    case FaceKind::no_slip:
      return "no_slip";
    case FaceKind::free_slip:
      return "free_slip";
    case FaceKind::pressure_outlet:
      return "pressure_outlet";
    case FaceKind::velocity_inlet:
      return "velocity_inlet";
  }
  return "?";
}

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Every problem in the settings, each with its path under s.scene_path.
std::vector<Issue> validate(const GasSettings &s) {
  std::vector<Issue> out;
  const std::string base = s.scene_path.empty() ? std::string("gas") : s.scene_path;
  auto add = [&](const std::string &path, const std::string &value, const std::string &msg) {
    out.push_back(Issue{base + "." + path, value, msg});
  };
  for (int a = 0; a < 3; ++a) {
    const std::string ax = bracket(std::size_t(a));
    if (s.cells[std::size_t(a)] < 1)
      add("cells" + ax, std::to_string(s.cells[std::size_t(a)]), "must be an integer >= 1");
    if (!(std::isfinite(s.lo[std::size_t(a)]) && std::isfinite(s.hi[std::size_t(a)]) &&
          s.hi[std::size_t(a)] > s.lo[std::size_t(a)]))
      add("hi" + ax, num(s.hi[std::size_t(a)]),
          "must be finite and > lo" + ax + " = " + num(s.lo[std::size_t(a)]));
    if (!std::isfinite(s.gravity[std::size_t(a)]))
      add("gravity" + ax, num(s.gravity[std::size_t(a)]), "must be finite");
  }
  if (!(std::isfinite(s.density) && s.density > 0)) add("density", num(s.density), "must be > 0 (kg/m^3)");
  if (!(std::isfinite(s.viscosity) && s.viscosity >= 0))
    add("viscosity", num(s.viscosity), "must be >= 0 (Pa s)");
  if (s.model != 'A' && s.model != 'B')
    add("model", std::string(1, s.model),
        "allowed: \"A\" (Anderson-Jackson model A: -eps grad p on the gas) or \"B\" (-grad p)");
  if (s.linear_solver != "cg" && s.linear_solver != "bicgstab")
    add("linear_solver", "\"" + s.linear_solver + "\"",
        "allowed: \"cg\" (CG, lagged Cholesky preconditioner) or \"bicgstab\" (BiCGSTAB, ILUT)");
  if (!(s.tolerance > 0 && s.tolerance < 1)) add("tolerance", num(s.tolerance), "must be in (0, 1)");
  if (s.max_iterations < 1) add("max_iterations", std::to_string(s.max_iterations), "must be >= 1");
  if (!(s.momentum_tolerance > 0 && s.momentum_tolerance < 1))
    add("momentum_tolerance", num(s.momentum_tolerance), "must be in (0, 1)");
  if (s.pressure_refactor_iterations < 1)
    add("pressure_refactor_iterations", std::to_string(s.pressure_refactor_iterations), "must be >= 1");
  if (s.momentum_max_iterations < 1)
    add("momentum_max_iterations", std::to_string(s.momentum_max_iterations), "must be >= 1");

  bool outlet = false;
  for (int f = 0; f < 6; ++f) {
    const FaceBC &bc = s.faces[std::size_t(f)];
    const std::string fp = std::string("faces.") + kFaceNames[f];
    const int axis = f / 2;
    if (bc.kind == FaceKind::pressure_outlet) {
      outlet = true;
      if (!std::isfinite(bc.pressure)) add(fp + ".pressure", num(bc.pressure), "must be finite (Pa)");
      if (s.cells[std::size_t(axis)] < 2)
        add(fp + ".kind", "\"pressure_outlet\"",
            "an outlet needs at least 2 cells along its axis (its pressure is extrapolated from two cells)");
    }
    if (bc.kind != FaceKind::velocity_inlet) {
      if (!bc.patches.empty())
        add(fp + ".patches", std::to_string(bc.patches.size()) + " patches",
            "only a velocity_inlet face has patches (this face is " + kind_name(bc.kind) + ")");
      continue;
    }
    if (bc.patches.empty()) add(fp + ".patches", "[]", "a velocity_inlet face needs at least one patch");
    if (bc.rest != FaceKind::no_slip && bc.rest != FaceKind::free_slip)
      add(fp + ".rest", "\"" + kind_name(bc.rest) + "\"",
          "allowed: \"no_slip\" or \"free_slip\" (the part of the face no patch covers)");
    int t[2], m = 0;
    for (int b = 0; b < 3; ++b)
      if (b != axis) t[m++] = b;
    for (std::size_t i = 0; i < bc.patches.size(); ++i) {
      const InletPatch &pa = bc.patches[i];
      const std::string pp = fp + ".patches" + bracket(i);
      if (!(std::isfinite(pa.velocity) && pa.velocity >= 0))
        add(pp + ".velocity", num(pa.velocity), "must be finite and >= 0 (m/s into the domain)");
      for (std::size_t r = 0; r < pa.ramp.size(); ++r) {
        const auto &pt = pa.ramp[r];
        if (!(std::isfinite(pt[0]) && std::isfinite(pt[1]) && pt[1] >= 0 &&
              (r == 0 || pt[0] > pa.ramp[r - 1][0]))) {
          std::string point = "[";  // built by appending: GCC 12's -Wrestrict misfires on "[" + string
          point += num(pt[0]);
          point += ", ";
          point += num(pt[1]);
          point += "]";
          add(pp + ".ramp" + bracket(r), point,
              "needs a finite time after the previous point's and a finite velocity >= 0");
        }
      }
      double area = 1;
      for (int j = 0; j < 2; ++j) {
        const auto tj = std::size_t(t[j]);
        if (!(pa.hi[std::size_t(j)] > pa.lo[std::size_t(j)]))
          add(pp + ".hi" + bracket(std::size_t(j)), num(pa.hi[std::size_t(j)]),
              "must be > lo" + bracket(std::size_t(j)) + " = " + num(pa.lo[std::size_t(j)]));
        area *= overlap(pa.lo[std::size_t(j)], pa.hi[std::size_t(j)], s.lo[tj], s.hi[tj]);
      }
      if (!(area > 0)) add(pp, "", "the patch does not overlap the face");
      for (std::size_t k = 0; k < i; ++k) {
        const InletPatch &pb = bc.patches[k];
        if (overlap(pa.lo[0], pa.hi[0], pb.lo[0], pb.hi[0]) *
                overlap(pa.lo[1], pa.hi[1], pb.lo[1], pb.hi[1]) >
            0)
          add(pp, "", "overlaps patch " + bracket(k) + ": patches must not overlap");
      }
    }
  }
  if (!outlet)
    add("faces", "",
        "at least one face must be a pressure_outlet (the incompressible gas needs somewhere for d(eps)/dt "
        "and the inflow to go)");
  return out;
}

}  // namespace

GasSolver::Impl::Impl(const GasSettings &settings) : s(settings) {
  if (auto issues = validate(s); !issues.empty()) throw InputError(std::move(issues));
  for (int a = 0; a < 3; ++a) {
    g.n[std::size_t(a)] = s.cells[std::size_t(a)];
    g.lo[std::size_t(a)] = s.lo[std::size_t(a)];
    g.h[std::size_t(a)] = (s.hi[std::size_t(a)] - s.lo[std::size_t(a)]) / s.cells[std::size_t(a)];
  }
  // Lay the patches on the cell faces: each cell face gets the area-weighted superficial
  // inflow of the patches over it, so the total inflow is exact whatever the alignment.
  for (int f = 0; f < 6; ++f) {
    BoundaryFace &b = bf[std::size_t(f)];
    const FaceBC &bc = s.faces[std::size_t(f)];
    b.axis = f / 2;
    b.side = f % 2;
    int m = 0;
    for (int a = 0; a < 3; ++a)
      if (a != b.axis) b.t[std::size_t(m++)] = a;
    const auto t0 = std::size_t(b.t[0]), t1 = std::size_t(b.t[1]);
    const std::size_t count = std::size_t(g.n[t0]) * std::size_t(g.n[t1]);
    b.inflow.assign(count, 0.0);
    b.kind.assign(count, Boundary::no_slip);
    for (int j = 0; j < g.n[t1]; ++j)
      for (int i = 0; i < g.n[t0]; ++i) {
        const std::size_t idx = std::size_t(i) + std::size_t(g.n[t0]) * std::size_t(j);
        switch (bc.kind) {
          case FaceKind::no_slip:
            b.kind[idx] = Boundary::no_slip;
            continue;
          case FaceKind::free_slip:
            b.kind[idx] = Boundary::free_slip;
            continue;
          case FaceKind::pressure_outlet:
            b.kind[idx] = Boundary::outlet;
            continue;
          case FaceKind::velocity_inlet:
            break;
        }
        const double x0 = g.lo[t0] + i * g.h[t0], y0 = g.lo[t1] + j * g.h[t1];
        double covered = 0, flow = 0;
        for (std::size_t pi = 0; pi < bc.patches.size(); ++pi) {
          const InletPatch &pa = bc.patches[pi];
          const double frac = overlap(pa.lo[0], pa.hi[0], x0, x0 + g.h[t0]) / g.h[t0] *
                              overlap(pa.lo[1], pa.hi[1], y0, y0 + g.h[t1]) / g.h[t1];
          covered += frac;
          if (pa.ramp.empty())
            flow += frac * pa.velocity;
          else if (frac > 0)
            b.scheduled.push_back({idx, pi, frac});  // its flow is added by set_inlet_time
        }
        if (covered > 1e-12) {
          b.kind[idx] = Boundary::inlet;
          b.inflow[idx] = flow;
        } else {
          b.kind[idx] = bc.rest == FaceKind::free_slip ? Boundary::free_slip : Boundary::no_slip;
        }
      }
    if (!b.scheduled.empty()) b.inflow_fixed = b.inflow;
  }
  set_inlet_time(0.0);
  const std::size_t nc = g.n_cells();
  p.assign(nc, 0.0);
  dp.assign(nc, 0.0);
  eps.assign(nc, 1.0);
  eps_old.assign(nc, 1.0);
  k.assign(nc, 0.0);
  for (int a = 0; a < 3; ++a) {
    const std::size_t nf = g.n_faces(a);
    u[std::size_t(a)].assign(nf, 0.0);
    phi[std::size_t(a)].assign(nf, 0.0);
    ustar[std::size_t(a)].assign(nf, 0.0);
    eps_f[std::size_t(a)].assign(nf, 1.0);
    tau_c[std::size_t(a)].assign(nc, 0.0);
    diag[std::size_t(a)].assign(nf, 0.0);
    coef[std::size_t(a)].assign(nf, 0.0);
    src[std::size_t(a)].assign(nc, 0.0);
    uc[std::size_t(a)].assign(nc, 0.0);
    grad[std::size_t(a)].assign(nc, 0.0);
    mom[std::size_t(a)].build(g.face_dims(a));
    mom_rhs[std::size_t(a)].resize(Eigen::Index(nf));
    mom_x[std::size_t(a)].resize(Eigen::Index(nf));
    mom_solver[std::size_t(a)].setTolerance(s.momentum_tolerance);
    mom_solver[std::size_t(a)].setMaxIterations(s.momentum_max_iterations);
  }
  pm.build(g.n);
  p_rhs.resize(Eigen::Index(nc));
  p_x.resize(Eigen::Index(nc));
  bicg.setMaxIterations(s.max_iterations);
  // Apply the boundary values (inlets) so that the fields are consistent from the start.
  for (int a = 0; a < 3; ++a)
    for_each_index(g.face_dims(a), [&](const std::array<int, 3> &q) {
      if (q[std::size_t(a)] == 0 || q[std::size_t(a)] == g.n[std::size_t(a)])
        u[std::size_t(a)][g.face(a, q)] = boundary_velocity(a, q, 0.0);
    });
  update_outputs();
}

double GasSolver::Impl::boundary_velocity(int a, const std::array<int, 3> &q, double outlet_value) const {
  const auto ua = std::size_t(a);
  const int side = q[ua] == 0 ? 0 : 1;
  std::array<int, 3> c = q;
  if (side == 1) c[ua] -= 1;
  switch (boundary(2 * a + side, q)) {
    case Boundary::no_slip:
    case Boundary::free_slip:
      return 0.0;
    case Boundary::outlet:
      return outlet_value;
    case Boundary::inlet: {
      const BoundaryFace &f = bf[std::size_t(2 * a + side)];
      // superficial inflow -> interstitial velocity of the adjacent cell's gas
      const double v = f.inflow[boundary_index(f, q)] / eps[g.cell(c)];
      return side == 0 ? v : -v;
    }
  }
  return 0.0;
}

void GasSolver::Impl::update_outputs() {
  // per cell: the face average of each component and the pressure gradient (central
  // inside, one-sided at the boundaries), with strides instead of index boxes
  const std::array<int, 3> n = g.n;
  const std::size_t nx = std::size_t(n[0]), ny = std::size_t(n[1]);
  const std::array<std::size_t, 3> cs = g.cell_strides();
  std::size_t c = 0;
  for (int iz = 0; iz < n[2]; ++iz)
    for (int iy = 0; iy < n[1]; ++iy)
      for (int ix = 0; ix < n[0]; ++ix, ++c) {
        const std::array<int, 3> q{ix, iy, iz};
        // the low face of cell c in each component's storage and the stride to its high face
        const std::size_t flo[3] = {std::size_t(ix) + (nx + 1) * (std::size_t(iy) + ny * std::size_t(iz)),
                                    std::size_t(ix) + nx * (std::size_t(iy) + (ny + 1) * std::size_t(iz)), c};
        const std::size_t fst[3] = {1, nx, nx * ny};
        for (std::size_t a = 0; a < 3; ++a) {
          uc[a][c] = 0.5 * (u[a][flo[a]] + u[a][flo[a] + fst[a]]);
          const bool down = q[a] > 0, up = q[a] + 1 < n[a];
          const int span = (up ? 1 : 0) + (down ? 1 : 0);
          const std::size_t lo = down ? c - cs[a] : c, hi = up ? c + cs[a] : c;
          grad[a][c] = span > 0 ? (p[hi] - p[lo]) / (span * g.h[a]) : 0.0;
        }
      }
}

GasSolver::GasSolver(const GasSettings &s) : impl_(new Impl(s)) {}
GasSolver::~GasSolver() { delete impl_; }

const GasSettings &GasSolver::settings() const { return impl_->s; }
std::array<int, 3> GasSolver::cells() const { return impl_->g.n; }
std::array<double, 3> GasSolver::cell_size() const { return impl_->g.h; }
std::size_t GasSolver::n_cells() const { return impl_->g.n_cells(); }

void GasSolver::set_void_fraction(std::span<const double> e) {
  Impl &m = *impl_;
  if (e.size() != m.g.n_cells())
    throw InputError("gas: set_void_fraction got " + std::to_string(e.size()) + " values for " +
                     std::to_string(m.g.n_cells()) + " cells");
  for (std::size_t c = 0; c < e.size(); ++c) {
    if (!std::isfinite(e[c]))
      throw NonFiniteError("gas: void fraction of cell " + std::to_string(c) + " is " + num(e[c]));
    // (0, 1] with room for the round-off of a void-fraction sum
    if (!(e[c] > 0 && e[c] <= 1 + 1e-9))
      throw InputError("gas: void fraction of cell " + std::to_string(c) + " is " + num(e[c]) +
                       ", allowed (0, 1] (the coupling's guards bound it)");
  }
  m.eps.assign(e.begin(), e.end());
  if (!m.eps_set) {
    m.eps_old = m.eps;
    m.eps_set = true;
  }
}

void GasSolver::set_exchange(std::span<const double> kk, std::span<const double> sx,
                             std::span<const double> sy, std::span<const double> sz) {
  Impl &m = *impl_;
  const std::size_t n = m.g.n_cells();
  if (kk.size() != n || sx.size() != n || sy.size() != n || sz.size() != n)
    throw InputError("gas: set_exchange needs " + std::to_string(n) + " values per field (got k " +
                     std::to_string(kk.size()) + ", sx " + std::to_string(sx.size()) + ", sy " +
                     std::to_string(sy.size()) + ", sz " + std::to_string(sz.size()) + ")");
  for (std::size_t c = 0; c < n; ++c) {
    if (!(std::isfinite(kk[c]) && std::isfinite(sx[c]) && std::isfinite(sy[c]) && std::isfinite(sz[c])))
      throw NonFiniteError("gas: exchange term of cell " + std::to_string(c) + " is not finite (k " +
                           num(kk[c]) + ", s = " + num(sx[c]) + " " + num(sy[c]) + " " + num(sz[c]) + ")");
    if (kk[c] < 0)
      throw InputError("gas: exchange coefficient k of cell " + std::to_string(c) + " is " + num(kk[c]) +
                       ", must be >= 0");
  }
  m.k.assign(kk.begin(), kk.end());
  m.src[0].assign(sx.begin(), sx.end());
  m.src[1].assign(sy.begin(), sy.end());
  m.src[2].assign(sz.begin(), sz.end());
}

void GasSolver::Impl::set_inlet_time(double t) {
  for (int f = 0; f < 6; ++f) {
    BoundaryFace &b = bf[std::size_t(f)];
    if (b.scheduled.empty()) continue;
    const std::vector<InletPatch> &patches = s.faces[std::size_t(f)].patches;
    b.inflow = b.inflow_fixed;
    for (const BoundaryFace::Scheduled &sc : b.scheduled)
      b.inflow[sc.index] += sc.fraction * patches[sc.patch].velocity_at(t);
  }
}

void GasSolver::set_inlet_time(double t) {
  if (!std::isfinite(t)) throw InputError("gas: set_inlet_time needs a finite time (got " + num(t) + ")");
  impl_->set_inlet_time(t);
}

double InletPatch::velocity_at(double t) const {
  if (ramp.empty()) return velocity;
  if (t <= ramp.front()[0]) return ramp.front()[1];
  if (t >= ramp.back()[0]) return ramp.back()[1];
  const auto next = std::upper_bound(ramp.begin(), ramp.end(), t,
                                     [](double x, const std::array<double, 2> &p) { return x < p[0]; });
  const auto &b = *next, &a = *(next - 1);
  return a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0]);
}

double max_inlet_speed(const GasSettings &s) {
  double umax = 0;
  for (const FaceBC &bc : s.faces)
    for (const InletPatch &pt : bc.patches) {
      umax = std::max(umax, pt.velocity);
      for (const auto &r : pt.ramp) umax = std::max(umax, r[1]);
    }
  return umax;
}

StepReport GasSolver::advance(double dt) {
  if (!(std::isfinite(dt) && dt > 0)) throw InputError("gas: advance needs dt > 0 (got " + num(dt) + ")");
  return impl_->advance(dt);
}

std::span<const double> GasSolver::ux() const { return impl_->uc[0]; }
std::span<const double> GasSolver::uy() const { return impl_->uc[1]; }
std::span<const double> GasSolver::uz() const { return impl_->uc[2]; }
std::span<const double> GasSolver::p() const { return impl_->p; }
std::span<const double> GasSolver::dpdx() const { return impl_->grad[0]; }
std::span<const double> GasSolver::dpdy() const { return impl_->grad[1]; }
std::span<const double> GasSolver::dpdz() const { return impl_->grad[2]; }
std::span<const double> GasSolver::eps() const { return impl_->eps; }
std::span<const double> GasSolver::u_face() const { return impl_->u[0]; }
std::span<const double> GasSolver::v_face() const { return impl_->u[1]; }
std::span<const double> GasSolver::w_face() const { return impl_->u[2]; }

void GasSolver::initialise(double vx, double vy, double vz) {
  Impl &m = *impl_;
  const std::array<double, 3> v{vx, vy, vz};
  for (int a = 0; a < 3; ++a) {
    const auto ua = std::size_t(a);
    for_each_index(m.g.face_dims(a), [&](const std::array<int, 3> &q) {
      const bool boundary = q[ua] == 0 || q[ua] == m.g.n[ua];
      m.u[ua][m.g.face(a, q)] = boundary ? m.boundary_velocity(a, q, v[ua]) : v[ua];
    });
  }
  m.update_outputs();
}

// Checkpoint layout: magic, version, cell counts, then every state array as raw doubles
// (bitwise round trip), the flags last.
namespace {
constexpr char kMagic[8] = {'W', 'B', 'G', 'A', 'S', 0, 0, 1};

void put(std::string &out, const void *data, std::size_t bytes) {
  out.append(static_cast<const char *>(data), bytes);
}
void put_vec(std::string &out, const std::vector<double> &v) {
  const std::uint64_t n = v.size();
  put(out, &n, sizeof n);
  put(out, v.data(), v.size() * sizeof(double));
}
struct Reader {
  const std::string &in;
  std::size_t at = 0;
  void get(void *data, std::size_t bytes) {
    if (at + bytes > in.size()) throw InputError("gas: checkpoint state is truncated");
    std::memcpy(data, in.data() + at, bytes);
    at += bytes;
  }
  void get_vec(std::vector<double> &v, const char *what) {
    std::uint64_t n = 0;
    get(&n, sizeof n);
    if (n != v.size())
      throw InputError(std::string("gas: checkpoint field ") + what + " has " + std::to_string(n) +
                       " values, this grid needs " + std::to_string(v.size()));
    get(v.data(), v.size() * sizeof(double));
    finite(v.data(), v.size(), what);
  }
  // an edited checkpoint (its CRC valid) is refused here, not by the solver later
  static void finite(const double *v, std::size_t n, const char *what) {
    for (std::size_t k = 0; k < n; ++k)
      if (!std::isfinite(v[k]))
        throw InputError(std::string("gas: checkpoint field ") + what + " holds a non-finite value at " +
                         std::to_string(k));
  }
};
}  // namespace

std::string GasSolver::save_state() const {
  const Impl &m = *impl_;
  std::string out;
  put(out, kMagic, sizeof kMagic);
  put(out, m.g.n.data(), sizeof(int) * 3);
  for (const auto &v : m.u) put_vec(out, v);
  put_vec(out, m.p);
  put_vec(out, m.dp);
  put_vec(out, m.eps);
  put_vec(out, m.eps_old);
  put_vec(out, m.k);
  for (const auto &v : m.src) put_vec(out, v);
  const std::uint8_t eps_set = m.eps_set ? 1 : 0;
  put(out, &eps_set, 1);
  const std::int64_t steps = m.steps;
  put(out, &steps, sizeof steps);
  // the pressure preconditioner's source matrix (empty before the first "cg" solve)
  const std::int32_t last_iterations = m.last_iterations;
  put(out, &last_iterations, sizeof last_iterations);
  put_vec(out, m.chol_values);
  return out;
}

void GasSolver::load_state(const std::string &bytes) {
  Impl &m = *impl_;
  Reader r{bytes};
  char magic[8];
  r.get(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw InputError("gas: not a gas-solver checkpoint state (bad magic/version)");
  std::array<int, 3> n{};
  r.get(n.data(), sizeof(int) * 3);
  if (n != m.g.n)
    throw InputError("gas: checkpoint grid " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" +
                     std::to_string(n[2]) + " differs from this solver's " + std::to_string(m.g.n[0]) + "x" +
                     std::to_string(m.g.n[1]) + "x" + std::to_string(m.g.n[2]));
  // read into a copy first so that a bad state leaves the solver as it was
  struct Fields {
    std::array<std::vector<double>, 3> u, src;
    std::vector<double> p, dp, eps, eps_old, k;
  } t{m.u, m.src, m.p, m.dp, m.eps, m.eps_old, m.k};
  for (auto &v : t.u) r.get_vec(v, "u");
  r.get_vec(t.p, "p");
  r.get_vec(t.dp, "dp");
  r.get_vec(t.eps, "eps");
  r.get_vec(t.eps_old, "eps_old");
  r.get_vec(t.k, "k");
  for (auto &v : t.src) r.get_vec(v, "exchange source");
  std::uint8_t eps_set = 0;
  r.get(&eps_set, 1);
  std::int64_t steps = 0;
  r.get(&steps, sizeof steps);
  std::int32_t last_iterations = 0;
  r.get(&last_iterations, sizeof last_iterations);
  std::uint64_t n_chol = 0;
  r.get(&n_chol, sizeof n_chol);
  if (n_chol != 0 && n_chol != std::uint64_t(m.pm.m.nonZeros()))
    throw InputError("gas: checkpoint pressure preconditioner has " + std::to_string(n_chol) +
                     " values, this grid needs " + std::to_string(m.pm.m.nonZeros()));
  std::vector<double> chol_values(n_chol);
  r.get(chol_values.data(), n_chol * sizeof(double));
  Reader::finite(chol_values.data(), chol_values.size(), "preconditioner source matrix");
  if (r.at != bytes.size()) throw InputError("gas: checkpoint state has trailing bytes");
  m.u = std::move(t.u);
  m.p = std::move(t.p);
  m.dp = std::move(t.dp);
  m.eps = std::move(t.eps);
  m.eps_old = std::move(t.eps_old);
  m.k = std::move(t.k);
  m.src = std::move(t.src);
  m.eps_set = eps_set != 0;
  m.steps = steps;
  m.last_iterations = last_iterations;
  m.chol_values.clear();
  if (!chol_values.empty()) {  // rebuild the same preconditioner the saved run had
    std::copy(chol_values.begin(), chol_values.end(), m.pm.m.valuePtr());
    if (!m.pressure_analysed) m.chol.analyzePattern(m.pm.m);
    m.pressure_analysed = true;
    m.factorize_pressure(nullptr);
  }
  m.update_outputs();
}

}  // namespace wetbed::gas
