// Shared parts of the particle-based diagnostics (velocity_profiles, mass_flux,
// granular_temperature, lacey_mixing, bed_height, circulation_rate, collisions):
// the sampling grid over the domain box, the solids-fraction profile and the bed height
// taken from it, CSV rows, the average_start parameter (the window itself: TimeAverage,
// time_average.hpp), and checkpoint state buffers.
//
// Conventions: z is the vertical (heights are z values, gravity along -z), x the lateral
// direction across the bed width, y the depth. A particle belongs wholly to the cell
// that holds its centre ("centre binning"): the solids fraction of a cell is
// eps_s = sum of (4/3) pi r^3 over the particles whose centre lies in it / cell volume.
// It is exact on average for cells several diameters wide and noisy for cells of one
// diameter or less.
#pragma once

#include "analysis.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

namespace wb::analysis {

inline double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// A uniform grid of n[0] x n[1] x n[2] cells over the domain box; cell c = ix + nx*(iy +
// ny*iz), the gas grid's ordering.
struct SampleGrid {
  std::array<size_t, 3> n{1, 1, 1};
  std::array<double, 3> lo{}, dx{};
  static constexpr size_t kOutside = static_cast<size_t>(-1);

  SampleGrid() = default;
  SampleGrid(const std::array<size_t, 3> &cells, const double *dom_lo, const double *dom_hi);
  size_t size() const { return n[0] * n[1] * n[2]; }
  double cell_volume() const { return dx[0] * dx[1] * dx[2]; }
  // the cell holding point p, or kOutside (a particle outside the box is not counted)
  size_t cell(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    size_t idx[3];
    for (int d = 0; d < 3; ++d) {
      const double f = (p[d] - lo[d]) / dx[d];
      if (!(f >= 0)) return kOutside;  // also NaN
      idx[d] = static_cast<size_t>(f);
      if (idx[d] >= n[d]) {
        // a centre exactly on the upper face belongs to the last cell
        if (p[d] <= lo[d] + dx[d] * static_cast<double>(n[d]))
          idx[d] = n[d] - 1;
        else
          return kOutside;
      }
    }
    return idx[0] + n[0] * (idx[1] + n[1] * idx[2]);
  }
  double centre(int d, size_t i) const { return lo[d] + (static_cast<double>(i) + 0.5) * dx[d]; }
  // the layer index iz that holds height z (clamped into the grid), kOutside if outside
  size_t layer(double z) const;
};

// Reads the 'cells' parameter ([nx, ny, nz], each >= 1).
std::array<size_t, 3> cells_param(const char *model, const wb::sdk::Params &p, const char *name = "cells");
// Reads a list of numbers (e.g. 'heights'); at least one.
std::vector<double> numbers_param(const char *model, const wb::sdk::Params &p, const char *name);

// The laterally averaged solids fraction of `layers` horizontal slabs of equal thickness
// between the domain's z bounds: phi_k = sum of particle volumes with centre in slab k
// / (slab volume = Lx Ly dz). Particles outside the box are not counted.
std::vector<double> solids_profile(const wb_state_view &v, size_t layers);

// Number of slabs for a wanted thickness dz over the domain height (at least 1).
size_t layers_for(const wb_state_view &v, double dz);

// The expanded bed height from a solids-fraction profile (slab k centred at
// z_k = lo + (k + 1/2) dz): the highest slab k with phi_k >= threshold; the height is
// where the profile crosses the threshold between z_k and z_{k+1}, linearly
// interpolated: H = z_k + dz (phi_k - threshold) / (phi_k - phi_{k+1}). The top of the
// domain when the last slab is above the threshold; 0 when no slab reaches it.
double bed_height_of(const std::vector<double> &phi, double lo, double dz, double threshold);

// One CSV row of numbers printed with %.17g; a non-finite value becomes an empty field.
std::string csv_row(std::initializer_list<double> values);
std::string csv_number(double v);

// Parameters every averaging diagnostic shares.
wb_param average_start_param();

// Checkpoint state as a byte string: a tag naming the model and format, then values.
class StateOut {
 public:
  explicit StateOut(const char *tag) { text(tag); }
  void u64(uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void vec(const std::vector<double> &v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(double));
  }
  void vec(const std::vector<uint64_t> &v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(uint64_t));
  }
  void text(const std::string &s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  std::string take() { return std::move(s_); }

 private:
  void raw(const void *p, size_t bytes) {
    if (bytes) s_.append(static_cast<const char *>(p), bytes);
  }
  std::string s_;
};

// Reads what StateOut wrote; throws wb::sdk::Failure naming the model on any mismatch.
class StateIn {
 public:
  StateIn(const std::string &data, const char *tag);
  uint64_t u64() {
    uint64_t v;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v;
    raw(&v, sizeof v);
    return v;
  }
  // a length read from the state, refused (before anything is sized by it) when the
  // bytes left cannot hold that many items of at least `bytes_each` bytes
  size_t count(size_t bytes_each, const char *what);
  // a vector whose length must be `expect` (the instance's own size, from its parameters)
  void vec(std::vector<double> &v, size_t expect, const char *what);
  void vec(std::vector<uint64_t> &v, size_t expect, const char *what);
  std::string text();
  void done() const;  // all bytes consumed

 private:
  void raw(void *p, size_t bytes);
  void check_length(uint64_t len, size_t expect, const char *what) const;
  const std::string &s_;
  std::string tag_;
  size_t pos_ = 0;
};

// VTK XML RectilinearGrid (.vtr) of cell data on a SampleGrid, raw appended Float64.
struct CellArray {
  const char *name;
  int components;
  const std::vector<double> *data;  // size() * components values, cell-major
};
std::string rectilinear_grid(const SampleGrid &g, double time, const std::vector<CellArray> &arrays);

}  // namespace wb::analysis
