// Shared by the gas-dependent diagnostics (pressure_drop, spout, grid_vtk, forces): the
// cell-centred gas fields of the state view (plugin_abi.h, "2.0: gas phase") as a grid.
//
// Conventions: cell c = ix + nx*(iy + ny*iz) spans gas_lo + (ix,iy,iz)*gas_dx; z is the
// vertical, x the lateral direction across the bed width, y the depth. Pressure is
// relative to the outlet (Pa).
#pragma once

#include "analysis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace wb::analysis {

struct GasGrid {
  std::array<size_t, 3> n{};
  std::array<double, 3> lo{}, dx{};
  size_t size() const { return n[0] * n[1] * n[2]; }
  size_t index(size_t ix, size_t iy, size_t iz) const { return ix + n[0] * (iy + n[1] * iz); }
  double centre(int d, size_t i) const {
    return lo[static_cast<size_t>(d)] + (static_cast<double>(i) + 0.5) * dx[static_cast<size_t>(d)];
  }
  // the cell index along axis d holding coordinate p, clamped into the grid
  size_t clamp_index(int d, double p) const {
    const size_t k = static_cast<size_t>(d);
    const double f = std::floor((p - lo[k]) / dx[k]);
    if (!(f > 0)) return 0;
    return std::min(static_cast<size_t>(f), n[k] - 1);
  }
  // the cell holding (x, y, z), or size() when outside the grid
  size_t cell(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    size_t i[3];
    for (size_t d = 0; d < 3; ++d) {
      const double f = (p[d] - lo[d]) / dx[d];
      if (!(f >= 0) || f > static_cast<double>(n[d])) return size();
      i[d] = std::min(static_cast<size_t>(f), n[d] - 1);
    }
    return index(i[0], i[1], i[2]);
  }
  double top() const { return lo[2] + static_cast<double>(n[2]) * dx[2]; }
};

// The gas grid of the view; throws naming the model when the scene has no gas phase or
// the view lacks the fields.
inline GasGrid need_gas(const char *model, const wb_state_view &v) {
  if (!v.has_gas)
    throw wb::sdk::Failure(std::string(model) +
                           " needs the gas phase: the scene has no 'fluid' section (or the "
                           "kernel does not provide the gas fields to analysis models)");
  GasGrid g;
  for (size_t d = 0; d < 3; ++d) {
    g.n[d] = v.gas_cells[d];
    g.lo[d] = v.gas_lo[d];
    g.dx[d] = v.gas_dx[d];
    if (g.n[d] == 0 || !(g.dx[d] > 0))
      throw wb::sdk::Failure(std::string(model) + ": the gas grid is empty along axis " + std::to_string(d));
  }
  const size_t nc = g.size();
  need(model, "gas_eps", v.gas_eps, nc), need(model, "gas_p", v.gas_p, nc);
  need(model, "gas_ux", v.gas_ux, nc), need(model, "gas_uy", v.gas_uy, nc);
  need(model, "gas_uz", v.gas_uz, nc);
  return g;
}

// Mean of a cell field over the cells of layer iz (all ix, iy: equal cell areas).
inline double layer_mean(const GasGrid &g, const double *field, size_t iz) {
  double s = 0;
  for (size_t iy = 0; iy < g.n[1]; ++iy)
    for (size_t ix = 0; ix < g.n[0]; ++ix) s += field[g.index(ix, iy, iz)];
  return s / static_cast<double>(g.n[0] * g.n[1]);
}

// The layer-mean of a field at height z: linear between the layers' cell centres,
// the nearest layer's value below the first and above the last centre.
inline double layer_mean_at(const GasGrid &g, const double *field, double z) {
  const double f = (z - g.lo[2]) / g.dx[2] - 0.5;  // in units of layers from centre 0
  if (!(f > 0)) return layer_mean(g, field, 0);
  const size_t k = static_cast<size_t>(f);
  if (k + 1 >= g.n[2]) return layer_mean(g, field, g.n[2] - 1);
  const double w = f - static_cast<double>(k);
  return (1 - w) * layer_mean(g, field, k) + w * layer_mean(g, field, k + 1);
}

}  // namespace wb::analysis
