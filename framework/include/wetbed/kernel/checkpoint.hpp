// Checkpoints: the complete state of a run as named byte sections in one versioned,
// checksummed binary file, written atomically into OUTDIR/checkpoints/.
//
// File layout (little-endian, the build fingerprint's "le"):
//   "WBCKPT\r\n"                        8 bytes magic (the \r\n catches text-mode copies)
//   u32 format version (kFormatVersion), u32 section count
//   per section: u32 name length, name bytes, u64 data length, data bytes
//   u64 CRC-64/XZ of every byte before it, then "WBCKEND\n"
// A file that is short, has another magic or version, or whose checksum differs is
// refused with the reason; resume then falls back to the next older file.
//
// Sections (Simulation::save_state writes them; see README "Checkpoint and restart"):
//   meta        JSON: wetbed version, step, time, threads, the resolved scene, every
//               model's path and name@version, the byte length of each growing output
//   particles   every particle column by name (a column added to the store is listed in
//               ParticleStore::columns and travels without further work)
//   neighbours  both pair lists with all history slots, pair constants, reference positions
//   kernel      step counters, analysis schedules, accumulators, thread ranges, timers
//   liquid      wet scenes: initial and removed liquid, bridges formed and ruptured (the
//               film column is a particle column, the bridge volumes a history slot)
//   fluid       scenes with a fluid: the gas solver, the coupling's held forces, cell
//               fields, guard counts and summary sums (coupling_state.cpp)
//   model.PATH  a model's own state (wb_model_desc get_state/set_state), when it has one
//               (model.drag: the drag closure's)
// Other parts of the kernel add sections of their own in Simulation::save_state /
// load_state; a missing section is an error on resume.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace wetbed {
struct Scene;
class PluginRegistry;
}  // namespace wetbed

namespace wetbed::ckpt {

constexpr std::uint32_t kFormatVersion = 1;

// A checkpoint that cannot be read or does not fit this run.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Sections {
  std::vector<std::pair<std::string, std::string>> items;
  void add(std::string name, std::string bytes) { items.emplace_back(std::move(name), std::move(bytes)); }
  const std::string *find(const std::string &name) const {
    for (const auto &[n, b] : items)
      if (n == name) return &b;
    return nullptr;
  }
  // Throws CheckpointError naming the section when it is absent.
  const std::string &at(const std::string &name) const;
};

// Appends plain values, vectors of them and strings to a byte string.
class Writer {
 public:
  template <class T>
  void pod(const T &v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf_.append(reinterpret_cast<const char *>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T> &v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod<std::uint64_t>(v.size());
    if (!v.empty()) buf_.append(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string &s) {
    pod<std::uint64_t>(s.size());
    buf_ += s;
  }
  std::string take() { return std::move(buf_); }

 private:
  std::string buf_;
};

// Reads what Writer wrote; every read is bounds-checked (CheckpointError naming `what`).
class Reader {
 public:
  Reader(const std::string &bytes, std::string what) : s_(bytes), what_(std::move(what)) {}
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, s_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (s_.size() - pos_) / sizeof(T)) fail("array longer than the section");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), s_.data() + pos_, static_cast<std::size_t>(n) * sizeof(T));
    pos_ += static_cast<std::size_t>(n) * sizeof(T);
    return v;
  }
  std::string str() { return bytes(pod<std::uint64_t>()); }
  std::string bytes(std::uint64_t n) {
    if (n > s_.size() - pos_) fail("a field runs past the end");
    std::string r = s_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return r;
  }
  bool done() const { return pos_ == s_.size(); }
  // Throws unless every byte was read (a section of another layout).
  void expect_done() const {
    if (!done()) fail(std::to_string(s_.size() - pos_) + " bytes left over");
  }
  [[noreturn]] void fail(const std::string &why) const {
    throw CheckpointError("checkpoint section '" + what_ + "': " + why);
  }

 private:
  void need(std::size_t k) const {
    if (k > s_.size() - pos_) fail("ends early");
  }
  const std::string &s_;
  std::string what_;
  std::size_t pos_ = 0;
};

std::uint64_t crc64(const char *data, std::size_t size, std::uint64_t crc = 0);

// The whole file's bytes, and back (CheckpointError with the reason).
std::string encode(const Sections &s);
Sections decode(const std::string &bytes);

// OUTDIR/checkpoints/ckpt_<step, 12 digits>.wbck
std::string file_name(std::uint64_t step);

// Writes `bytes` as the checkpoint of `step` below `out_dir` atomically (temp file, fsync,
// rename, fsync of the folder), then removes all but the newest `keep` checkpoints.
// Throws OutputError. Fault injection for the tests: WETBED_FAULT_CHECKPOINT_KILL=K makes
// the K-th checkpoint write of the process stop after half its bytes and _exit(137),
// as a kill -9 in the middle of the write would.
void write(const std::string &out_dir, std::uint64_t step, const std::string &bytes, int keep);

struct Loaded {
  std::string path;  // the checkpoint used
  Sections sections;
  std::vector<std::string> skipped;  // newer files that could not be used, with why
};

// The newest valid checkpoint below `out_dir` (CheckpointError when there is none; the
// message lists every file tried and why it failed).
Loaded load_newest(const std::string &out_dir);

// The most threads a checkpoint may ask a resumed run for.
constexpr std::int64_t kMaxCheckpointThreads = 4096;

// Checks section "meta" before anything of it is used: step, particles and each output
// length non-negative integers, time finite, threads in [1, kMaxCheckpointThreads], the
// scene an object, models {path, model} strings, output names plain file names.
// Throws CheckpointError naming the field.
void validate_meta(const nlohmann::json &meta);

// The checkpoint's scene (its "meta" section), resolved again with the plugins found now
// in its search paths. Every model must be the one the checkpoint was written with
// (same name@version at the same scene path) and the resolved scene the same; otherwise
// InputError lists each difference. allow_changed_diagnostics lets analysis models
// differ in version (not in number, order or name): their saved state goes to the new
// version's set_state, which may refuse it.
Scene resume_scene(const Sections &s, PluginRegistry &registry, bool allow_changed_diagnostics);

}  // namespace wetbed::ckpt
