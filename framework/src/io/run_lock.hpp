// The lock of a run folder (output.cpp): an advisory flock() on DIR/.wetbed.lock, held
// for the run's life. The kernel releases it when the process ends in any way (kill -9
// included), so a lock of a dead process is never in the way; the file holds the
// holder's PID for the message of a refused second run.
#pragma once

#include <string>

namespace wetbed::io {

class RunLock {
 public:
  static constexpr const char *kFileName = ".wetbed.lock";
  // Takes the lock of `dir` (an existing folder) or throws OutputError naming the folder
  // and the PID of the process that holds it.
  explicit RunLock(const std::string &dir);
  // Removes the lock file (while still holding the lock), then releases it.
  ~RunLock();
  RunLock(const RunLock &) = delete;
  RunLock &operator=(const RunLock &) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace wetbed::io
