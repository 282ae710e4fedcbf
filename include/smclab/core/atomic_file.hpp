#pragma once

#include <string>

namespace smclab::core {

/// Writes `contents` to `path` atomically: a temporary file in the same folder is written,
/// flushed to disk and renamed over `path`, so a reader sees the old file or the new one, never
/// a half-written one. Throws std::runtime_error naming the path and the OS error.
void WriteFileAtomic(const std::string& path, const std::string& contents);

/// Checks that `dir` exists or can be created and that a file can be created in it; throws
/// InputError naming the folder otherwise. Returns true when it created the folder.
bool PrepareOutputDir(const std::string& dir);

}  // namespace smclab::core
