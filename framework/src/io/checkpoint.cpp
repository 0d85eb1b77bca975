// Checkpoint files (checkpoint.hpp): encoding, checksum, atomic writing, rotation and
// finding the newest valid one.
#include <wetbed/kernel/checkpoint.hpp>
#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/registry.hpp>
#include <wetbed/kernel/scene.hpp>

#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

namespace fs = std::filesystem;

namespace wetbed::ckpt {

namespace {

constexpr char kMagic[8] = {'W', 'B', 'C', 'K', 'P', 'T', '\r', '\n'};
constexpr char kEnd[8] = {'W', 'B', 'C', 'K', 'E', 'N', 'D', '\n'};
constexpr const char *kFolder = "checkpoints";
constexpr const char *kSuffix = ".wbck";

// CRC-64/XZ (ECMA-182 polynomial, reflected), one table lookup per byte.
const std::array<std::uint64_t, 256> &crc_table() {
  static const auto t = [] {
    std::array<std::uint64_t, 256> tab{};
    for (std::uint64_t i = 0; i < 256; ++i) {
      std::uint64_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0xC96C5795D7870F42ULL : c >> 1;
      tab[i] = c;
    }
    return tab;
  }();
  return t;
}

[[noreturn]] void fail_write(const std::string &what, const std::string &path, int e) {
  throw OutputError(what + " '" + path + "': " + std::strerror(e));
}

int write_all(int fd, const char *p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

int kill_at_write() {
  static const int k = [] {
    const char *e = std::getenv("WETBED_FAULT_CHECKPOINT_KILL");
    return e && *e ? std::atoi(e) : 0;
  }();
  return k;
}

// Checkpoint files below dir/checkpoints, newest (highest step) first.
std::vector<fs::path> list_checkpoints(const fs::path &dir) {
  std::vector<fs::path> v;
  std::error_code ec;
  for (const auto &e : fs::directory_iterator(dir / kFolder, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("ckpt_", 0) == 0 && n.size() > 5 + 5 && n.substr(n.size() - 5) == kSuffix)
      v.push_back(e.path());
  }
  // fixed-width step numbers: the names sort like the steps
  std::sort(v.begin(), v.end(),
            [](const fs::path &a, const fs::path &b) { return a.filename() > b.filename(); });
  return v;
}

}  // namespace

const std::string &Sections::at(const std::string &name) const {
  if (const std::string *b = find(name)) return *b;
  throw CheckpointError("checkpoint has no section '" + name + "'");
}

std::uint64_t crc64(const char *data, std::size_t size, std::uint64_t crc) {
  const auto &t = crc_table();
  crc = ~crc;
  for (std::size_t k = 0; k < size; ++k)
    crc = t[(crc ^ static_cast<unsigned char>(data[k])) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

std::string encode(const Sections &s) {
  Writer w;
  std::string head(kMagic, sizeof kMagic);
  w.pod<std::uint32_t>(kFormatVersion);
  w.pod<std::uint32_t>(static_cast<std::uint32_t>(s.items.size()));
  std::string out = head + w.take();
  for (const auto &[name, bytes] : s.items) {
    Writer e;
    e.pod<std::uint32_t>(static_cast<std::uint32_t>(name.size()));
    out += e.take();
    out += name;
    Writer l;
    l.pod<std::uint64_t>(bytes.size());
    out += l.take();
    out += bytes;
  }
  Writer c;
  c.pod<std::uint64_t>(crc64(out.data(), out.size()));
  out += c.take();
  out.append(kEnd, sizeof kEnd);
  return out;
}

Sections decode(const std::string &bytes) {
  constexpr std::size_t kTrailer = sizeof(std::uint64_t) + sizeof kEnd;
  if (bytes.size() < sizeof kMagic + 8 + kTrailer)
    throw CheckpointError("file too short (" + std::to_string(bytes.size()) + " bytes): truncated");
  if (bytes.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0)
    throw CheckpointError("not a wetbed checkpoint (wrong magic)");
  if (bytes.compare(bytes.size() - sizeof kEnd, sizeof kEnd, kEnd, sizeof kEnd) != 0)
    throw CheckpointError("no end marker: truncated");
  const std::size_t body = bytes.size() - kTrailer;
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  if (crc64(bytes.data(), body) != stored) throw CheckpointError("checksum mismatch: the file is corrupt");
  const std::string inner = bytes.substr(sizeof kMagic, body - sizeof kMagic);
  Reader r(inner, "header");
  const auto version = r.pod<std::uint32_t>();
  if (version != kFormatVersion)
    throw CheckpointError("format version " + std::to_string(version) + ", this wetbed reads version " +
                          std::to_string(kFormatVersion));
  const auto n = r.pod<std::uint32_t>();
  Sections s;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::string name = r.bytes(r.pod<std::uint32_t>());
    std::string data = r.bytes(r.pod<std::uint64_t>());
    s.add(std::move(name), std::move(data));
  }
  r.expect_done();
  return s;
}

std::string file_name(std::uint64_t step) {
  char b[64];
  std::snprintf(b, sizeof b, "ckpt_%012llu%s", static_cast<unsigned long long>(step), kSuffix);
  return b;
}

void write(const std::string &out_dir, std::uint64_t step, const std::string &bytes, int keep) {
  static std::atomic<int> writes{0};
  const int nth = ++writes;
  const fs::path folder = fs::path(out_dir) / kFolder;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw OutputError("cannot create folder '" + folder.string() + "': " + ec.message());
  const fs::path path = folder / file_name(step);
  const std::string tmp = path.string() + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
  // created anew, never through a link planted at the name (output.cpp, "Links")
  (void)::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) fail_write("cannot write checkpoint", path.string(), errno);
  if (kill_at_write() == nth) {
    // the injected kill -9: half the bytes on disk (made durable), then gone
    (void)write_all(fd, bytes.data(), bytes.size() / 2);
    (void)::fsync(fd);
    std::_Exit(137);
  }
  int e = write_all(fd, bytes.data(), bytes.size());
  if (e == 0 && ::fsync(fd) != 0) e = errno;
  if (::close(fd) != 0 && e == 0) e = errno;
  if (e == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) e = errno;
  if (e != 0) {
    ::unlink(tmp.c_str());
    fail_write("cannot write checkpoint", path.string(), e);
  }
  if (const int d = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); d >= 0) {
    (void)::fsync(d);
    ::close(d);
  }
  // keep the newest `keep`; only after the new one is durable
  const auto all = list_checkpoints(out_dir);
  for (std::size_t k = static_cast<std::size_t>(std::max(keep, 1)); k < all.size(); ++k)
    fs::remove(all[k], ec);
}

Loaded load_newest(const std::string &out_dir) {
  Loaded L;
  const auto all = list_checkpoints(out_dir);
  if (all.empty())
    throw CheckpointError("no checkpoint in '" + (fs::path(out_dir) / kFolder).string() +
                          "' (the run wrote none: give the scene a \"checkpoint\": {\"every\": SECONDS})");
  for (const fs::path &p : all) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    try {
      if (!f) throw CheckpointError("cannot read the file");
      L.sections = decode(s.str());
      L.path = p.string();
      return L;
    } catch (const CheckpointError &e) {
      L.skipped.push_back(p.string() + ": " + e.what());
    }
  }
  std::string m = "no valid checkpoint in '" + (fs::path(out_dir) / kFolder).string() + "':";
  for (const auto &s : L.skipped) m += "\n  " + s;
  throw CheckpointError(m);
}

void validate_meta(const nlohmann::json &meta) {
  using nlohmann::json;
  auto fail = [](const std::string &field, const std::string &why) {
    throw CheckpointError("checkpoint section 'meta': " + field + " " + why);
  };
  if (!meta.is_object()) fail("(the section)", "is not a JSON object");
  auto need = [&](const char *key) -> const json & {
    const auto it = meta.find(key);
    if (it == meta.end()) fail(key, "is missing");
    return *it;
  };
  auto count = [&](const json &v, const std::string &field) {
    if (!v.is_number_unsigned()) fail(field, "must be a non-negative integer (got " + v.dump() + ")");
    return v.get<std::uint64_t>();
  };
  (void)count(need("step"), "step");
  (void)count(need("particles"), "particles");
  const json &time = need("time");
  if (!time.is_number() || !std::isfinite(time.get<double>()) || time.get<double>() < 0)
    fail("time", "must be a finite time >= 0 (got " + time.dump() + ")");
  const json &threads = need("threads");
  if (!threads.is_number_integer() || threads.get<std::int64_t>() < 1 ||
      threads.get<std::int64_t>() > kMaxCheckpointThreads)
    fail("threads", "must be an integer in [1, " + std::to_string(kMaxCheckpointThreads) + "] (got " +
                        threads.dump() + ")");
  if (!need("scene").is_object()) fail("scene", "must be a JSON object");
  const json &models = need("models");
  if (!models.is_array()) fail("models", "must be an array");
  for (std::size_t k = 0; k < models.size(); ++k) {
    const json &m = models[k];
    if (!m.is_object() || !m.contains("path") || !m["path"].is_string() || !m.contains("model") ||
        !m["model"].is_string())
      fail("models[" + std::to_string(k) + "]", "must be an object with strings \"path\" and \"model\"");
  }
  const json &outputs = need("outputs");
  if (!outputs.is_object()) fail("outputs", "must be an object {FILE: LENGTH}");
  for (const auto &[name, length] : outputs.items()) {
    // a file of the run folder itself: no folder part, no way out of it
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
        name.find('\0') != std::string::npos)
      fail("outputs", "names '" + name + "', which is not a file name in the run folder");
    (void)count(length, "outputs." + name);
  }
}

Scene resume_scene(const Sections &s, PluginRegistry &registry, bool allow_changed_diagnostics) {
  using nlohmann::json;
  json meta;
  try {
    meta = json::parse(s.at("meta"));
  } catch (const json::exception &e) {
    throw CheckpointError(std::string("checkpoint section 'meta' is not JSON: ") + e.what());
  }
  validate_meta(meta);
  json scene = meta.at("scene");
  const json saved_models = meta.at("models");
  scene.erase("models");
  // the checkpoint's plugin folders are as untrusted as a scene's (registry.hpp)
  std::vector<std::string> dirs;
  bool override_builtin = false;
  std::vector<Issue> found, warnings;
  if (const json *p = scene.is_object() && scene.contains("plugins") ? &scene["plugins"] : nullptr;
      p && p->is_object()) {
    if (p->contains("search_paths") && (*p)["search_paths"].is_array())
      for (const auto &d : (*p)["search_paths"])
        if (d.is_string() && !d.get<std::string>().empty()) dirs.push_back(d.get<std::string>());
    override_builtin = p->value("override_builtin", json(false)) == json(true);
  }
  load_plugin_folders(dirs, override_builtin, "the checkpoint's scene", registry, found, warnings);
  if (!found.empty()) throw InputError(std::move(found));
  Scene now;
  try {
    now = resolve_scene(scene, registry);
    now.warnings.insert(now.warnings.begin(), warnings.begin(), warnings.end());
  } catch (const InputError &e) {
    std::vector<Issue> issues = e.issues();
    for (Issue &i : issues)
      i.message = "the checkpoint's scene does not resolve with the plugins found now: " + i.message;
    throw InputError(std::move(issues));
  }
  // name@version by scene path, then and now
  std::map<std::string, std::string> then_m, now_m;
  for (const auto &m : saved_models)
    then_m[m.at("path").get<std::string>()] = m.at("model").get<std::string>();
  for (const auto &m : now.resolved.at("models"))
    now_m[m.at("path").get<std::string>()] = m.at("model").get<std::string>();
  std::vector<Issue> diffs;
  bool only_diagnostics = true;
  auto name_of = [](const std::string &label) { return label.substr(0, label.find('@')); };
  for (const auto *side : {&then_m, &now_m})
    for (const auto &[path, label] : *side) {
      const auto a = then_m.find(path), b = now_m.find(path);
      if (side == &now_m && a != then_m.end()) continue;  // seen from the other side
      const std::string was = a == then_m.end() ? "none" : a->second;
      const std::string is = b == now_m.end() ? "none" : b->second;
      if (was == is) continue;
      diffs.push_back(
          {path, json(is).dump(), "the checkpoint was written with " + was + ", this run would load " + is});
      if (path.rfind("effects.analysis[", 0) != 0 || a == then_m.end() || b == now_m.end() ||
          name_of(was) != name_of(is))
        only_diagnostics = false;
    }
  // the rest of the scene as resolved (a plugin's changed defaults show here)
  json was = scene, is = now.resolved;
  is.erase("models");
  if (!diffs.empty() && allow_changed_diagnostics && only_diagnostics) {
    was["effects"].erase("analysis");
    is["effects"].erase("analysis");
  }
  for (auto it = was.begin(); it != was.end(); ++it)
    if (!is.contains(it.key()) || is[it.key()] != it.value())
      diffs.push_back({it.key(), is.contains(it.key()) ? is[it.key()].dump() : "",
                       "resolves differently now than in the checkpoint (" + it.value().dump() + ")"});
  if (diffs.empty()) return now;
  if (allow_changed_diagnostics && only_diagnostics) {
    for (const Issue &d : diffs) spdlog::warn("resuming with a changed diagnostic: {}", d.str());
    return now;
  }
  diffs.push_back({"", "",
                   allow_changed_diagnostics
                       ? "--allow-changed-diagnostics covers only new versions of the same analysis models"
                       : "resume refused: the run would not continue the computation it checkpointed "
                         "(--allow-changed-diagnostics accepts new versions of analysis models only)"});
  throw InputError(std::move(diffs));
}

}  // namespace wetbed::ckpt
