// The run's output folder (output.hpp): atomic writes, growing files published
// atomically, and the wb_host services handed to plugins.
//
// Durability: every published file is fsync'ed before the rename, and the folder is
// fsync'ed after it, so after a crash a name either holds its complete new content or
// its previous one. Growing files (CSV time series) are written to "NAME.partial"; a
// flush() publishes a copy of the complete prefix as NAME, finalize() renames the
// partial file itself. A run that never reached finalize() therefore leaves NAME.partial
// behind, which marks it as unfinished.
//
// Links: every file is created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW) after whatever
// stood at its name was removed, and no folder on the way below the run folder may be a
// symbolic link, so a link planted in the folder never redirects a write elsewhere.
//
// Life of a folder: the constructor creates it if needed and takes its lock (run_lock.hpp)
// but changes nothing else; commit() (after the start-up checks) removes the earlier run's
// files; every file written after that is listed in .wetbed.files, the manifest the next
// --overwrite removes.
#include "io/run_lock.hpp"

#include <wetbed/kernel/errors.hpp>
#include <wetbed/kernel/output.hpp>

#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace wetbed {
namespace {

// Host callbacks may be called from several analysis threads; file operations of all
// output folders are serialised (they are rare and I/O bound).
std::mutex &output_mutex() {
  static std::mutex m;
  return m;
}

// errno text, with the likely cause for the errors a full or limited disk gives
std::string errno_text(int e) {
  std::string t = std::strerror(e);
  if (e == ENOSPC || e == EDQUOT) t += " (the disk or quota is full)";
  if (e == EFBIG) t += " (the file size limit, ulimit -f, is reached)";
  return t;
}

// Fault injection for the tests (README, "Faults and hostile input"): with
// WETBED_FAULT_NOSPACE_AFTER=N in the environment, output writes fail with ENOSPC once
// the process has written N bytes to output files — the path a full disk takes.
std::atomic<long long> g_bytes_written{0};
long long nospace_after() {
  static const long long limit = [] {
    const char *e = std::getenv("WETBED_FAULT_NOSPACE_AFTER");
    return e && *e ? std::atoll(e) : -1LL;
  }();
  return limit;
}

// WETBED_FAULT_PUBLISH=1: finalize() fails with ENOSPC before it publishes the first
// growing file, as a disk that fills up at the very end of a run would.
bool publish_fault() {
  static const bool on = [] {
    const char *e = std::getenv("WETBED_FAULT_PUBLISH");
    return e && *e && std::string(e) != "0";
  }();
  return on;
}

constexpr const char *kManifest = ".wetbed.files";

[[noreturn]] void fail(const std::string &what, const std::string &path, int e) {
  throw OutputError(what + " '" + path + "': " + errno_text(e));
}

// Writes all of [data, data + size) to fd; returns 0 or an errno value.
int write_all(int fd, const char *data, size_t size) {
  const long long limit = nospace_after();
  while (size > 0) {
    size_t chunk = size;
    if (limit >= 0) {
      const long long room = limit - g_bytes_written.load();
      if (room <= 0) return ENOSPC;
      chunk = std::min(chunk, static_cast<size_t>(room));
    }
    const ssize_t w = ::write(fd, data, chunk);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    g_bytes_written += w;
    data += w;
    size -= static_cast<size_t>(w);
  }
  return 0;
}

// Makes a completed rename durable. Best effort: some file systems refuse fsync on a
// directory, which does not make the rename itself less atomic.
void sync_parent(const std::string &path) {
  const fs::path parent = fs::path(path).parent_path();
  const int fd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
}

std::string temp_name(const std::string &path) {
  return path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
}

// Creates `path` anew for writing: whatever stood at the name (a stale file, a planted
// symbolic link) is removed first, and the file is created exclusively without following
// links. Returns the descriptor, or -1 with errno set.
int create_fresh(const std::string &path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) return -1;
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
}

// Copies the file `src` to `dst` atomically (temp + fsync + rename).
void copy_file_atomic(const std::string &src, const std::string &dst) {
  const int in = ::open(src.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (in < 0) fail("cannot read", src, errno);
  const std::string tmp = temp_name(dst);
  const int out = create_fresh(tmp);
  if (out < 0) {
    const int e = errno;
    ::close(in);
    fail("cannot write", dst, e);
  }
  std::vector<char> buf(1 << 20);
  int e = 0;
  for (;;) {
    const ssize_t r = ::read(in, buf.data(), buf.size());
    if (r < 0) {
      if (errno == EINTR) continue;
      e = errno;
      break;
    }
    if (r == 0) break;
    if ((e = write_all(out, buf.data(), static_cast<size_t>(r))) != 0) break;
  }
  ::close(in);
  if (e == 0 && ::fsync(out) != 0) e = errno;
  if (::close(out) != 0 && e == 0) e = errno;
  if (e == 0 && ::rename(tmp.c_str(), dst.c_str()) != 0) e = errno;
  if (e != 0) {
    ::unlink(tmp.c_str());
    fail("cannot write", dst, e);
  }
  sync_parent(dst);
}

// A relative path that stays below the folder: no root, no "..", not empty.
fs::path checked_relpath(const std::string &relpath) {
  if (relpath.empty()) throw OutputError("output path is empty");
  if (relpath.find('\0') != std::string::npos) throw OutputError("output path contains a NUL character");
  const fs::path p(relpath);
  if (p.is_absolute() || p.has_root_name() || p.has_root_directory())
    throw OutputError("output path '" + relpath +
                      "' is absolute; plugins write only below the run's output folder");
  for (const auto &part : p)
    if (part == "..")
      throw OutputError("output path '" + relpath +
                        "' contains '..'; plugins write only below the run's output folder");
  const fs::path norm = p.lexically_normal();
  if (norm.empty() || norm == "." || !norm.has_filename())
    throw OutputError("output path '" + relpath + "' does not name a file");
  return norm;
}

void make_parents(const fs::path &file) {
  const fs::path parent = file.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw OutputError("cannot create folder '" + parent.string() + "': " + ec.message());
}

spdlog::level::level_enum to_spdlog(int level) {
  switch (level) {
    case WB_LOG_DEBUG:
      return spdlog::level::debug;
    case WB_LOG_WARN:
      return spdlog::level::warn;
    case WB_LOG_ERROR:
      return spdlog::level::err;
    default:
      return spdlog::level::info;
  }
}

// Never lets an exception out: this runs inside a plugin's call stack.
void host_log(void *, int level, const char *message) noexcept {
  try {
    spdlog::default_logger_raw()->log(to_spdlog(level), "{}", message ? message : "");
  } catch (...) {
  }
}

void fill_error(wb_error *err, const char *message) noexcept {
  if (!err) return;
  std::snprintf(err->message, sizeof err->message, "%s", message);
}

template <class F>
int guarded(wb_error *err, F &&f) noexcept {
  try {
    f();
    return 0;
  } catch (const std::exception &e) {
    fill_error(err, e.what());
  } catch (...) {
    fill_error(err, "unknown error while writing output");
  }
  return 1;
}

int no_output(void *, const char *relpath, const void *, size_t, wb_error *err) noexcept {
  try {
    const std::string msg =
        std::string("cannot write '") + (relpath ? relpath : "") + "': no output folder in this context";
    fill_error(err, msg.c_str());
  } catch (...) {
    fill_error(err, "no output folder in this context");
  }
  return 1;
}

}  // namespace

void write_file_atomic(const std::string &path, const std::string &data) {
  const std::string tmp = temp_name(path);
  const int fd = create_fresh(tmp);
  if (fd < 0) fail("cannot write", path, errno);
  int e = write_all(fd, data.data(), data.size());
  if (e == 0 && ::fsync(fd) != 0) e = errno;
  if (::close(fd) != 0 && e == 0) e = errno;  // NFS and quotas report late errors here
  if (e == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) e = errno;
  if (e != 0) {
    ::unlink(tmp.c_str());
    fail("cannot write", path, e);
  }
  sync_parent(path);
}

// One appended file: its bytes go to NAME.partial through a small buffer.
struct OutputDir::Growing {
  std::string final_path;
  std::string partial_path;
  int fd = -1;
  std::string buffer;     // appended, not yet written to the partial file
  bool dirty = false;     // content changed since the last publication
  bool finished = false;  // finalize() published it; no more appends

  static constexpr size_t kBufferLimit = 1 << 16;

  std::uint64_t length = 0;  // bytes in the partial file

  void drain() {
    if (buffer.empty()) return;
    if (const int e = write_all(fd, buffer.data(), buffer.size()); e != 0)
      fail("cannot append to", partial_path, e);
    length += buffer.size();
    buffer.clear();
  }
  void close_fd() noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  ~Growing() { close_fd(); }
};

struct OutputDir::Lock {
  explicit Lock(const std::string &dir) : lock(dir) {}
  io::RunLock lock;
};

OutputDir::OutputDir(std::string dir, bool overwrite) {
  dir_ = std::move(dir);
  open_folder(overwrite, false);
}

OutputDir::OutputDir(std::string dir, Resume) {
  dir_ = std::move(dir);
  resume_ = true;
  open_folder(false, true);
}

void OutputDir::open_folder(bool overwrite, bool resume) {
  const std::string dir = dir_;
  if (dir.empty()) throw OutputError("output folder: empty path");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec);
  if (ec) throw OutputError("output folder '" + dir + "': " + ec.message());
  p = p.lexically_normal();
  if (p.has_relative_path() && !p.has_filename()) p = p.parent_path();  // drop trailing '/'
  dir_ = p.string();

  if (fs::exists(p, ec) && !fs::is_directory(p, ec))
    throw OutputError("output folder '" + dir_ + "' exists and is not a folder; choose another --out");
  if (resume && !fs::is_directory(p, ec))
    throw OutputError("'" + dir_ + "' holds no run to resume (no such folder)");
  // the folders created here, deepest first: removed again when the run never starts
  for (fs::path q = p; !q.empty() && !fs::exists(q, ec); q = q.parent_path()) {
    created_.push_back(q.string());
    if (q == q.parent_path()) break;
  }
  try {
    fs::create_directories(p, ec);
    if (ec) throw OutputError("cannot create output folder '" + dir_ + "': " + ec.message());

    // Probe: catches read-only folders and file systems, permissions and a full disk
    // before any simulation time is spent.
    const std::string probe =
        (p / (".wetbed-probe." + std::to_string(static_cast<long long>(::getpid())))).string();
    const int fd = create_fresh(probe);
    if (fd < 0) throw OutputError("output folder '" + dir_ + "' is not writable: " + errno_text(errno));
    int e = write_all(fd, "wetbed\n", 7);
    if (e == 0 && ::fsync(fd) != 0) e = errno;
    if (::close(fd) != 0 && e == 0) e = errno;
    ::unlink(probe.c_str());
    if (e != 0) throw OutputError("output folder '" + dir_ + "' is not writable: " + errno_text(e));

    // from here on no other run may use the folder; every check below sees it settled
    lock_ = std::make_unique<Lock>(dir_);

    if (resume) {
      if (!fs::exists(p / "resolved.json", ec))
        throw OutputError("'" + dir_ + "' holds no run to resume (no resolved.json)");
      if (fs::exists(p / "summary.json", ec))
        throw OutputError("the run in '" + dir_ + "' is complete (summary.json); nothing to resume");
    } else if (!overwrite) {
      for (const char *marker : {"summary.json", "resolved.json"})
        if (fs::exists(p / marker, ec))
          throw OutputError("output folder '" + dir_ + "' already holds an earlier run (" + marker +
                            "); pass --overwrite to replace it or choose another --out");
    }
  } catch (...) {
    abandon();
    throw;
  }

  host_.ctx = this;
  host_.log = &host_log;
  host_.write_file = [](void *ctx, const char *rel, const void *data, size_t size,
                        wb_error *err) noexcept -> int {
    return guarded(err, [&] {
      if (!rel) throw OutputError("output path is null");
      static_cast<OutputDir *>(ctx)->write(rel,
                                           std::string(static_cast<const char *>(data), data ? size : 0));
    });
  };
  host_.append_file = [](void *ctx, const char *rel, const void *data, size_t size,
                         wb_error *err) noexcept -> int {
    return guarded(err, [&] {
      if (!rel) throw OutputError("output path is null");
      static_cast<OutputDir *>(ctx)->append(rel,
                                            std::string(static_cast<const char *>(data), data ? size : 0));
    });
  };
  host_.output_dir = dir_.c_str();
}

void OutputDir::abandon() noexcept {
  lock_.reset();  // removes the lock file
  for (const std::string &d : created_) {
    std::error_code ec;
    if (!fs::remove(d, ec) || ec) break;  // not empty (or gone): leave it and its parents
  }
  created_.clear();
}

OutputDir::~OutputDir() {
  if (!committed_) {  // the run never started: the folder as it was
    growing_.clear();
    abandon();
    return;
  }
  // A run that ends without finalize() (an error unwinding) still publishes the complete
  // prefix of its time series, like a flush; NAME.partial stays as the mark of an
  // unfinished run.
  try {
    flush();
  } catch (const std::exception &e) {
    host_log(nullptr, WB_LOG_WARN, (std::string("output: ") + e.what()).c_str());
  } catch (...) {
  }
  if (manifest_fd_ >= 0) ::close(manifest_fd_);
  growing_.clear();
  lock_.reset();
}

void OutputDir::set_resume_lengths(std::map<std::string, std::uint64_t> lengths) {
  std::lock_guard lock(output_mutex());
  resume_lengths_ = std::move(lengths);
}

void OutputDir::commit() {
  std::lock_guard lock(output_mutex());
  commit_locked();
}

void OutputDir::commit_locked() {
  if (committed_) return;
  const fs::path p(dir_);
  std::error_code ec;
  if (resume_) {
    fs::remove(p / "failure.json", ec);
    std::ifstream in(p / kManifest);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) noted_.insert(line);
  } else {
    remove_earlier_run();
  }
  const std::string manifest = (p / kManifest).string();
  manifest_fd_ = ::open(manifest.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (manifest_fd_ < 0) fail("cannot write", manifest, errno);
  committed_ = true;
  created_.clear();  // the folder now holds a run: it stays
  if (resume_) apply_resume_lengths();
}

// Every file of the earlier run: what its manifest lists (and the NAME.partial of each),
// the run's own files, its checkpoints, and stray NAME.partial / NAME.tmp.PID at the top.
void OutputDir::remove_earlier_run() {
  const fs::path p(dir_);
  std::error_code ec;
  auto remove = [&](const fs::path &f) {
    if (!fs::remove(f, ec) && ec && ec != std::errc::no_such_file_or_directory)
      throw OutputError("cannot remove '" + f.string() + "' of the earlier run: " + ec.message());
  };
  {
    std::ifstream in(p / kManifest);
    for (std::string line; std::getline(in, line);) {
      fs::path rel;
      try {
        rel = checked_relpath(line);
        check_no_links(rel.string());
      } catch (const OutputError &) {
        continue;  // not a name this folder's runs write
      }
      remove(p / rel);
      remove(p / (rel.string() + ".partial"));
      for (fs::path q = (p / rel).parent_path(); q != p && q.string().size() > p.string().size();
           q = q.parent_path())
        if (!fs::remove(q, ec) || ec) break;  // a folder the run created, now empty
    }
  }
  for (const char *name : {"summary.json", "failure.json", "resolved.json", "wetbed.log"}) remove(p / name);
  const fs::path ck = p / "checkpoints";
  if (fs::is_symlink(fs::symlink_status(ck, ec))) remove(ck);  // not a run's: never written through
  if (fs::is_directory(fs::symlink_status(ck, ec))) {
    std::vector<fs::path> files;
    for (const auto &e : fs::directory_iterator(ck, ec))
      if (e.path().filename().string().find(".wbck") != std::string::npos) files.push_back(e.path());
    for (const auto &f : files) remove(f);
    fs::remove(ck, ec);  // when empty
  }
  auto stray = [](const std::string &n) {
    if (n.size() > 8 && n.compare(n.size() - 8, 8, ".partial") == 0) return true;
    const auto t = n.rfind(".tmp.");
    return t != std::string::npos && t + 5 < n.size() &&
           n.find_first_not_of("0123456789", t + 5) == std::string::npos;
  };
  std::vector<fs::path> strays;
  for (const auto &e : fs::directory_iterator(p, ec))
    if (!fs::is_directory(e.symlink_status()) && stray(e.path().filename().string()))
      strays.push_back(e.path());
  for (const auto &f : strays) remove(f);
  remove(p / kManifest);
}

void OutputDir::note_file(const std::string &rel) {
  if (!noted_.insert(rel).second) return;
  const std::string line = rel + "\n";
  const char *d = line.data();
  std::size_t n = line.size();
  while (n > 0) {
    const ssize_t w = ::write(manifest_fd_, d, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", (fs::path(dir_) / kManifest).string(), errno);
    }
    d += w;
    n -= static_cast<std::size_t>(w);
  }
}

void OutputDir::check_no_links(const std::string &rel) const {
  fs::path q(dir_);
  const fs::path r(rel);
  for (auto it = r.begin(); it != r.end(); ++it) {
    if (std::next(it) == r.end()) break;  // the file itself is replaced, never followed
    q /= *it;
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(q, ec)))
      throw OutputError("cannot write '" + (fs::path(dir_) / r).string() + "': '" + q.string() +
                        "' is a symbolic link; runs write only into real folders below their output folder");
  }
}

void OutputDir::write(const std::string &relpath, const std::string &data) {
  const fs::path rel = checked_relpath(relpath);
  const fs::path full = fs::path(dir_) / rel;
  std::lock_guard lock(output_mutex());
  commit_locked();
  check_no_links(rel.string());
  make_parents(full);
  note_file(rel.string());
  write_file_atomic(full.string(), data);
}

void OutputDir::append(const std::string &relpath, const std::string &data) {
  const fs::path rel = checked_relpath(relpath);
  std::lock_guard lock(output_mutex());
  commit_locked();
  const std::string key = rel.string();
  auto it = growing_.find(key);
  if (it == growing_.end()) {
    auto g = std::make_unique<Growing>();
    const fs::path full = fs::path(dir_) / rel;
    check_no_links(key);
    make_parents(full);
    note_file(key);
    g->final_path = full.string();
    g->partial_path = g->final_path + ".partial";
    g->fd = create_fresh(g->partial_path);
    if (g->fd < 0) fail("cannot create", g->partial_path, errno);
    // A complete file of an earlier (overwritten) run must not pass for this run's.
    std::error_code ec;
    fs::remove(g->final_path, ec);
    it = growing_.emplace(key, std::move(g)).first;
  }
  Growing &g = *it->second;
  if (g.finished) throw OutputError("cannot append to '" + g.final_path + "': it was already finalized");
  g.buffer += data;
  g.dirty = true;
  if (g.buffer.size() >= Growing::kBufferLimit) g.drain();
}

void OutputDir::flush() {
  std::lock_guard lock(output_mutex());
  for (auto &[name, g] : growing_) {
    if (g->finished || !g->dirty) continue;
    g->drain();
    copy_file_atomic(g->partial_path, g->final_path);
    g->dirty = false;
  }
}

void OutputDir::finalize() {
  std::lock_guard lock(output_mutex());
  for (auto &[name, g] : growing_) {
    if (g->finished) continue;
    if (publish_fault()) fail("cannot publish", g->final_path, ENOSPC);
    g->drain();
    if (::fsync(g->fd) != 0) fail("cannot write", g->partial_path, errno);
    const int fd = g->fd;
    g->fd = -1;
    if (::close(fd) != 0) fail("cannot write", g->partial_path, errno);
    if (::rename(g->partial_path.c_str(), g->final_path.c_str()) != 0)
      fail("cannot publish", g->final_path, errno);
    sync_parent(g->final_path);
    g->finished = true;
    g->dirty = false;
  }
}

std::map<std::string, std::uint64_t> OutputDir::sync_growing() {
  std::lock_guard lock(output_mutex());
  std::map<std::string, std::uint64_t> lengths;
  for (auto &[name, g] : growing_) {
    if (g->finished) continue;
    g->drain();
    if (::fsync(g->fd) != 0) fail("cannot write", g->partial_path, errno);
    lengths[name] = g->length;
  }
  return lengths;
}

void OutputDir::apply_resume_lengths() {
  for (const auto &[name, length] : resume_lengths_) {
    const fs::path rel = checked_relpath(name);
    check_no_links(rel.string());
    auto g = std::make_unique<Growing>();
    g->final_path = (fs::path(dir_) / rel).string();
    g->partial_path = g->final_path + ".partial";
    std::error_code ec;
    const bool partial = fs::exists(fs::symlink_status(g->partial_path, ec));
    const std::string from = partial ? g->partial_path : g->final_path;
    if (fs::is_symlink(fs::symlink_status(from, ec)))
      throw OutputError("cannot resume '" + g->final_path + "': '" + from +
                        "' is a symbolic link, not the run's file");
    const auto have = fs::file_size(from, ec);
    if (ec || have < length)
      throw OutputError("cannot resume '" + g->final_path + "': it " +
                        (ec ? std::string("is missing") : "holds " + std::to_string(have) + " bytes") +
                        ", the checkpoint needs its first " + std::to_string(length));
    if (!partial) copy_file_atomic(from, g->partial_path);
    g->fd = ::open(g->partial_path.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
    if (g->fd < 0) fail("cannot reopen", g->partial_path, errno);
    if (::ftruncate(g->fd, static_cast<off_t>(length)) != 0 ||
        ::lseek(g->fd, static_cast<off_t>(length), SEEK_SET) < 0)
      fail("cannot cut back", g->partial_path, errno);
    g->length = length;
    growing_[rel.string()] = std::move(g);
  }
  // republish now: the visible files end where the checkpoint did
  for (auto &[name, g] : growing_) {
    if (::fsync(g->fd) != 0) fail("cannot write", g->partial_path, errno);
    copy_file_atomic(g->partial_path, g->final_path);
  }
}

const wb_host *null_host() {
  static const wb_host h = [] {
    wb_host x{};
    x.ctx = nullptr;
    x.log = &host_log;
    x.write_file = &no_output;
    x.append_file = &no_output;
    x.output_dir = "";
    return x;
  }();
  return &h;
}

}  // namespace wetbed
