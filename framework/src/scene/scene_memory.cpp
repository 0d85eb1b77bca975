// The memory a scene needs, estimated before anything is allocated (scene_check.hpp):
// particles, their neighbour lists and the gas grid. A scene whose estimate exceeds what
// the machine has available is refused with the estimate, by `check` and `run` alike,
// instead of failing later with "std::bad_alloc" or being killed by the kernel.
#include "scene/scene_check.hpp"

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/scene.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace wetbed::detail {

namespace {

// Lower bounds of what one particle and one gas cell cost, so that a refused scene
// surely does not fit: a particle's columns (about 30 doubles), its share of both pair
// lists (about 10 candidate pairs with their history, reduced mass and radius) and the
// coupling's per-particle arrays; a cell's fields, the pressure matrix (7 entries a row)
// with its preconditioner, and the solver's work vectors.
constexpr double kBytesPerParticle = 1024;
constexpr double kBytesPerCell = 512;

// Lattice sites in a region, as insertion.cpp walks them (scene_resolve.cpp's rule).
double lattice_sites(const ParticleSet &p, double d) {
  const double sp = p.spacing > 0 ? p.spacing : d * 1.0001;
  double n = 1;
  for (int k = 0; k < 3; ++k) {
    const double room = p.region.hi[k] - p.region.lo[k] - d - 2 * p.jitter;
    n *= room < 0 ? 0 : std::floor(room / sp + 1e-9) + 1;
  }
  return n;
}

std::string gib(double bytes) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return b;
}

}  // namespace

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  double value = 0;
  while (in >> key >> value) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return value * 1024.0;  // the file counts in kB
  }
  return -1;
}

double particles_upper_count(const Scene &s) {
  double n = 0;
  for (const ParticleSet &p : s.particles) {
    double d = 0;
    for (const Material &m : s.materials)
      if (m.name == p.material) d = m.diameter;
    switch (p.insert) {
      case ParticleSet::Insert::List:
        n += static_cast<double>(p.positions.size());
        break;
      case ParticleSet::Insert::Lattice:
        n += p.count > 0 || !(d > 0) ? static_cast<double>(p.count) : lattice_sites(p, d);
        break;
      case ParticleSet::Insert::RandomPack:
        n += static_cast<double>(p.count);
        break;
    }
  }
  return n;
}

void check_memory(const Scene &s, std::vector<Issue> &issues, double available) {
  if (!(available > 0)) return;  // unknown (no /proc/meminfo): nothing to compare with
  const double particles = particles_upper_count(s);
  double cells = 0;
  if (s.fluid) cells = 1.0 * s.fluid->gas.cells[0] * s.fluid->gas.cells[1] * s.fluid->gas.cells[2];
  const double need_p = particles * kBytesPerParticle, need_c = cells * kBytesPerCell;
  if (need_p + need_c <= available) return;
  char counts[160];
  std::snprintf(counts, sizeof counts, "%.4g particles (at least %s)", particles, gib(need_p).c_str());
  std::string what = counts;
  if (cells > 0) {
    std::snprintf(counts, sizeof counts, " and %.4g gas cells (at least %s)", cells, gib(need_c).c_str());
    what += counts;
  }
  const std::string path = need_p >= need_c ? "particles" : "fluid.cells";
  issues.push_back({path, "",
                    "the scene needs at least " + gib(need_p + need_c) + " of memory for " + what +
                        ", more than the " + gib(available) +
                        " this machine has available (MemAvailable in /proc/meminfo): lower the "
                        "particle count or the grid's cells"});
}

}  // namespace wetbed::detail
