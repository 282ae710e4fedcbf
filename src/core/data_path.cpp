#include "smclab/core/data_path.hpp"

#include <cstdlib>
#include <filesystem>

namespace smclab::core {

namespace fs = std::filesystem;

std::string DataDirectory() {
  const char* env = std::getenv("SMCLAB_DATA_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(SMCLAB_DATA_INSTALL_DIR);
}

std::string DataFile(const std::string& relative, const std::string& source_relative) {
  std::error_code ec;
  const fs::path installed = fs::path(DataDirectory()) / relative;
  if (fs::exists(installed, ec)) return installed.string();
  const char* env = std::getenv("SMCLAB_DATA_DIR");
  if (env != nullptr && *env != '\0') return "";
  const fs::path source = fs::path(SMCLAB_SOURCE_DIR) / source_relative;
  if (fs::exists(source, ec)) return source.string();
  return "";
}

}  // namespace smclab::core
