// Small helpers shared by the contact laws: damping coefficients from restitution,
// tangent-plane projection of history vectors, and the loop drivers that hoist the
// per-batch options (energy output, wall batch) out of the per-pair loop.
#pragma once

#include <wetbed/plugin_abi.h>

#include <cmath>
#include <numbers>

namespace wb::contact {

// Damping ratio of a linear spring-dashpot with restitution e (no tensile clip):
// zeta = -ln e / sqrt(pi^2 + ln^2 e); e = 1 gives 0.
inline double damping_ratio_from_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// Tsuji/LIGGGHTS beta = ln e / sqrt(ln^2 e + pi^2) (<= 0).
inline double tsuji_beta(double e) { return -damping_ratio_from_restitution(e); }

// Rotates a history vector v into the plane normal to n (|n| = 1), keeping its
// magnitude: the pair has turned since the vector was stored, and a spring that merely
// changed frame must not lose or gain stored force. A vector exactly along n has no
// defined tangential direction and is dropped.
inline void rotate_into_plane(double &vx, double &vy, double &vz, double nx, double ny, double nz) {
  const double old2 = vx * vx + vy * vy + vz * vz;
  const double d = vx * nx + vy * ny + vz * nz;
  vx -= d * nx;
  vy -= d * ny;
  vz -= d * nz;
  const double new2 = vx * vx + vy * vy + vz * vz;
  const double s = new2 > 0.0 ? std::sqrt(old2 / new2) : 0.0;
  vx *= s;
  vy *= s;
  vz *= s;
}

// Calls body.template operator()<WithEnergy>() with the energy output hoisted out of the
// pair loop, so the loop itself carries no `if (b.e_elastic)`.
template <class Body>
inline void with_energy(const wb_pair_batch &b, Body &&body) {
  if (b.e_elastic)
    body.template operator()<true>();
  else
    body.template operator()<false>();
}

// Friction coefficient of one pair, chosen once per batch: particle pairs use `mu`, wall
// batches the per-wall override `wall_friction[j]` when it is finite, else `mu_wall`.
struct ParticleFriction {
  double mu;
  double operator()(size_t) const { return mu; }
};
struct WallFriction {
  const double *__restrict override_mu;  // indexed by wall
  const uint32_t *__restrict j;
  double mu_wall;
  double operator()(size_t p) const {
    const double m = override_mu[j[p]];
    return std::isfinite(m) ? m : mu_wall;
  }
};

// Dispatches body(friction) with the friction source of this batch.
template <class Body>
inline void with_friction(const wb_pair_batch &b, double mu, double mu_wall, Body &&body) {
  if (!b.is_wall)
    body(ParticleFriction{mu});
  else if (b.wall_friction)
    body(WallFriction{b.wall_friction, b.j, mu_wall});
  else
    body(ParticleFriction{mu_wall});
}

}  // namespace wb::contact
