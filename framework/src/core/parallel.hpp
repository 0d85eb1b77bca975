// When a kernel loop runs on the OpenMP team: below these sizes waking the team costs more
// than it saves, so the loop stays on one thread. One place for every layer (the pair
// pass, the integrator, the coupling kernel, the void fraction).
#pragma once

#include <cstddef>

namespace wetbed {

inline constexpr std::size_t kParallelMinPairs = 2048;
inline constexpr std::size_t kParallelMinParticles = 8192;

}  // namespace wetbed
