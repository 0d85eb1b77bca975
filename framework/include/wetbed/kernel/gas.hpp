// The gas phase: volume-averaged incompressible gas (Anderson & Jackson 1967; Tang et al.
// 2017 Eq. 1-3) on a staggered (MAC) Cartesian grid, finite volumes, advanced by a
// pressure-correction (projection) scheme whose pressure equation is solved with an Eigen
// sparse solver. Viscous and convective terms are treated implicitly / semi-implicitly so
// that a 40-45 m/s spout does not dictate the gas time step.
//
//   d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div(eps tau) + f_exchange + eps rho g
//   d(eps)/dt + div(eps u) = 0
//
// f_exchange is the force per unit volume the particles exert on the gas (drag, and in
// model B the pressure part too). The coupling (void fraction, interpolation, drag) lives in
// coupling.hpp; this class only solves the gas given eps and the exchange terms.
//
// Storage: cell-centred scalars at index c = ix + nx*(iy + ny*iz); face velocities u on
// (nx+1)*ny*nz x-faces, v on nx*(ny+1)*nz y-faces, w on nx*ny*(nz+1) z-faces, each indexed
// with its own dimensions in the same x-fastest order.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace wetbed::gas {

enum class FaceKind {
  no_slip,          // wall, u = 0
  free_slip,        // wall, normal velocity 0, zero tangential stress
  pressure_outlet,  // p = pressure, zero normal gradient of velocity
  velocity_inlet    // prescribed normal velocity into the domain
};

// A section of a face with its own inlet velocity. lo/hi are the bounds along the face's
// two tangential axes in x,y,z order with the face axis left out (for a z face: x then y).
// A patch that leaves the second axis unbounded spans the whole face in it.
struct InletPatch {
  std::array<double, 2> lo{-1e300, -1e300}, hi{1e300, 1e300};
  double velocity = 0;  // m/s, into the domain (>= 0)
  // The solver reads velocity as the superficial velocity (volume flow per face area, as a
  // distributor delivers it): the gas velocity on a cell face is velocity / eps of the
  // adjacent cell, so the volume flow in is exact whatever the bed does, and a cell face
  // partly covered by patches gets their area-weighted flow.
  // A schedule: piecewise-linear in time through the points (t, v), times strictly
  // increasing, constant before the first and after the last point; empty: the constant
  // `velocity`. With a schedule, `velocity` holds the schedule's maximum, so every
  // start-up check (CFL, coupling interval, mass balance) sees the fastest gas it brings.
  // The value is a pure function of time (nothing to checkpoint).
  std::vector<std::array<double, 2>> ramp{};  // {} keeps 3-value aggregate inits warning-free
  double velocity_at(double t) const;
};

struct FaceBC {
  FaceKind kind = FaceKind::no_slip;  // for an inlet: what covers the parts no patch covers
  std::vector<InletPatch> patches;    // non-empty only for kind == velocity_inlet
  FaceKind rest = FaceKind::no_slip;  // inlet faces: the part outside every patch
  double pressure = 0;                // pressure_outlet: Pa (relative)
  // p() is the full (incl. hydrostatic) pressure; it equals `pressure` on the outlet face
  // (extrapolated linearly from the two cells next to it). Outlets need >= 2 cells along
  // their axis; at least one face must be an outlet.
};

enum class FaceId { x_min = 0, x_max, y_min, y_max, z_min, z_max };

struct GasSettings {
  std::array<int, 3> cells{1, 1, 1};
  std::array<double, 3> lo{0, 0, 0}, hi{1, 1, 1};
  double density = 1.2;       // kg/m^3
  double viscosity = 1.8e-5;  // Pa s
  std::array<double, 3> gravity{0, 0, -9.81};
  std::array<FaceBC, 6> faces{};  // indexed by FaceId
  // Anderson-Jackson model A (pressure gradient shared: -eps grad p on the gas, -V_p grad p
  // on each particle) or B (the whole pressure gradient on the gas).
  char model = 'A';
  std::string linear_solver = "cg";  // "cg" (preconditioned CG) or "bicgstab"
  double tolerance = 1e-8;           // relative residual of the pressure equation
  int max_iterations = 500;
  bool convection = true;  // false: Stokes flow (tests)
  // Additions (gas engineer): the implicit momentum predictor's linear solves (BiCGSTAB,
  // one per velocity component) and the JSON path prefix used in InputError issues (the
  // scene object these settings came from).
  double momentum_tolerance = 1e-8;  // relative residual of each momentum solve
  int momentum_max_iterations = 500;
  // "cg": its preconditioner (a Cholesky factorization of the pressure matrix) is
  // recomputed when the previous solve needed more iterations than this. 3, not 6: on the
  // Tang single spout (15 x 2 x 60 cells) a factorization costs about 12 preconditioner
  // solves, and a factor refreshed after 3 iterations saves more solves than it costs
  // (pressure solve 248 -> 186 us per gas step; docs/results/speed_single_spout.md).
  int pressure_refactor_iterations = 3;
  std::string scene_path = "fluid";
};

// The fastest inlet speed of the settings over all time (schedules at their maximum):
// the figure the start-up checks (gas CFL, coupling interval, DEM time step) use.
double max_inlet_speed(const GasSettings &s);

// What one advance did, for the timing table and summary.json.
struct StepReport {
  int iterations = 0;   // pressure solver iterations
  double residual = 0;  // final relative residual
  double max_divergence =
      0;           // max |d(eps)/dt + div(eps u)| * cell volume / (face area * |u|max), dimensionless
  double cfl = 0;  // max |u| dt / dx over the faces
  // Additions: the momentum predictor (sum of the three components' iterations, the
  // largest of their final relative residuals).
  int momentum_iterations = 0;
  double momentum_residual = 0;
  int factorizations = 0;  // pressure preconditioner factorizations this step ("cg": 0 or 1, rarely 2)
};

class GasSolver {
 public:
  explicit GasSolver(const GasSettings &s);  // throws InputError for an invalid setting
  ~GasSolver();
  GasSolver(const GasSolver &) = delete;
  GasSolver &operator=(const GasSolver &) = delete;

  const GasSettings &settings() const;
  std::array<int, 3> cells() const;
  std::array<double, 3> cell_size() const;
  std::size_t n_cells() const;

  // Gas fraction per cell for the next advance (size n_cells, each in (0, 1]). The first
  // call also sets the "previous" field; later calls shift current -> previous, so that
  // d(eps)/dt in the continuity equation is (eps_new - eps_old) / dt_gas.
  void set_void_fraction(std::span<const double> eps);
  // Momentum exchange with the particles for the next advance, cell-centred, per unit
  // volume: force on the gas = s - k * u (k >= 0 in kg m^-3 s^-1, s in N/m^3). Explicit
  // coupling passes k = 0 and s = -(sum of drag on the cell's particles)/V_cell;
  // semi-implicit passes k = sum K_p / V_cell and s = sum K_p v_p / V_cell.
  void set_exchange(std::span<const double> k, std::span<const double> sx, std::span<const double> sy,
                    std::span<const double> sz);
  // One gas step of length dt. Throws NonFiniteError naming the cell if the result is
  // not finite, SolverError (errors.hpp) if the pressure solve does not converge.
  StepReport advance(double dt);
  // Evaluates the scheduled inlets (InletPatch::ramp) at time t, for the next advance
  // (callers pass the time that advance ends at: the implicit step's boundary values).
  // Without schedules it does nothing; with them the inflow is a function of t alone.
  void set_inlet_time(double t);

  // Results (cell-centred, size n_cells): velocities averaged from the faces, pressure
  // relative to the outlet, and the pressure gradient at the centres (central
  // differences inside, one-sided at the boundaries).
  std::span<const double> ux() const;
  std::span<const double> uy() const;
  std::span<const double> uz() const;
  std::span<const double> p() const;
  std::span<const double> dpdx() const;
  std::span<const double> dpdy() const;
  std::span<const double> dpdz() const;
  std::span<const double> eps() const;
  // Staggered face velocities (see the storage note above).
  std::span<const double> u_face() const;
  std::span<const double> v_face() const;
  std::span<const double> w_face() const;
  // Sets a uniform initial velocity field (faces), respecting the boundary conditions.
  void initialise(double ux, double uy, double uz);

  // Checkpoints: the complete state as bytes, and back.
  std::string save_state() const;
  void load_state(const std::string &bytes);

 private:
  struct Impl;
  Impl *impl_;
};

}  // namespace wetbed::gas
