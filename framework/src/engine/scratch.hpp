// The pair pass's per-range scratch (batch columns, force buffers, view copies, timings)
// and the bridge events it records: shared by the pair pass, the force evaluation, the
// bridge bookkeeping and the state view, all Simulation members.
#pragma once

#include <wetbed/kernel/simulation.hpp>
#include <wetbed/kernel/timing.hpp>

#include "engine/shadow.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <vector>

namespace wetbed {

namespace engine {
constexpr std::size_t kBatch = 1024;  // pairs per plugin call
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace engine

// A bridge that forms or ruptures in a pair pass: recorded per range while the threads
// run, applied after the pass in range order (deterministic, no two threads move liquid).
struct BridgeEvent {
  std::uint32_t slot, a, b;  // pair slot in the list, particle, partner (or wall)
  double volume;             // rupture: the bridge's liquid
};

// Per-range batch buffers, force accumulators and stage timings (one range per thread).
struct Simulation::ThreadScratch {
  std::vector<std::uint32_t> i, j, slot;
  std::vector<double> gap, nx, ny, nz, vn, vtx, vty, vtz, wrx, wry, wrz, rad_i, rad_j, r_eff, m_eff, hist, fn,
      ftx, fty, ftz, tqx, tqy, tqz, e_el;
  // liquid bridges (wet pass only): bridge volume, rupture distance, films, and the
  // cohesion stage's part of fn/ft on sampling steps
  std::vector<double> bv, brd, li, lj, fn0, ftx0, fty0, ftz0;
  std::vector<BridgeEvent> forms, rupts;
  // this range's force and torque accumulators (unused with a single range, which
  // writes the particles directly); summed into the particles by the owner threads
  std::vector<double> fx, fy, fz, tx, ty, tz;
  std::size_t touched_lo = 0, touched_hi = 0;  // window of particle indices written
  std::vector<double> stage_seconds;
  std::vector<std::uint64_t> stage_items, stage_calls;
  double kernel_seconds = 0;
  std::uint64_t kernel_items = 0;
  double elastic = 0;
  // active pairs for analysis views (sampling steps only)
  std::vector<std::uint32_t> vi, vj;
  std::vector<std::uint8_t> vw;
  std::vector<double> vgap, vfn;
  std::vector<std::uint32_t> vslot;                                                // wet
  std::vector<double> vfnc, vnx, vny, vnz, vftx, vfty, vftz, vftcx, vftcy, vftcz;  // split
  shadow::PairColumns shadow;  // bridged pairs' inputs, shadow sample steps only
  std::exception_ptr error;    // exceptions must not leave an OpenMP region

  void reserve(std::size_t hist_stride, std::size_t nstages) {
    using engine::kBatch;
    for (auto *v : {&i, &j, &slot}) v->resize(kBatch);
    for (auto *v : {&gap,   &nx,    &ny,    &nz, &vn,  &vtx, &vty, &vtz, &wrx, &wry, &wrz, &rad_i,
                    &rad_j, &r_eff, &m_eff, &fn, &ftx, &fty, &ftz, &tqx, &tqy, &tqz, &e_el})
      v->resize(kBatch);
    for (auto *v : {&bv, &brd, &li, &lj, &fn0, &ftx0, &fty0, &ftz0}) v->resize(kBatch);
    hist.resize(kBatch * std::max<std::size_t>(hist_stride, 1));
    stage_seconds.assign(nstages, 0);
    stage_items.assign(nstages, 0);
    stage_calls.assign(nstages, 0);
  }
};

}  // namespace wetbed
