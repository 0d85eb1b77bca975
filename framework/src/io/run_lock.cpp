// The run folder's lock (run_lock.hpp).
//
// The file is removed on release, which opens a race: a second process may have opened
// the old file before the unlink and get its lock after the release, while a third
// creates a new file. So whoever gets the lock checks that its descriptor is still the
// file at the name, and tries again otherwise.
#include "io/run_lock.hpp"

#include <wetbed/kernel/errors.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace wetbed::io {

namespace {

std::string read_holder(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

RunLock::RunLock(const std::string &dir) {
  path_ = (std::filesystem::path(dir) / kFileName).string();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) {
      const int e = errno;
      throw OutputError("output folder '" + dir + "': cannot open its lock file " + kFileName + ": " +
                        std::strerror(e) +
                        (e == ELOOP ? std::string(" (it is a symbolic link; remove it)") : std::string()));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      const std::string holder = read_holder(fd);
      ::close(fd);
      if (e == EWOULDBLOCK)
        throw OutputError("output folder '" + dir + "' is in use by another wetbed run (PID " +
                          (holder.empty() ? std::string("unknown") : holder) +
                          "); wait for it to end, stop it, or choose another --out");
      throw OutputError("output folder '" + dir + "': cannot lock " + kFileName + ": " + std::strerror(e));
    }
    struct stat by_fd {
    }, by_name{};
    if (::fstat(fd, &by_fd) == 0 && ::lstat(path_.c_str(), &by_name) == 0 && by_fd.st_dev == by_name.st_dev &&
        by_fd.st_ino == by_name.st_ino) {
      const std::string pid = std::to_string(static_cast<long long>(::getpid())) + "\n";
      if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, pid.data(), pid.size(), 0);
      fd_ = fd;
      return;
    }
    ::close(fd);  // the file was removed (or replaced) by the previous holder: again
  }
  throw OutputError("output folder '" + dir + "': cannot take its lock " + kFileName +
                    " (it keeps being replaced)");
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
}

}  // namespace wetbed::io
