// `wetbed check` runs the start-up of `wetbed run` (preflight.hpp): a scene that check
// passes is one that run starts.
#include "app/preflight.hpp"

#include <wetbed/kernel/simulation.hpp>

namespace wetbed {

void preflight(const Scene &scene) {
  RunOptions opt;
  opt.threads = 1;  // the checks do not depend on the thread count
  opt.progress = false;
  const Simulation sim(scene, nullptr, opt);
  (void)sim;
}

}  // namespace wetbed
