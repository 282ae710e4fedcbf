#pragma once

// Files for the tests: write a temporary one, read one whole. One copy for every test file.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace smclab::testing {

/// Writes `text` (bytes as given) to `name` in the temporary folder and returns its path.
inline std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

/// The whole file's bytes ("" when it cannot be read).
inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace smclab::testing
