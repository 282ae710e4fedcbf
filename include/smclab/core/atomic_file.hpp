#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace smclab::core {

/// An output file could not be written (disk full, I/O error, permissions changed under us). The
/// commands exit with their own code for it (4) after removing what they staged.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where a staged file's bytes go: Write appends them (buffered, written in 64 KiB chunks).
/// Throws WriteError when the disk refuses them.
class OutputSink {
 public:
  virtual ~OutputSink() = default;
  virtual void Write(const char* data, std::size_t size) = 0;
  void Write(std::string_view s) { Write(s.data(), s.size()); }
};

/// One file of a result, produced into its sink piece by piece, so that a large file (a run's
/// time series) is never held whole in memory.
struct StreamedFile {
  std::string path;
  std::function<void(OutputSink&)> produce;
};

/// Writes one produced file at `staged` in full and flushes it to disk (a stage of a result,
/// renamed into place later: OutputSet::Commit); errors name `shown`, the file's final path.
void StageStream(const std::string& staged, const std::string& shown,
                 const std::function<void(OutputSink&)>& produce);

/// Checks that `dir` exists or can be created and that a file can be created in it; throws
/// InputError naming the folder otherwise. Returns true when it created the folder.
bool PrepareOutputDir(const std::string& dir);

/// One writer per output: an exclusive advisory lock (flock) held for the object's lifetime —
/// on an output folder itself, or on `<file>.lock` beside an output file. A second smclab
/// writing the same output is refused at once, not queued: Acquire throws InputError naming the
/// output. The lock file is removed when the lock is released: a writer that locked a file which
/// was removed meanwhile (its path gone or another file now) retries on the file the path names,
/// so two writers never hold locks on different files for one output. The kernel drops the lock
/// when the process ends, however it ends; a killed run leaves its lock file, which the next
/// writer locks and removes in turn.
class OutputLock {
 public:
  OutputLock() = default;
  static OutputLock Folder(const std::string& dir);
  static OutputLock File(const std::string& file);
  /// The lock of output `output` at `lock_path` (siblings that share one lock: a gains file
  /// `g` and `g.ini` have one history and one checkpoint, so they share `g.lock`).
  static OutputLock File(const std::string& lock_path, const std::string& output);
  OutputLock(OutputLock&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
    other.fd_ = -1;
    other.path_.clear();
  }
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

 private:
  static OutputLock Acquire(const std::string& lock_path, const std::string& output, bool folder);
  void Release();
  int fd_{-1};
  std::string path_;  ///< The lock file to remove on release ("" for a folder's lock).
};

/// The whole of a regular text file, at most max_bytes. Throws InputError naming the file and
/// `what` ("config file", "table") when it can't be opened, isn't a regular file (a folder, a
/// device such as /dev/zero, a FIFO), is larger than max_bytes, or holds a NUL byte (binary),
/// or is one of this run's declared outputs (output_set.hpp; the file is noted as an input).
/// CRLF line ends are the readers' to take as LF; bytes that are not UTF-8 are kept as they
/// are (they can only matter in a name, and JSON output replaces them with U+FFFD).
/// `replaced_by_this_run`: a file the run reads and then rewrites by design (the checkpoint
/// --resume continues), not noted as an input.
std::string ReadTextFile(const std::string& path, const std::string& what,
                         std::size_t max_bytes = std::size_t{16} << 20,
                         bool replaced_by_this_run = false);

}  // namespace smclab::core
