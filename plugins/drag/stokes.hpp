// drag closure `stokes`: Stokes drag of an isolated sphere at the particle's slip speed
// W, no crowding or inertia correction.
#pragma once

#include "drag_common.hpp"

namespace wb::drag {

// F_d = 3 pi mu d W, so f_hat = 1/eps (1 at eps = 1).
struct Stokes {
  static constexpr const char *name = "stokes";
  static double f_hat(double eps, double) { return 1 / eps; }
};

inline constexpr const char *kStokesDoc =
    "Stokes drag of an isolated sphere, no crowding or inertia correction: F_d = 3 pi mu d "
    "W, f_hat = 1/eps.";

inline constexpr wb_model_desc kStokesModel =
    wb::sdk::particle_model<ClosureModel<Stokes>>(WB_STAGE_DRAG, Stokes::name, "1.0.0", kStokesDoc);

}  // namespace wb::drag
