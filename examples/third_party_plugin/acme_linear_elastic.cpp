// acme_linear_elastic — a normal contact law written outside wetbed's source tree, as a
// third party would: only the installed headers <wetbed/plugin_sdk.hpp> and
// <wetbed/plugin_abi.h> are used.
//
// Law (linear spring without dashpot, Cundall & Strack 1979, Géotechnique 29:47):
//     fn = k * delta   for overlap delta = -gap > 0,     fn = 0 otherwise,
// repulsive (fn > 0 pushes i and j apart). The stored elastic energy is k delta^2 / 2,
// so a collision is perfectly elastic: restitution coefficient 1.
//
// Time scale: a head-on collision of two bodies with reduced mass m under this spring
// is half a period of the oscillator, t_c = pi * sqrt(m / k). The host passes the
// smallest particle mass m_min; two such particles have m = m_min / 2, the shortest
// collision among particle pairs (a particle–wall contact, m = m_min, lasts sqrt(2)
// longer). The law asks for at least 20 time steps per collision.
#include <wetbed/plugin_sdk.hpp>

#include <cmath>
#include <numbers>

namespace {

class AcmeLinearElastic {
 public:
  AcmeLinearElastic(const wb::sdk::Params &p, const wb_host *) : k_(p.number("k")) {}

  void compute(const wb_pair_batch &b) const {
    for (size_t q = 0; q < b.n; ++q) {
      const double delta = -b.gap[q];
      if (delta <= 0.0) continue;  // separated or just touching: no force
      b.fn[q] += k_ * delta;
      if (b.e_elastic) b.e_elastic[q] += 0.5 * k_ * delta * delta;
    }
  }

  double time_scale(double m_min, double /*r_min*/, double *steps_wanted) const {
    if (steps_wanted) *steps_wanted = 20.0;
    const double m = 0.5 * m_min;  // reduced mass of two of the lightest particles
    return std::numbers::pi * std::sqrt(m / k_);
  }

 private:
  double k_;  // N/m
};

const char kDoc[] =
    "Linear elastic spring, no damping (Cundall & Strack 1979): fn = k*delta for overlap "
    "delta > 0, else 0; elastic energy k*delta^2/2; restitution 1. Collision time "
    "pi*sqrt(m/k) with m the reduced mass (m_min/2), 20 steps wanted per collision.";

const wb_param kParams[] = {
    wb::sdk::number("k", "N/m", 0.0, HUGE_VAL, nullptr, "normal spring stiffness; the force per unit overlap",
                    true),
};

const wb_model_desc kModels[] = {
    wb::sdk::pair_model<AcmeLinearElastic>(WB_STAGE_CONTACT_NORMAL, "acme_linear_elastic", "1.0.0", kDoc,
                                           kParams),
};

}  // namespace

WB_DEFINE_PLUGIN("acme_contact", kModels)
