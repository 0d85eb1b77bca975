// Fuzz target: the checkpoint reader and everything that applies a checkpoint's contents,
// as `wetbed run --resume` does: decode, the meta section, the scene resolved again, a
// simulation built from it, load_state, and a few steps. Input: a checkpoint file's bytes;
// the CRC is set right before decoding (a file edited on purpose carries a valid one, and
// a mutation must get past it to reach the contents). Everything may be refused — as a
// CheckpointError, an InputError, a run that turns non-finite, a model or the gas solver
// reporting an error (the documented outcomes of a bad checkpoint, exits 2 to 4) — and nothing else may
// happen: no other exception, no crash, no allocation beyond what the file's own sizes justify, no undefined
// behaviour.
#include <wetbed/kernel/checkpoint.hpp>
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>
#include <wetbed/kernel/simulation.hpp>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {
// "WBCKEND\n" after the u64 CRC closes the file (checkpoint.hpp)
constexpr std::size_t kTrailer = 8 + 8;

void fix_crc(std::string &bytes) {
  if (bytes.size() < kTrailer) return;
  const std::size_t body = bytes.size() - kTrailer;
  const std::uint64_t crc = wetbed::ckpt::crc64(bytes.data(), body);
  std::memcpy(bytes.data() + body, &crc, sizeof crc);
}
// WBT_FUZZ_VERBOSE=1: one line per input, how it ended (to see what the fuzz reaches)
void outcome(const char *kind, const char *what) {
  static const bool verbose = std::getenv("WBT_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "%s: %.200s\n", kind, what);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size) {
  static const bool quiet = [] {
    spdlog::set_level(spdlog::level::off);
    return true;
  }();
  (void)quiet;
  std::string bytes(reinterpret_cast<const char *>(data), size);
  fix_crc(bytes);
  try {
    const wetbed::ckpt::Sections s = wetbed::ckpt::decode(bytes);
    wetbed::PluginRegistry reg;
    const wetbed::Scene scene = wetbed::ckpt::resume_scene(s, reg, false);
    const auto meta = nlohmann::json::parse(s.at("meta"));
    wetbed::RunOptions opt;
    // the checkpoint's thread count (validated), at most two: the fuzz stays cheap, and
    // both the saved and the re-balanced thread ranges are taken
    opt.threads = static_cast<int>(std::min<std::int64_t>(meta.at("threads").get<std::int64_t>(), 2));
    wetbed::Simulation sim(scene, nullptr, opt);
    sim.load_state(s);
    for (int k = 0; k < 3 && sim.steps() < static_cast<std::uint64_t>(scene.end / scene.dt); ++k) sim.step();
    outcome("resumed", "");
  } catch (const wetbed::ckpt::CheckpointError &e) {
    outcome("checkpoint", e.what());
  } catch (const wetbed::InputError &e) {
    outcome("input", e.what());
  } catch (const wetbed::NonFiniteError &e) {
    outcome("non-finite", e.what());
  } catch (const wetbed::PluginError &e) {  // a model refusing what it was handed
    outcome("plugin", e.what());
  } catch (const wetbed::SolverError &e) {  // a finite gas state the solver cannot solve
    outcome("solver", e.what());
  }
  return 0;
}
