// Internal state of the gas solver (gas.hpp), shared by its source files. Not installed.
#pragma once

#include <wetbed/kernel/gas.hpp>

// The gas grid's systems are small (thousands of unknowns): Eigen's OpenMP sparse
// matrix-vector product (on when the library builds with OpenMP) costs far more in thread
// start-up and spin-waits than it saves (measured: 90 % of a step in libgomp).
#ifndef EIGEN_DONT_PARALLELIZE
#define EIGEN_DONT_PARALLELIZE
#endif
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/Sparse>

#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace wetbed::gas {

// Index arithmetic of the MAC grid: cells x-fastest, faces of component a with n[a]+1
// along a, both in the same x-fastest order (gas.hpp storage note).
struct Grid {
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> h{1, 1, 1}, lo{0, 0, 0};

  std::size_t n_cells() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
  // 1 / h per axis: the step's loops multiply by these instead of dividing per face
  std::array<double, 3> inv_h() const { return {1.0 / h[0], 1.0 / h[1], 1.0 / h[2]}; }
  std::array<int, 3> face_dims(int a) const {
    std::array<int, 3> d = n;
    d[a] += 1;
    return d;
  }
  std::size_t n_faces(int a) const {
    const auto d = face_dims(a);
    return std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(d[2]);
  }
  std::size_t cell(const std::array<int, 3> &q) const {
    return std::size_t(q[0]) +
           std::size_t(n[0]) * (std::size_t(q[1]) + std::size_t(n[1]) * std::size_t(q[2]));
  }
  std::size_t face(int a, const std::array<int, 3> &q) const {
    const auto d = face_dims(a);
    return std::size_t(q[0]) +
           std::size_t(d[0]) * (std::size_t(q[1]) + std::size_t(d[1]) * std::size_t(q[2]));
  }
  std::array<std::size_t, 3> cell_strides() const {
    return {1, std::size_t(n[0]), std::size_t(n[0]) * std::size_t(n[1])};
  }
  std::array<std::size_t, 3> face_strides(int a) const {
    const auto d = face_dims(a);
    return {1, std::size_t(d[0]), std::size_t(d[0]) * std::size_t(d[1])};
  }
  double h_min() const { return std::min(h[0], std::min(h[1], h[2])); }
};

// Calls f(q) for every index q of a box of dimensions d, x fastest (the storage order).
template <class F>
inline void for_each_index(const std::array<int, 3> &d, F &&f) {
  std::array<int, 3> q{};
  for (q[2] = 0; q[2] < d[2]; ++q[2])
    for (q[1] = 0; q[1] < d[1]; ++q[1])
      for (q[0] = 0; q[0] < d[0]; ++q[0]) f(q);
}

// The faces of component A (a compile-time axis, so that q[A] is no run-time index) in
// storage order: f(fi, q, cL, cR) with fi the face index, q its index box coordinates, cR
// the cell on its high side (valid when q[A] < n[A]) and cL the cell on its low side
// (valid when q[A] > 0; the unsigned value wraps otherwise and must not be used).
template <int A, class F>
inline void for_each_face(const Grid &g, F &&f) {
  const std::array<int, 3> d = g.face_dims(A);
  const std::size_t nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
  const std::size_t sa = A == 0 ? 1 : A == 1 ? nx : nx * ny;
  std::size_t fi = 0;
  std::array<int, 3> q{};
  for (q[2] = 0; q[2] < d[2]; ++q[2])
    for (q[1] = 0; q[1] < d[1]; ++q[1]) {
      const std::size_t row = nx * (std::size_t(q[1]) + ny * std::size_t(q[2]));
      for (q[0] = 0; q[0] < d[0]; ++q[0], ++fi) {
        const std::size_t cR = row + std::size_t(q[0]);
        f(fi, static_cast<const std::array<int, 3> &>(q), cR - sa, cR);
      }
    }
}

// Calls f(std::integral_constant<int, a>{}): a run-time axis as a compile-time one.
template <class F>
inline void with_axis(int a, F &&f) {
  switch (a) {
    case 0:
      f(std::integral_constant<int, 0>{});
      break;
    case 1:
      f(std::integral_constant<int, 1>{});
      break;
    default:
      f(std::integral_constant<int, 2>{});
      break;
  }
}

// What a boundary face of one cell is, after the patches have been laid on it.
enum class Boundary : unsigned char { no_slip, free_slip, outlet, inlet };

// The per-cell faces of one domain face: kind and (inlets) the superficial inflow
// velocity, area-weighted over the patches covering that cell face.
struct BoundaryFace {
  int axis = 0, side = 0;      // side 0: the min face, 1: the max face
  std::array<int, 2> t{};      // the tangential axes, in x,y,z order
  std::vector<Boundary> kind;  // index: i_t0 + n[t0] * i_t1
  std::vector<double> inflow;  // m/s, superficial, into the domain
  // Scheduled patches (InletPatch::ramp) only: the constant patches' part of inflow, and
  // each scheduled patch's area fraction of a cell face; set_inlet_time adds them up.
  struct Scheduled {
    std::size_t index, patch;
    double fraction;
  };
  std::vector<Scheduled> scheduled;
  std::vector<double> inflow_fixed;
};

// A sparse matrix with a fixed 7-point pattern whose values are rewritten in place every
// step: slot 0 is the diagonal, slots 1..6 the neighbours -x,+x,-y,+y,-z,+z (absent ones
// have position -1). The pattern is built once per grid.
template <int Order>
struct StencilMatrix {
  Eigen::SparseMatrix<double, Order, int> m;
  std::vector<long> pos;  // rows * 7

  void build(const std::array<int, 3> &dims);
  double &at(std::size_t row, int slot) { return m.valuePtr()[pos[row * 7 + std::size_t(slot)]]; }
  bool has(std::size_t row, int slot) const { return pos[row * 7 + std::size_t(slot)] >= 0; }
  void zero() { std::fill(m.valuePtr(), m.valuePtr() + m.nonZeros(), 0.0); }
};

inline int slot_of(int axis, int dir) { return 1 + 2 * axis + (dir > 0 ? 1 : 0); }

template <int Order>
void StencilMatrix<Order>::build(const std::array<int, 3> &dims) {
  const std::size_t rows = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  auto index = [&](const std::array<int, 3> &q) {
    return std::size_t(q[0]) +
           std::size_t(dims[0]) * (std::size_t(q[1]) + std::size_t(dims[1]) * std::size_t(q[2]));
  };
  std::vector<Eigen::Triplet<double, int>> trip;
  trip.reserve(rows * 7);
  for_each_index(dims, [&](const std::array<int, 3> &q) {
    const int r = int(index(q));
    trip.emplace_back(r, r, 1.0);
    for (int a = 0; a < 3; ++a)
      for (int s = -1; s <= 1; s += 2) {
        std::array<int, 3> nb = q;
        nb[a] += s;
        if (nb[a] < 0 || nb[a] >= dims[a]) continue;
        trip.emplace_back(r, int(index(nb)), 1.0);
      }
  });
  m.resize(int(rows), int(rows));
  m.setFromTriplets(trip.begin(), trip.end());
  m.makeCompressed();
  pos.assign(rows * 7, -1);
  for_each_index(dims, [&](const std::array<int, 3> &q) {
    const std::size_t r = index(q);
    pos[r * 7] = &m.coeffRef(int(r), int(r)) - m.valuePtr();
    for (int a = 0; a < 3; ++a)
      for (int s = -1; s <= 1; s += 2) {
        std::array<int, 3> nb = q;
        nb[a] += s;
        if (nb[a] < 0 || nb[a] >= dims[a]) continue;
        pos[r * 7 + std::size_t(slot_of(a, s))] = &m.coeffRef(int(r), int(index(nb))) - m.valuePtr();
      }
  });
}

using MomentumMatrix = StencilMatrix<Eigen::RowMajor>;
using PressureMatrix = StencilMatrix<Eigen::ColMajor>;

struct GasSolver::Impl {
  GasSettings s;
  Grid g;
  std::array<BoundaryFace, 6> bf;  // indexed by FaceId

  // State (all of it saved by save_state).
  std::array<std::vector<double>, 3> u;    // face velocities (interstitial)
  std::vector<double> p;                   // cell pressure, Pa
  std::vector<double> dp;                  // last pressure increment: the next solve's guess
  std::vector<double> eps, eps_old;        // gas fraction now / at the last advance
  std::vector<double> k;                   // exchange coefficient, kg m^-3 s^-1
  std::array<std::vector<double>, 3> src;  // exchange source, N/m^3
  bool eps_set = false;
  long steps = 0;

  // Derived outputs (recomputed from the state).
  std::array<std::vector<double>, 3> uc, grad;

  // Work space and solvers, set up once per grid.
  std::array<std::vector<double>, 3> phi;    // old superficial face velocity eps_f u
  std::array<std::vector<double>, 3> eps_f;  // this step's gas fraction on the faces
  std::array<std::vector<double>, 3> tau_c;  // cell-centred normal viscous stress (explicit)
  std::array<std::vector<double>, 3> ustar;  // predicted face velocities
  std::array<std::vector<double>, 3> diag;   // rho eps_old/dt + k per face (per volume)
  std::array<std::vector<double>, 3> coef;   // pressure coefficient eps_m / a_P per face
  std::array<MomentumMatrix, 3> mom;
  std::array<Eigen::VectorXd, 3> mom_rhs, mom_x, mom_diag;
  std::array<Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::RowMajor, int>,
                             Eigen::DiagonalPreconditioner<double>>,
             3>
      mom_solver;
  PressureMatrix pm;
  Eigen::VectorXd p_rhs, p_x;
  // "cg": conjugate gradients preconditioned by the exact Cholesky (LDL^T, AMD ordering)
  // factorization of a recent pressure matrix, refreshed when a solve needed more than
  // s.pressure_refactor_iterations iterations (eps moves little per gas step, so the lagged
  // factor stays an excellent preconditioner). chol_values: the matrix it was computed
  // from (saved in checkpoints so a restart continues bitwise).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::Lower,
                        Eigen::AMDOrdering<int>>
      chol;
  std::vector<double> chol_values;
  int last_iterations = 0;
  Eigen::VectorXd cg_r, cg_z, cg_p, cg_q, cg_r0;
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::ColMajor, int>, Eigen::IncompleteLUT<double, int>> bicg;
  bool pressure_analysed = false;
  double velocity_scale = 0;  // this step's largest velocity (momentum solves' residual floor)

  explicit Impl(const GasSettings &settings);

  // Boundary of the cell face of cell q on domain face f (q's coordinate on f's axis is
  // ignored).
  std::size_t boundary_index(const BoundaryFace &f, const std::array<int, 3> &q) const {
    return std::size_t(q[f.t[0]]) + std::size_t(g.n[f.t[0]]) * std::size_t(q[f.t[1]]);
  }
  Boundary boundary(int face_id, const std::array<int, 3> &q) const {
    const BoundaryFace &f = bf[std::size_t(face_id)];
    return f.kind[boundary_index(f, q)];
  }
  // The velocity a boundary face of component a at face index q must have (walls,
  // inlets); outlets have none (zero normal gradient) and return the value passed.
  double boundary_velocity(int a, const std::array<int, 3> &q, double outlet_value) const;

  StepReport advance(double dt);
  void set_inlet_time(double t);
  void assemble_momentum(int a, double dt);
  template <int A>
  void assemble_momentum_axis(double dt);
  void solve_momentum(int a, StepReport &rep);
  // The pressure projection, in the order project() runs its steps.
  void project(double dt, StepReport &rep);
  double pressure_face_coefficients();  // coef = e_m / a_P per face; returns max |u*|
  double assemble_pressure(double dt);  // the increment's system pm, p_rhs; returns max |d eps/dt|
  void solve_pressure(double dt, double umax_star, double ddt_max, StepReport &rep);  // p_x
  [[noreturn]] void pressure_failure(const Eigen::VectorXd &res, int iterations, double error, double dt,
                                     const StepReport &rep) const;
  void correct_face_velocities();
  void check_projected_fields(double dt) const;
  double commit_projection(double dt, StepReport &rep);  // returns max |u|
  void continuity_residual(double dt, double umax, StepReport &rep);
  // the outlet's pressure increment: p_out minus the pressure extrapolated to the face
  double outlet_delta(int d, int sgn, const std::array<int, 3> &c) const;
  // the low face of cell (ix, iy, iz) (index c) in each component's storage
  std::array<std::size_t, 3> low_faces(int ix, int iy, int iz, std::size_t c) const;
  int pcg(double threshold, Eigen::VectorXd &x, const Eigen::VectorXd &r0, bool &converged);
  void factorize_pressure(StepReport *rep);
  void update_outputs();
  void check_finite(const char *stage) const;
};

}  // namespace wetbed::gas
