// One gas step (gas.hpp): an implicit momentum predictor per velocity component, then an
// incremental pressure correction (projection) that makes the new velocity satisfy the
// discrete continuity equation with d(eps)/dt.
//
// Momentum, per unit volume at a face f (interstitial velocity u, superficial phi = eps_f u):
//   rho eps_f^old (u - u^n)/dt + rho (phi^n . grad) u   [first-order upwind, "bounded":
//                                                        the continuity residual times u
//                                                        is subtracted, so the matrix is an
//                                                        M-matrix for any dt]
//   = div(eps mu grad u)                                 [implicit]
//   + div(eps mu (grad u)^T) - 2/3 grad(eps mu div u)    [explicit, old velocity]
//   - e_m grad p^n + eps_f rho g + s_f - k_f u           [k implicit]
// with e_m = eps_f (model A) or 1 (model B). Each component's matrix is solved by
// BiCGSTAB (Jacobi preconditioner).
//
// Pressure: u = u* - c_f grad p', c_f = e_m / (rho eps_f^old / dt + k_f) (the implicit
// exchange k weakens the correction too; the full diagonal, as in SIMPLE, would need
// under-relaxation, this SIMPLEC-like choice does not), and
//   sum_faces eps_f c_f grad p' . n A = sum_faces eps_f u* . n A + V (eps - eps^old)/dt
// a symmetric positive-definite system (pressure outlets give its Dirichlet rows), solved by
// CG preconditioned with a lagged exact Cholesky factorization (refreshed when the
// iterations grow), or by ILUT BiCGSTAB. The outlet's pressure increment is
// p_out - (the pressure extrapolated linearly from the two cells below it), so at a steady
// state the pressure field meets p_out at the outlet face. p <- p + p'.
//
// Boundary faces: walls u.n = 0 (no-slip: tangential velocity 0 at the wall, from a ghost
// at distance h/2; free-slip: zero tangential stress); inlets prescribe the superficial
// inflow (gas velocity = inflow / eps of the adjacent cell) and zero tangential velocity;
// outlets zero normal gradient of the velocity.
#include "gas/solver_impl.hpp"

#include <wetbed/kernel/errors.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

namespace wetbed::gas {

namespace {
constexpr const char *kComponent[3] = {"u (x)", "v (y)", "w (z)"};
constexpr const char *kAxis = "xyz";

std::string where(const Grid &g, const std::array<int, 3> &c) {
  std::ostringstream o;
  o << "cell (" << c[0] << ", " << c[1] << ", " << c[2] << ") at (" << g.lo[0] + (c[0] + 0.5) * g.h[0] << ", "
    << g.lo[1] + (c[1] + 0.5) * g.h[1] << ", " << g.lo[2] + (c[2] + 0.5) * g.h[2] << ") m";
  return o.str();
}

std::array<int, 3> cell_coords(const Grid &g, std::size_t c) {
  const auto nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
  return {int(c % nx), int((c / nx) % ny), int(c / (nx * ny))};
}
}  // namespace

StepReport GasSolver::Impl::advance(double dt) {
  StepReport rep;
  // the gas fraction on the faces, old and new (the mean of the two cells; a boundary face
  // takes its cell's)
  for (int a = 0; a < 3; ++a)
    with_axis(a, [&](auto axis) {
      constexpr int A = decltype(axis)::value;
      const int na = g.n[A];
      const double *eo = eps_old.data(), *en = eps.data(), *ua = u[A].data();
      double *ph = phi[A].data(), *ef = eps_f[A].data();
      for_each_face<A>(g, [&](std::size_t f, const std::array<int, 3> &q, std::size_t cL, std::size_t cR) {
        double e_old, e_new;
        if (q[A] == 0) {
          e_old = eo[cR];
          e_new = en[cR];
        } else if (q[A] == na) {
          e_old = eo[cL];
          e_new = en[cL];
        } else {
          e_old = 0.5 * (eo[cL] + eo[cR]);
          e_new = 0.5 * (en[cL] + en[cR]);
        }
        ph[f] = e_old * ua[f];
        ef[f] = e_new;
      });
    });
  // the normal viscous stresses at the cell centres, eps mu (du_a/dx_a - 2/3 div u), for
  // the explicit part of div(eps tau)
  if (s.viscosity > 0) {
    const std::size_t nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
    const double *u0 = u[0].data(), *u1 = u[1].data(), *u2 = u[2].data();
    const std::array<double, 3> inv_h = g.inv_h();
    std::size_t i = 0;
    for (int iz = 0; iz < g.n[2]; ++iz)
      for (int iy = 0; iy < g.n[1]; ++iy)
        for (int ix = 0; ix < g.n[0]; ++ix, ++i) {
          // the low faces of cell i in each component's storage; the high ones one stride on
          const std::size_t f0 = std::size_t(ix) + (nx + 1) * (std::size_t(iy) + ny * std::size_t(iz));
          const std::size_t f1 = std::size_t(ix) + nx * (std::size_t(iy) + (ny + 1) * std::size_t(iz));
          const std::size_t f2 = i;
          double du[3], div = 0;
          du[0] = (u0[f0 + 1] - u0[f0]) * inv_h[0];
          du[1] = (u1[f1 + nx] - u1[f1]) * inv_h[1];
          du[2] = (u2[f2 + nx * ny] - u2[f2]) * inv_h[2];
          for (int d = 0; d < 3; ++d) div += du[d];
          for (int d = 0; d < 3; ++d)
            tau_c[std::size_t(d)][i] = s.viscosity * eps[i] * (du[d] - 2.0 / 3.0 * div);
        }
  }
  velocity_scale = 0;
  for (int a = 0; a < 3; ++a)
    for (double v : u[std::size_t(a)]) velocity_scale = std::max(velocity_scale, std::abs(v));
  const double eps_min = *std::min_element(eps.begin(), eps.end());
  for (const BoundaryFace &f : bf)
    for (double v : f.inflow) velocity_scale = std::max(velocity_scale, v / eps_min);
  velocity_scale = std::max(velocity_scale, std::hypot(s.gravity[0], s.gravity[1], s.gravity[2]) * dt);
  // The three components are independent (own matrix, solver and right-hand side, shared
  // inputs read only): they run concurrently, each with its own report, combined in
  // component order (the same result on any number of threads); on two threads the first
  // free one takes the third.
  std::array<StepReport, 3> part;
  std::array<std::exception_ptr, 3> failure;
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::min(3, omp_get_max_threads()))
  for (int a = 0; a < 3; ++a) {
    try {
      assemble_momentum(a, dt);
      solve_momentum(a, part[std::size_t(a)]);
    } catch (...) {
      failure[std::size_t(a)] = std::current_exception();
    }
  }
  for (const std::exception_ptr &f : failure)
    if (f) std::rethrow_exception(f);
  for (const StepReport &r : part) {
    rep.momentum_iterations += r.momentum_iterations;
    rep.momentum_residual = std::max(rep.momentum_residual, r.momentum_residual);
  }
  project(dt, rep);
  eps_old = eps;
  ++steps;
  update_outputs();
  return rep;
}

void GasSolver::Impl::assemble_momentum(int a, double dt) {
  with_axis(a, [&](auto axis) { assemble_momentum_axis<decltype(axis)::value>(dt); });
}

template <int A>
void GasSolver::Impl::assemble_momentum_axis(double dt) {
  constexpr int a = A;
  constexpr auto ua = std::size_t(A);
  MomentumMatrix &M = mom[ua];
  double *val = M.m.valuePtr();
  const long *pos = M.pos.data();
  Eigen::VectorXd &b = mom_rhs[ua];
  const double rho = s.density, mu = s.viscosity;
  const bool conv = s.convection, model_a = s.model == 'A';
  // the grid's and the step's constants as factors: a division per term and face was a
  // third of the assembly's time
  const double rho_dt = rho / dt;
  const std::array<double, 3> inv_h = g.inv_h();
  std::array<double, 3> mu_h2{}, half_rho_h{};
  for (std::size_t d = 0; d < 3; ++d) {
    mu_h2[d] = mu / (g.h[d] * g.h[d]);
    half_rho_h[d] = conv ? 0.5 * rho / g.h[d] : 0.0;
  }
  const double inv_ha = inv_h[ua], mu_h2a = mu_h2[ua], half_rho_ha = half_rho_h[ua];
  const double *__restrict ua_old = u[ua].data(), *__restrict tau_a = tau_c[ua].data(),
                           *__restrict phi_a = phi[ua].data();
  // the fields as plain pointers: the loads stay out of the face loop (through the members
  // they were repeated after every store into the matrix)
  const double *__restrict en = eps.data(), *__restrict eo = eps_old.data(), *__restrict kx = k.data();
  const double *__restrict pc = p.data(), *__restrict sa = src[ua].data();
  double *__restrict dga = diag[ua].data(), *__restrict bv = b.data();
  // index strides: of this component's faces (fs), of the cells (cs), of each
  // component's faces (fsd[d]) so that neighbours are offsets, not index arithmetic
  const auto fs = g.face_strides(a);
  const auto cs = g.cell_strides();
  std::array<std::array<std::size_t, 3>, 3> fsd{};
  for (int d = 0; d < 3; ++d) fsd[std::size_t(d)] = g.face_strides(d);
  M.zero();

  for_each_index(g.face_dims(a), [&](const std::array<int, 3> &q) {
    const std::size_t r = q[0] * fs[0] + q[1] * fs[1] + q[2] * fs[2];
    const long *rp = pos + r * 7;
    if (q[ua] == 0 || q[ua] == g.n[ua]) {
      const int side = q[ua] == 0 ? 0 : 1;
      val[rp[0]] = 1.0;
      if (boundary(2 * a + side, q) == Boundary::outlet) {
        val[rp[slot_of(a, side == 0 ? +1 : -1)]] = -1.0;  // zero normal gradient
        bv[r] = 0.0;
      } else {
        bv[r] = boundary_velocity(a, q, 0.0);
      }
      dga[r] = 1.0;
      return;
    }
    const std::size_t cR = q[0] * cs[0] + q[1] * cs[1] + q[2] * cs[2], cL = cR - cs[ua];
    const double e_old = 0.5 * (eo[cL] + eo[cR]);
    const double e_new = 0.5 * (en[cL] + en[cR]);
    // the time and exchange part of the diagonal is also the pressure correction's
    // coefficient (SIMPLEC-like: the neighbour terms cancel against the full diagonal)
    const double a_time = rho_dt * e_old + 0.5 * (kx[cL] + kx[cR]);
    double aP = a_time;
    double rhs = rho_dt * e_old * ua_old[r];

    // along a: the control-volume faces are the cell centres L and R
    {
      const double Fp = half_rho_ha * (phi_a[r] + phi_a[r + fs[ua]]);
      const double Fm = -half_rho_ha * (phi_a[r - fs[ua]] + phi_a[r]);
      const double ap = mu_h2a * en[cR] + std::max(-Fp, 0.0);
      const double am = mu_h2a * en[cL] + std::max(-Fm, 0.0);
      aP += ap + am;
      val[rp[slot_of(a, +1)]] = -ap;
      val[rp[slot_of(a, -1)]] = -am;
    }
    double stress = mu > 0 ? (tau_a[cR] - tau_a[cL]) * inv_ha : 0.0;
    // tangential directions: the control-volume faces lie on the edges of the grid
    for (int d = 0; d < 3; ++d) {
      if (d == a) continue;
      const auto ud = std::size_t(d);
      const double inv_hd = inv_h[ud], mu_h2d = mu_h2[ud], half_rho_hd = half_rho_h[ud];
      const auto &fd = fsd[ud];
      const double *__restrict phi_d = phi[ud].data(), *__restrict u_d = u[ud].data();
      // the d-faces on the low side of cells L and R
      const std::size_t fR = q[0] * fd[0] + q[1] * fd[1] + q[2] * fd[2], fL = fR - fd[ua];
      double edge_stress[2] = {0, 0};
      for (int side = 0; side < 2; ++side) {
        const int sgn = side == 0 ? -1 : +1;
        const std::size_t off = side == 0 ? 0 : fd[ud];
        const double phiL = phi_d[fL + off], phiR = phi_d[fR + off];
        const int jn = q[ud] + sgn;
        if (jn >= 0 && jn < g.n[ud]) {
          const std::size_t cLn = sgn > 0 ? cL + cs[ud] : cL - cs[ud],
                            cRn = sgn > 0 ? cR + cs[ud] : cR - cs[ud];
          const double e_edge = 0.25 * (en[cL] + en[cR] + en[cLn] + en[cRn]);
          // eps mu du_d/dx_a on this edge (explicit)
          edge_stress[side] = mu * e_edge * (u_d[fR + off] - u_d[fL + off]) * inv_ha;
          const double F = sgn * half_rho_hd * (phiL + phiR);
          const double anb = mu_h2d * e_edge + std::max(-F, 0.0);
          aP += anb;
          val[rp[slot_of(d, sgn)]] = -anb;
          continue;
        }
        // a domain face: each half of the control-volume face takes its own cell's boundary
        edge_stress[side] = mu * 0.5 * (en[cL] + en[cR]) * (u_d[fR + off] - u_d[fL + off]) * inv_ha;
        const int fid = 2 * d + side;
        std::array<int, 3> L = q;
        L[ua] -= 1;
        const std::array<int, 3> *half[2] = {&L, &q};
        const double phis[2] = {phiL, phiR};
        const std::size_t cells[2] = {cL, cR};
        for (int hlf = 0; hlf < 2; ++hlf) {
          const Boundary bk = boundary(fid, *half[hlf]);
          if (bk != Boundary::no_slip && bk != Boundary::inlet) continue;  // zero stress / gradient
          // tangential velocity 0 on the face: ghost at h/2; inflow carries u = 0
          const double F = sgn * half_rho_hd * phis[hlf];
          aP += mu_h2d * en[cells[hlf]] + std::max(-F, 0.0);
        }
      }
      stress += (edge_stress[1] - edge_stress[0]) * inv_hd;
    }
    rhs -= (model_a ? e_new : 1.0) * (pc[cR] - pc[cL]) * inv_ha;
    rhs += e_new * rho * s.gravity[ua];
    rhs += 0.5 * (sa[cL] + sa[cR]);
    rhs += stress;
    val[rp[0]] = aP;
    dga[r] = a_time;
    bv[r] = rhs;
  });
}

void GasSolver::Impl::solve_momentum(int a, StepReport &rep) {
  const auto ua = std::size_t(a);
  auto &solver = mom_solver[ua];
  const Eigen::VectorXd &b = mom_rhs[ua];
  // Relative residual with a floor: a component that is nearly zero (v in a column) is
  // solved to tolerance x (its diagonal times the flow's velocity scale), not to round-off.
  // the diagonal from the stencil's known positions (SparseMatrix::diagonal() searches
  // every row), then Eigen's norm as before
  const MomentumMatrix &M = mom[ua];
  Eigen::VectorXd &dg = mom_diag[ua];
  dg.resize(M.m.rows());
  for (Eigen::Index r = 0; r < dg.size(); ++r) dg[r] = M.m.valuePtr()[M.pos[std::size_t(r) * 7]];
  const double bnorm = b.norm(), scale = std::max(bnorm, dg.norm() * velocity_scale);
  if (bnorm == 0) {
    std::fill(ustar[ua].begin(), ustar[ua].end(), 0.0);
    return;
  }
  solver.setTolerance(std::min(s.momentum_tolerance * scale / bnorm, 1.0));
  solver.compute(mom[ua].m);
  const Eigen::Map<const Eigen::VectorXd> guess(u[ua].data(), Eigen::Index(u[ua].size()));
  mom_x[ua] = solver.solveWithGuess(b, guess);
  if (solver.info() != Eigen::Success) {
    std::ostringstream o;
    o << "gas: the " << kComponent[a] << " momentum solve (BiCGSTAB, Jacobi) did not converge at gas step "
      << steps + 1 << ": " << solver.iterations() << " iterations, relative residual " << solver.error()
      << " (tolerance " << s.momentum_tolerance << ", momentum_max_iterations " << s.momentum_max_iterations
      << "); a huge exchange coefficient k or a non-finite input can cause this";
    throw SolverError(o.str());
  }
  rep.momentum_iterations += int(solver.iterations());
  rep.momentum_residual = std::max(rep.momentum_residual, solver.error() * bnorm / scale);
  std::copy(mom_x[ua].data(), mom_x[ua].data() + mom_x[ua].size(), ustar[ua].begin());
}

// The pressure preconditioner: an exact LDL^T factorization of the current matrix, kept
// (with the values it came from, for checkpoints) until solves slow down.
void GasSolver::Impl::factorize_pressure(StepReport *rep) {
  chol.factorize(pm.m);
  if (chol.info() != Eigen::Success) {
    std::ostringstream o;
    o << "gas: the pressure matrix is not positive definite at gas step " << steps + 1
      << " (its Cholesky factorization failed); min eps " << *std::min_element(eps.begin(), eps.end())
      << ": check the void fraction and exchange inputs";
    throw SolverError(o.str());
  }
  chol_values.assign(pm.m.valuePtr(), pm.m.valuePtr() + pm.m.nonZeros());
  if (rep) ++rep->factorizations;
}

// Preconditioned conjugate gradients on the pressure matrix from the guess in x, whose
// residual p_rhs - A x is r0, until the residual norm is <= threshold. Returns the
// iterations; converged false when max_iterations ran out (or a breakdown).
int GasSolver::Impl::pcg(double threshold, Eigen::VectorXd &x, const Eigen::VectorXd &r0, bool &converged) {
  const auto &A = pm.m;
  cg_r = r0;
  converged = cg_r.norm() <= threshold;
  if (converged) return 0;
  cg_z = chol.solve(cg_r);
  cg_p = cg_z;
  double rz = cg_r.dot(cg_z);
  for (int it = 1; it <= s.max_iterations; ++it) {
    cg_q.noalias() = A * cg_p;
    const double pq = cg_p.dot(cg_q);
    if (!(pq > 0)) return it;
    const double alpha = rz / pq;
    x += alpha * cg_p;
    cg_r -= alpha * cg_q;
    if (cg_r.norm() <= threshold) {
      converged = true;
      return it;
    }
    cg_z = chol.solve(cg_r);
    const double rz_new = cg_r.dot(cg_z);
    cg_p = cg_z + (rz_new / rz) * cg_p;
    rz = rz_new;
  }
  return s.max_iterations;
}

void GasSolver::Impl::project(double dt, StepReport &rep) {
  const double umax_star = pressure_face_coefficients();
  const double ddt_max = assemble_pressure(dt);
  solve_pressure(dt, umax_star, ddt_max, rep);
  correct_face_velocities();
  // a non-finite field stops the run before it is stored, naming where
  check_projected_fields(dt);
  const double umax = commit_projection(dt, rep);
  continuity_residual(dt, umax, rep);
}

double GasSolver::Impl::pressure_face_coefficients() {
  const bool model_a = s.model == 'A';
  // pressure coefficient c_f = e_m / a_P per face (0 where the flux is fixed)
  double umax_star = 0;
  for (int a = 0; a < 3; ++a)
    with_axis(a, [&](auto axis) {
      constexpr int A = decltype(axis)::value;
      const int na = g.n[A];
      const std::size_t fsa = g.face_strides(A)[A];
      const double *us = ustar[A].data(), *ef = eps_f[A].data(), *dg = diag[A].data();
      double *cf = coef[A].data();
      for_each_face<A>(g, [&](std::size_t f, const std::array<int, 3> &q, std::size_t, std::size_t) {
        umax_star = std::max(umax_star, std::abs(us[f]));
        double c = 0;
        if (q[A] > 0 && q[A] < na) {
          c = (model_a ? ef[f] : 1.0) / dg[f];
        } else {
          const int side = q[A] == 0 ? 0 : 1;
          if (boundary(2 * A + side, q) == Boundary::outlet)  // the diagonal of the face one cell in
            c = (model_a ? ef[f] : 1.0) / dg[side == 0 ? f + fsa : f - fsa];
        }
        cf[f] = c;
      });
    });
  return umax_star;
}

double GasSolver::Impl::outlet_delta(int d, int sgn, const std::array<int, 3> &c) const {
  std::array<int, 3> in = c;
  in[std::size_t(d)] -= sgn;
  const double pc = p[g.cell(c)], pin = p[g.cell(in)];
  return s.faces[std::size_t(2 * d + (sgn > 0 ? 1 : 0))].pressure - (pc + 0.5 * (pc - pin));
}

std::array<std::size_t, 3> GasSolver::Impl::low_faces(int ix, int iy, int iz, std::size_t c) const {
  const std::size_t nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
  return std::array<std::size_t, 3>{std::size_t(ix) + (nx + 1) * (std::size_t(iy) + ny * std::size_t(iz)),
                                    std::size_t(ix) + nx * (std::size_t(iy) + (ny + 1) * std::size_t(iz)), c};
}

double GasSolver::Impl::assemble_pressure(double dt) {
  PressureMatrix &M = pm;
  M.zero();
  double ddt_max = 0;
  const std::size_t nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
  // the stride from a cell's low face to its high face in each component's storage
  const std::size_t fst[3] = {1, nx, nx * ny};
  // factors instead of a division per face (as in the momentum assembly)
  const double inv_dt = 1.0 / dt;
  const std::array<double, 3> inv_h = g.inv_h();
  std::array<double, 3> inv_h2{};
  for (std::size_t d = 0; d < 3; ++d) inv_h2[d] = 1.0 / (g.h[d] * g.h[d]);
  std::size_t ci = 0;  // the cell index
  for (int iz = 0; iz < g.n[2]; ++iz)
    for (int iy = 0; iy < g.n[1]; ++iy)
      for (int ix = 0; ix < g.n[0]; ++ix, ++ci) {
        const std::array<int, 3> q{ix, iy, iz};
        const std::array<std::size_t, 3> flo = low_faces(ix, iy, iz, ci);
        const double ddt = (eps[ci] - eps_old[ci]) * inv_dt;
        ddt_max = std::max(ddt_max, std::abs(ddt));
        double rhs = -ddt, mcc = 0;
        for (int d = 0; d < 3; ++d) {
          const auto ud = std::size_t(d);
          const double inv_hd = inv_h[ud], inv_hd2 = inv_h2[ud];
          for (int sgn = -1; sgn <= 1; sgn += 2) {
            const int fqd = q[ud] + (sgn > 0 ? 1 : 0);
            const std::size_t f = sgn > 0 ? flo[ud] + fst[ud] : flo[ud];
            const double ef = eps_f[ud][f];
            rhs -= sgn * ef * ustar[ud][f] * inv_hd;
            if (fqd > 0 && fqd < g.n[ud]) {
              const double w = ef * coef[ud][f] * inv_hd2;
              mcc += w;
              M.at(ci, slot_of(d, sgn)) = -w;
            } else if (coef[ud][f] > 0) {  // an outlet face: Dirichlet at distance h/2
              const double w = 2.0 * ef * coef[ud][f] * inv_hd2;
              mcc += w;
              rhs += w * outlet_delta(d, sgn, q);
            }
          }
        }
        M.at(ci, 0) = mcc;
        p_rhs[Eigen::Index(ci)] = rhs;
      }
  return ddt_max;
}

void GasSolver::Impl::solve_pressure(double dt, double umax_star, double ddt_max, StepReport &rep) {
  const PressureMatrix &M = pm;
  const std::size_t nc = g.n_cells();
  // Relative residual with a floor: a right-hand side far below the flux scale (a steady
  // state) needs no more than that scale's accuracy.
  const double bnorm = p_rhs.norm();
  const double ref = std::sqrt(double(nc)) * (umax_star / g.h_min() + ddt_max);
  const double scale = std::max(bnorm, ref);
  const Eigen::Map<const Eigen::VectorXd> last(dp.data(), Eigen::Index(nc));
  int iterations = 0;
  double error = 0;
  bool ok = true;
  if (bnorm == 0) {
    p_x.setZero();
  } else {
    // warm start from the last increment when it is the better guess (its residual is
    // the CG's first one: one product fewer; from zero the residual is p_rhs itself)
    cg_r0 = p_rhs - M.m * last;
    const bool warm = cg_r0.norm() < bnorm;
    if (s.linear_solver == "cg") {
      if (!pressure_analysed) chol.analyzePattern(M.m);
      pressure_analysed = true;
      const bool fresh = chol_values.empty() || last_iterations > s.pressure_refactor_iterations;
      if (fresh) factorize_pressure(&rep);
      if (warm)
        p_x = last;
      else
        p_x.setZero();
      iterations = pcg(s.tolerance * scale, p_x, warm ? cg_r0 : p_rhs, ok);
      if (!ok && !fresh) {  // a stale preconditioner: refresh it and try once more
        factorize_pressure(&rep);
        if (warm)
          p_x = last;
        else
          p_x.setZero();
        iterations += pcg(s.tolerance * scale, p_x, warm ? cg_r0 : p_rhs, ok);
      }
      last_iterations = iterations;
      error = cg_r.norm() / bnorm;
    } else {
      const double tol = std::min(s.tolerance * scale / bnorm, 1.0);
      // First use: compute = analyzePattern + factorize. Eigen 3.4's IncompleteLUT sets its
      // info only when it factorizes, and BiCGSTAB::analyzePattern alone reads it
      // uninitialised (UBSan: invalid ComputationInfo). Later steps reuse the ordering.
      if (!pressure_analysed)
        bicg.compute(M.m);
      else
        bicg.factorize(M.m);
      pressure_analysed = true;
      bicg.setTolerance(tol);
      p_x = warm ? Eigen::VectorXd(bicg.solveWithGuess(p_rhs, last)) : Eigen::VectorXd(bicg.solve(p_rhs));
      ok = bicg.info() == Eigen::Success;
      iterations = int(bicg.iterations());
      error = bicg.error();
    }
  }
  const Eigen::VectorXd res = p_rhs - M.m * p_x;
  rep.iterations = iterations;
  rep.residual = res.norm() / (scale > 0 ? scale : 1.0);
  if (!ok || !(rep.residual <= s.tolerance * 10) || !p_x.allFinite())
    pressure_failure(res, iterations, error, dt, rep);
}

void GasSolver::Impl::pressure_failure(const Eigen::VectorXd &res, int iterations, double error, double dt,
                                       const StepReport &rep) const {
  Eigen::Index worst = 0;
  res.cwiseAbs().maxCoeff(&worst);
  std::ostringstream o;
  o << "gas: the pressure solve ("
    << (s.linear_solver == "cg" ? "CG, lagged Cholesky preconditioner" : "BiCGSTAB, ILUT")
    << ") did not converge at gas step " << steps + 1 << ": " << iterations
    << " iterations, relative residual " << rep.residual << " (solver's own " << error << ", tolerance "
    << s.tolerance << ", max_iterations " << s.max_iterations << "); largest residual in "
    << where(g, cell_coords(g, std::size_t(worst))) << " with eps " << eps[std::size_t(worst)] << ", eps_old "
    << eps_old[std::size_t(worst)] << ", k " << k[std::size_t(worst)] << " kg/m^3/s; min eps "
    << *std::min_element(eps.begin(), eps.end()) << ". Check the void fraction guards, dt (" << dt
    << " s) and max_iterations";
  throw SolverError(o.str());
}

void GasSolver::Impl::correct_face_velocities() {
  const std::array<double, 3> inv_h = g.inv_h();
  for (int a = 0; a < 3; ++a)
    with_axis(a, [&](auto axis) {
      constexpr int A = decltype(axis)::value;
      const int na = g.n[A];
      const double inv_ha = inv_h[A];
      const double *cf = coef[A].data(), *px = p_x.data();
      double *us = ustar[A].data();
      for_each_face<A>(g, [&](std::size_t f, const std::array<int, 3> &q, std::size_t cL, std::size_t cR) {
        if (q[A] > 0 && q[A] < na) {
          us[f] -= cf[f] * (px[cR] - px[cL]) * inv_ha;
        } else if (cf[f] > 0) {
          const int sgn = q[A] == 0 ? -1 : +1;
          std::array<int, 3> cq = q;
          if (sgn > 0) cq[A] -= 1;
          const double pc = px[sgn > 0 ? cL : cR], delta = outlet_delta(A, sgn, cq);
          us[f] -= cf[f] * (sgn > 0 ? delta - pc : pc - delta) * (2.0 * inv_ha);
        }
      });
    });
}

void GasSolver::Impl::check_projected_fields(double dt) const {
  const std::size_t nc = g.n_cells();
  for (int a = 0; a < 3; ++a) {
    const auto ua = std::size_t(a);
    const std::vector<double> &us = ustar[ua];
    for (std::size_t f = 0; f < us.size(); ++f) {
      const double v = us[f];
      if (std::isfinite(v)) continue;
      const auto d = g.face_dims(a);
      std::array<int, 3> c{int(f % std::size_t(d[0])), int((f / std::size_t(d[0])) % std::size_t(d[1])),
                           int(f / (std::size_t(d[0]) * std::size_t(d[1])))};
      if (c[ua] == g.n[ua]) c[ua] -= 1;
      std::ostringstream o;
      o << "gas: non-finite " << kComponent[a] << " velocity (" << v << ") on the " << kAxis[a]
        << "-face at the low side of " << where(g, c) << " at gas step " << steps + 1 << " (eps "
        << eps[g.cell(c)] << ", k " << k[g.cell(c)] << " kg/m^3/s, dt " << dt << " s)";
      throw NonFiniteError(o.str());
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    if (std::isfinite(p[c] + p_x[Eigen::Index(c)])) continue;
    std::ostringstream o;
    o << "gas: non-finite pressure in " << where(g, cell_coords(g, c)) << " at gas step " << steps + 1
      << " (eps " << eps[c] << ", k " << k[c] << " kg/m^3/s)";
    throw NonFiniteError(o.str());
  }
}

double GasSolver::Impl::commit_projection(double dt, StepReport &rep) {
  const std::size_t nc = g.n_cells();
  const std::array<double, 3> inv_h = g.inv_h();
  double umax = 0, cfl = 0;
  for (int a = 0; a < 3; ++a) {
    const auto ua = std::size_t(a);
    u[ua].swap(ustar[ua]);
    for (double v : u[ua]) {
      umax = std::max(umax, std::abs(v));
      cfl = std::max(cfl, std::abs(v) * dt * inv_h[ua]);
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    p[c] += p_x[Eigen::Index(c)];
    dp[c] = p_x[Eigen::Index(c)];
  }
  rep.cfl = cfl;
  return umax;
}

// The continuity residual of the committed field, relative to the flux scale umax / h.
void GasSolver::Impl::continuity_residual(double dt, double umax, StepReport &rep) {
  const std::size_t nx = std::size_t(g.n[0]), ny = std::size_t(g.n[1]);
  const std::size_t fst[3] = {1, nx, nx * ny};
  const double inv_dt = 1.0 / dt;
  const std::array<double, 3> inv_h = g.inv_h();
  double worst = 0;
  std::size_t ci = 0;
  for (int iz = 0; iz < g.n[2]; ++iz)
    for (int iy = 0; iy < g.n[1]; ++iy)
      for (int ix = 0; ix < g.n[0]; ++ix, ++ci) {
        const std::array<std::size_t, 3> flo = low_faces(ix, iy, iz, ci);
        double r = (eps[ci] - eps_old[ci]) * inv_dt;
        for (int d = 0; d < 3; ++d) {
          const auto ud = std::size_t(d);
          const std::size_t fp = flo[ud] + fst[ud], fm = flo[ud];
          r += (eps_f[ud][fp] * u[ud][fp] - eps_f[ud][fm] * u[ud][fm]) * inv_h[ud];
        }
        worst = std::max(worst, std::abs(r));
      }
  rep.max_divergence = umax > 0 ? worst * g.h_min() / umax : worst;
}

}  // namespace wetbed::gas
