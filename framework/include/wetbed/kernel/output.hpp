// The run's output folder: atomic writes (temp file + rename), growing CSV files that are
// published atomically, and the wb_host services handed to plugins.
//
// Nothing half-written ever looks complete: every file is written to "NAME.tmp.PID" and
// renamed into place; appended files grow as "NAME.partial" and are renamed to NAME by
// finalize() (and at every flush(), so a long run shows its time series as it goes;
// the rename of a complete prefix is atomic too).
#pragma once

#include <wetbed/plugin_abi.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>

namespace wetbed {

// Writes `data` to `path` atomically. Throws OutputError naming the path and errno text.
void write_file_atomic(const std::string &path, const std::string &data);

class OutputDir {
 public:
  // Creates `dir` (and parents). If it already holds a summary.json or resolved.json of
  // an earlier run and `overwrite` is false, throws OutputError telling to pass
  // --overwrite or another --out. Checks that the folder is writable.
  OutputDir(std::string dir, bool overwrite);
  // Resuming the run in `dir` (wetbed run --resume): it must hold resolved.json and no
  // summary.json (a complete run has nothing to resume); a failure.json of the
  // interrupted attempt is removed.
  struct Resume {};
  OutputDir(std::string dir, Resume);
  ~OutputDir();
  OutputDir(const OutputDir &) = delete;
  OutputDir &operator=(const OutputDir &) = delete;

  const std::string &path() const { return dir_; }
  // Rejects absolute paths and "..": plugins write only below the folder.
  void write(const std::string &relpath, const std::string &data);
  void append(const std::string &relpath, const std::string &data);
  // Publishes every appended file (atomically renames a copy of the complete content).
  void flush();
  void finalize();

  // Checkpoints: writes every growing file's buffered bytes through, fsyncs them, and
  // returns each one's length by relative path.
  std::map<std::string, std::uint64_t> sync_growing();
  // Resume: every growing file of the checkpoint cut back to its length then (from
  // NAME.partial, or the published NAME) and reopened for appending; NAME republished,
  // so no row written after the checkpoint stays visible. Throws OutputError when a
  // file is missing or shorter than it was.
  void resume_growing(const std::map<std::string, std::uint64_t> &lengths);

  // Host services for plugins; log goes to the process logger (spdlog).
  const wb_host *host() const { return &host_; }

 private:
  struct Growing;
  void open_folder(bool overwrite, bool resume);
  std::string dir_;
  std::map<std::string, std::unique_ptr<Growing>> growing_;
  wb_host host_{};
};

// Host services for evaluation without a run folder (tests, `wetbed eval`): logging only;
// file writes fail with a clear message.
const wb_host *null_host();

}  // namespace wetbed
