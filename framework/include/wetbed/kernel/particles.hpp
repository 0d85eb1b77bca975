// Particle store: structure of arrays, one column per quantity.
//
// Columns that only some physics needs (liquid content, interpolated gas velocity) are
// added by the issue that brings that physics and exist only when a loaded stage
// declares them; the dry DEM columns below are always present.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace wetbed {

struct ParticleStore {
  // state
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> wx, wy, wz;
  // forces and torques of the last evaluation
  std::vector<double> fx, fy, fz;
  std::vector<double> tx, ty, tz;
  // properties
  std::vector<double> radius, mass, inv_mass, inertia, inv_inertia;
  std::vector<std::uint64_t> id;  // stable identity (insertion order); survives re-sorting
  std::vector<std::int32_t> set;  // particle set index in the scene
  // free liquid film (m^3): a column only with a cohesion stage (enable_liquid)
  std::vector<double> liquid;
  bool has_liquid = false;

  void enable_liquid() {
    has_liquid = true;
    liquid.resize(size(), 0.0);
  }

  std::size_t size() const { return x.size(); }
  // Every double column by name, for checkpoints: a column added above belongs here too
  // (a checkpoint then carries it, and resuming checks that it is there).
  std::vector<std::pair<const char *, std::vector<double> *>> double_columns() {
    std::vector<std::pair<const char *, std::vector<double> *>> c = {{"x", &x},
                                                                     {"y", &y},
                                                                     {"z", &z},
                                                                     {"vx", &vx},
                                                                     {"vy", &vy},
                                                                     {"vz", &vz},
                                                                     {"wx", &wx},
                                                                     {"wy", &wy},
                                                                     {"wz", &wz},
                                                                     {"fx", &fx},
                                                                     {"fy", &fy},
                                                                     {"fz", &fz},
                                                                     {"tx", &tx},
                                                                     {"ty", &ty},
                                                                     {"tz", &tz},
                                                                     {"radius", &radius},
                                                                     {"mass", &mass},
                                                                     {"inv_mass", &inv_mass},
                                                                     {"inertia", &inertia},
                                                                     {"inv_inertia", &inv_inertia}};
    if (has_liquid) c.push_back({"liquid", &liquid});
    return c;
  }
  void resize(std::size_t n);
  // Appends a particle at rest with the given geometry and density.
  void add(double px, double py, double pz, double r, double density, std::uint64_t pid, std::int32_t pset);

  // Reorders so that new index k holds old index order[k]; indices not listed are
  // dropped (removal through outlets). order must not repeat an index.
  void reorder(const std::vector<std::uint32_t> &order);
};

}  // namespace wetbed
