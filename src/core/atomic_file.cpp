#include "smclab/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "smclab/core/error.hpp"
#include "smclab/core/output_set.hpp"

namespace smclab::core {

namespace {

/// A sink on a temporary file: 64 KiB buffer, write(2) in chunks, fsync and close in Finish().
/// Removes the temporary when destroyed unfinished.
class FileSink final : public OutputSink {
 public:
  FileSink(std::string tmp, std::string path) : tmp_(std::move(tmp)), path_(std::move(path)) {
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) throw WriteError("cannot write '" + path_ + "': " + std::strerror(errno));
    buf_.reserve(kChunk);
  }
  ~FileSink() override {
    if (fd_ >= 0) ::close(fd_);
    if (!finished_) ::unlink(tmp_.c_str());
  }
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  void Write(const char* data, std::size_t size) override {
    if (buf_.size() + size > kChunk) Flush();
    if (size >= kChunk) {
      WriteAll(data, size);
    } else {
      buf_.insert(buf_.end(), data, data + size);
    }
  }
  void Finish() {
    Flush();
    if (::fsync(fd_) != 0) Fail(errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) Fail(errno);
    finished_ = true;
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 16;
  void Flush() {
    WriteAll(buf_.data(), buf_.size());
    buf_.clear();
  }
  void WriteAll(const char* p, std::size_t left) {
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        Fail(errno);
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  [[noreturn]] void Fail(int err) {
    throw WriteError("cannot write '" + path_ + "': " + std::strerror(err));
  }
  std::string tmp_, path_;
  int fd_{-1};
  bool finished_{false};
  std::vector<char> buf_;
};

}  // namespace

void StageStream(const std::string& staged, const std::string& shown,
                 const std::function<void(OutputSink&)>& produce) {
  FileSink sink(staged, shown);
  produce(sink);
  sink.Finish();
}

std::string ReadTextFile(const std::string& path, const std::string& what, std::size_t max_bytes,
                         bool replaced_by_this_run) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    throw InputError(what + " '" + path + "': cannot be opened for reading");
  }
  if (!replaced_by_this_run) NoteInputFile(path, what);
  if (!fs::is_regular_file(st)) {
    throw InputError(what + " '" + path + "': not a regular file");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(what + " '" + path +
                     "': cannot be opened for reading: " + std::strerror(errno));
  }
  std::string out;
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw InputError(what + " '" + path + "': read failed: " + std::strerror(err));
    }
    if (n == 0) break;
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw InputError(what + " '" + path + "': larger than " + std::to_string(max_bytes >> 20) +
                       " MiB");
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (out.find('\0') != std::string::npos) {
    throw InputError(what + " '" + path + "': binary data (a NUL byte), expected text");
  }
  return out;
}

bool PrepareOutputDir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  bool created = false;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError("output folder '" + dir + "': exists and is not a folder");
    }
  } else {
    created = fs::create_directories(dir, ec);
    if (ec) throw InputError("output folder '" + dir + "': cannot be created: " + ec.message());
  }
  const std::string probe = dir + "/.smclab-write-probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    if (created) fs::remove(dir, ec);
    throw InputError("output folder '" + dir + "': not writable: " + std::strerror(err));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return created;
}

OutputLock OutputLock::Acquire(const std::string& lock_path, const std::string& output,
                               bool folder) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    OutputLock lock;
    lock.fd_ = folder ? ::open(lock_path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)
                      : ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock.fd_ < 0) {
      throw InputError("output '" + output + "': cannot open " + lock_path + " to lock it (" +
                       std::strerror(errno) + ")");
    }
    if (::flock(lock.fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        throw InputError("output '" + output +
                         "': another smclab is writing it now; wait for it to finish or choose "
                         "another output");
      }
      throw InputError("output '" + output + "': cannot lock it (" + std::strerror(err) + ")");
    }
    if (folder) return lock;
    // The file locked must still be the one the path names: a writer that finished between our
    // open and our flock removed it (and a third may have created another).
    struct stat held {
    }, named{};
    if (::fstat(lock.fd_, &held) == 0 && ::stat(lock_path.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      lock.path_ = lock_path;
      return lock;
    }
  }
  throw InputError("output '" + output + "': its lock file " + lock_path +
                   " keeps being replaced; is another program removing it?");
}

OutputLock OutputLock::Folder(const std::string& dir) { return Acquire(dir, dir, true); }

OutputLock OutputLock::File(const std::string& file) {
  return Acquire(file + ".lock", file, false);
}

OutputLock OutputLock::File(const std::string& lock_path, const std::string& output) {
  return Acquire(lock_path, output, false);
}

void OutputLock::Release() {
  if (fd_ < 0) return;
  if (!path_.empty()) ::unlink(path_.c_str());  // still locked: no one else holds this file
  ::close(fd_);                                 // closing the descriptor releases the flock
  fd_ = -1;
  path_.clear();
}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    Release();
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
    other.path_.clear();
  }
  return *this;
}

OutputLock::~OutputLock() { Release(); }

}  // namespace smclab::core
