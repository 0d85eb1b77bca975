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
#include <set>
#include <string>
#include <vector>

namespace wetbed {

// Writes `data` to `path` atomically. Throws OutputError naming the path and errno text.
void write_file_atomic(const std::string &path, const std::string &data);

class OutputDir {
 public:
  // Checks `dir` for a run: creates it (and parents) when missing, checks that it is
  // writable and takes its lock (run_lock.hpp: refused while another process runs in it,
  // naming that process). If it holds a summary.json or resolved.json of an earlier run
  // and `overwrite` is false, throws OutputError telling to pass --overwrite or another
  // --out. Nothing else in the folder changes until commit(); destroyed before it, the
  // folder is left as it was (one created here is removed again).
  OutputDir(std::string dir, bool overwrite);
  // Resuming the run in `dir` (wetbed run --resume): it must exist and hold resolved.json
  // and no summary.json (a complete run has nothing to resume); locked like a fresh run.
  struct Resume {};
  OutputDir(std::string dir, Resume);
  ~OutputDir();
  OutputDir(const OutputDir &) = delete;
  OutputDir &operator=(const OutputDir &) = delete;

  // The run proper begins (every start-up check passed): a fresh run removes the earlier
  // run's files first (every file its manifest .wetbed.files lists, its checkpoints, log,
  // resolved/summary/failure.json and any NAME.partial), so the two never mix; a resume
  // removes the failure.json of the interrupted attempt and cuts the growing files back
  // (set_resume_lengths). Called by the first write() or append() when not before;
  // idempotent.
  void commit();
  bool committed() const { return committed_; }
  // Resume: the growing files' lengths at the checkpoint. commit() cuts every one back
  // to its length then (from NAME.partial, or the published NAME), reopens it for
  // appending and republishes NAME, so no row written after the checkpoint stays
  // visible; it throws OutputError when a file is missing or shorter than it was.
  void set_resume_lengths(std::map<std::string, std::uint64_t> lengths);

  const std::string &path() const { return dir_; }
  // Rejects absolute paths, "..", and symbolic links on the way: plugins write only below
  // the folder, and never through a link planted in it (files are created exclusively,
  // O_NOFOLLOW, after removing whatever stood at the name).
  void write(const std::string &relpath, const std::string &data);
  void append(const std::string &relpath, const std::string &data);
  // Publishes every appended file (atomically renames a copy of the complete content).
  void flush();
  void finalize();

  // Checkpoints: writes every growing file's buffered bytes through, fsyncs them, and
  // returns each one's length by relative path.
  std::map<std::string, std::uint64_t> sync_growing();
  // Host services for plugins; log goes to the process logger (spdlog).
  const wb_host *host() const { return &host_; }

 private:
  struct Growing;
  struct Lock;
  void open_folder(bool overwrite, bool resume);
  void commit_locked();  // commit() with output_mutex held
  void remove_earlier_run();
  void note_file(const std::string &rel);  // into the manifest, once per name
  void check_no_links(const std::string &rel) const;
  void abandon() noexcept;
  void apply_resume_lengths();
  std::string dir_;
  bool resume_ = false, committed_ = false;
  std::map<std::string, std::uint64_t> resume_lengths_;
  std::vector<std::string> created_;  // folders the constructor created, deepest first
  std::unique_ptr<Lock> lock_;
  int manifest_fd_ = -1;
  std::set<std::string> noted_;  // names in the manifest
  std::map<std::string, std::unique_ptr<Growing>> growing_;
  wb_host host_{};
};

// Host services for evaluation without a run folder (tests, `wetbed eval`): logging only;
// file writes fail with a clear message.
const wb_host *null_host();

}  // namespace wetbed
