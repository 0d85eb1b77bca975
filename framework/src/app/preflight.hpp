// `wetbed check`'s start-up checks: every one `wetbed run` makes before its first step.
#pragma once

#include <wetbed/kernel/scene.hpp>

#include <cstddef>
#include <vector>

namespace wetbed {

// Builds the scene's simulation as `run` does, without an output folder, and drops it:
// the particles inserted (a packing that does not fit), the first neighbour list, the
// gas grid and its faces (the outlet rule), the start-up time-step check (each model's
// step limit, the gas CFL) and the first force evaluation (finite). Throws what `run`
// would throw at start-up (InputError for the scene's problems). Returns the number of
// particles each set inserted (a lattice's count is known only once it is filled).
std::vector<std::size_t> preflight(const Scene &scene);

}  // namespace wetbed
