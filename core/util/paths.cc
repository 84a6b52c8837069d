#include "core/util/paths.h"

#include <cstdlib>
#include <filesystem>

namespace fowtccd {
namespace fs = std::filesystem;

std::string DataDir() {
  if (const char* env = std::getenv("FOWTCCD_DATA_DIR")) return env;
  return (fs::path(FOWTCCD_SOURCE_DIR) / "data").string();
}

std::string DefaultConfigPath() {
  return (fs::path(DataDir()) / "iea15-volturnus-s.yaml").string();
}

std::string SharedDataDir() {
  if (const char* env = std::getenv("FOWTCCD_SHARED_DATA")) return env;
  return (fs::path(FOWTCCD_SOURCE_DIR) / ".." / "shared" / "data")
      .lexically_normal()
      .string();
}

std::string ResolveRelative(const std::string& path,
                            const std::string& relative_to_file) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(relative_to_file).parent_path() / p)
      .lexically_normal()
      .string();
}

}  // namespace fowtccd
