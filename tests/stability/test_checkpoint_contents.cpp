// A checkpoint's CRC catches accidents only: a file edited on purpose (or by a broken
// tool) carries a valid one. Every count, index and range in it is checked against the
// file's own sizes and the scene before it is used, and a resume that finds one wrong is
// refused with exit 4 naming the field: no crash, no huge allocation, no run that
// silently skips its contact forces.
#include "run_helpers.hpp"

#include <wetbed/kernel/checkpoint.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace ckpt = wetbed::ckpt;
using nlohmann::json;

namespace {

// A run of the dry corpus scene killed during its second checkpoint write: one
// checkpoint (step 800) to resume from. Copied fresh for each test.
fs::path interrupted_run(const std::string &tag) {
  static const fs::path base = [] {
    const fs::path d = wbtest::fresh_dir("ckpt_contents_base");
    const auto r = wbtest::run_wetbed(
        {"run", std::string(WETBED_SOURCE_DIR) + "/tests/data/fuzz_checkpoint/scenes/dry.json", "--out",
         d.string(), "--quiet", "--threads", "1"},
        "WETBED_FAULT_CHECKPOINT_KILL=2");
    if (r.exit_code != 137)
      throw std::runtime_error("the interrupted run did not stop at the kill:\n" + r.output);
    return d;
  }();
  const fs::path d = wbtest::fresh_dir("ckpt_contents_" + tag);
  fs::copy(base, d, fs::copy_options::recursive);
  return d;
}

fs::path newest(const fs::path &run) {
  fs::path best;
  for (const auto &e : fs::directory_iterator(run / "checkpoints"))
    if (e.path().extension() == ".wbck" && e.path() > best) best = e.path();
  return best;
}

// Decodes the newest checkpoint, lets `edit` change its sections, and writes it back
// with a valid CRC (encode computes it).
void edit_checkpoint(const fs::path &run, const std::function<void(ckpt::Sections &)> &edit) {
  const fs::path file = newest(run);
  ASSERT_FALSE(file.empty());
  ckpt::Sections s = ckpt::decode(wbtest::read_text(file));
  edit(s);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << ckpt::encode(s);
}

std::string &section(ckpt::Sections &s, const std::string &name) {
  for (auto &[n, b] : s.items)
    if (n == name) return b;
  throw std::runtime_error("no section " + name);
}

template <class T>
void put(std::string &bytes, std::size_t at, T v) {
  ASSERT_LE(at + sizeof v, bytes.size());
  std::memcpy(bytes.data() + at, &v, sizeof v);
}
template <class T>
T get(const std::string &bytes, std::size_t at) {
  T v{};
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

// Offsets in section "particles": u64 n, u32 columns, per column (u64 name length, name,
// u64 count, doubles), then the id and set vectors.
struct ParticleLayout {
  std::uint64_t n = 0;
  std::size_t id = 0, set = 0;  // offsets of the id and set vectors' first value
};
ParticleLayout particle_layout(const std::string &b) {
  ParticleLayout l;
  l.n = get<std::uint64_t>(b, 0);
  const auto cols = get<std::uint32_t>(b, 8);
  std::size_t at = 12;
  for (std::uint32_t c = 0; c < cols; ++c) {
    at += 8 + get<std::uint64_t>(b, at);
    at += 8 + 8 * get<std::uint64_t>(b, at);
  }
  l.id = at + 8;
  at += 8 + 8 * get<std::uint64_t>(b, at);
  l.set = at + 8;
  return l;
}

void expect_refused(const fs::path &run, const std::vector<std::string> &words) {
  const auto r = wbtest::run_wetbed({"run", "--resume", run.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(r.output.find("checkpoint") != std::string::npos) << r.output;
  for (const auto &w : words)
    EXPECT_TRUE(r.output.find(w) != std::string::npos) << "missing '" << w << "':\n" << r.output;
  EXPECT_FALSE(fs::exists(run / "summary.json"));
}

}  // namespace

TEST(CheckpointContents, AnUneditedCheckpointResumes) {
  const fs::path run = interrupted_run("unedited");
  edit_checkpoint(run, [](ckpt::Sections &) {});
  const auto r = wbtest::run_wetbed({"run", "--resume", run.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// meta "threads": 100000 would start 100000 threads and their buffers (> 6 GB)
TEST(CheckpointContents, AThreadCountOf100000IsRefused) {
  const fs::path run = interrupted_run("threads");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    json meta = json::parse(section(s, "meta"));
    meta["threads"] = 100000;
    section(s, "meta") = meta.dump();
  });
  expect_refused(run, {"threads", "4096"});
}

// an output name that leads out of the run folder
TEST(CheckpointContents, AnOutputNameOutsideTheRunFolderIsRefused) {
  const fs::path run = interrupted_run("outputs");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    json meta = json::parse(section(s, "meta"));
    meta["outputs"]["../../elsewhere.csv"] = 0;
    section(s, "meta") = meta.dump();
  });
  expect_refused(run, {"outputs", "not a file name in the run folder"});
}

// a particle count the section cannot hold: refused before anything is sized by it
TEST(CheckpointContents, AParticleCountPastTheSectionIsRefused) {
  const fs::path run = interrupted_run("count");
  edit_checkpoint(run, [](ckpt::Sections &s) { put<std::uint64_t>(section(s, "particles"), 0, 1ULL << 40); });
  expect_refused(run, {"'particles'", "count 1099511627776"});
}

// a set index past the scene's sets (analysis indexes per-set arrays with it)
TEST(CheckpointContents, AParticleSetIndexPastTheScenesSetsIsRefused) {
  const fs::path run = interrupted_run("set");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    std::string &b = section(s, "particles");
    put<std::int32_t>(b, particle_layout(b).set + 4 * 7, 1000000);
  });
  expect_refused(run, {"column 'set' of particle 7", "1000000"});
}

// two particles with one id: the pair list keeps a pair by id order, it would lose them
TEST(CheckpointContents, TwoParticlesWithOneIdAreRefused) {
  const fs::path run = interrupted_run("id");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    std::string &b = section(s, "particles");
    const auto l = particle_layout(b);
    put<std::uint64_t>(b, l.id + 8, get<std::uint64_t>(b, l.id));
  });
  expect_refused(run, {"same id"});
}

// Section "neighbours": u64 slots (pairs, walls), then per list row, col, hist, m_eff,
// r_eff as vectors. A partner index past the particles, and rows that do not span the
// partners (the pair loop would skip them, or read past the list).
TEST(CheckpointContents, APairPartnerPastTheParticlesIsRefused) {
  const fs::path run = interrupted_run("partner");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    std::string &b = section(s, "neighbours");
    const std::size_t row = 16, nrow = get<std::uint64_t>(b, row);
    const std::size_t col = row + 8 + 4 * nrow;
    ASSERT_GT(get<std::uint64_t>(b, col), 0u) << "no pairs in the checkpoint";
    put<std::uint32_t>(b, col + 8, 0xFFFFFFFFu);
  });
  expect_refused(run, {"'neighbours'", "partner 4294967295", "out of range"});
}

TEST(CheckpointContents, PairRowsThatDoNotSpanTheirPartnersAreRefused) {
  const fs::path run = interrupted_run("rows");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    std::string &b = section(s, "neighbours");
    const std::size_t row = 16, nrow = get<std::uint64_t>(b, row);
    put<std::uint32_t>(b, row + 8 + 4 * (nrow - 1), 0);  // the last row end: no pairs at all
  });
  expect_refused(run, {"'neighbours'", "particle pairs"});
}

// the kernel's clock: a step past the scene's end, or a time that is not step x dt
TEST(CheckpointContents, AStepPastTheScenesEndIsRefused) {
  const fs::path run = interrupted_run("step");
  edit_checkpoint(run, [](ckpt::Sections &s) { put<std::uint64_t>(section(s, "kernel"), 0, 1ULL << 62); });
  expect_refused(run, {"'kernel'", "past the scene's last step"});
}

// thread ranges of the same count that do not increase (a thread would run a range
// backwards or past the particles)
TEST(CheckpointContents, ThreadRangesOutOfOrderAreRefused) {
  const fs::path run = interrupted_run("ranges");
  edit_checkpoint(run, [](ckpt::Sections &s) {
    std::string &b = section(s, "kernel");
    // 4 u64 counters, 7 doubles, u64 n_initial, i32 range count, then the ranges vector
    const std::size_t at = 4 * 8 + 7 * 8 + 8;
    ASSERT_EQ(get<std::int32_t>(b, at), 1);
    ASSERT_EQ(get<std::uint64_t>(b, at + 4), 2u);
    put<std::uint64_t>(b, at + 4 + 8, 5);  // ranges {0, n} -> {5, n}
  });
  expect_refused(run, {"'kernel'", "thread ranges"});
}
