#include "core/util/paths.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/util/error.h"

namespace fowtccd {
namespace fs = std::filesystem;

namespace {

constexpr const char* kDefaultStudy = "iea15-volturnus-s.yaml";

bool HoldsDefaultStudy(const fs::path& share) {
  std::error_code ec;
  return fs::is_regular_file(share / "data" / kDefaultStudy, ec);
}

// <exe dir>/../share/fowtccd ("" when /proc/self/exe cannot be read).
fs::path InstalledShareDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return (exe.parent_path() / ".." / "share" / "fowtccd").lexically_normal();
}

}  // namespace

std::string ShareDir() {
  const fs::path installed = InstalledShareDir();
  if (!installed.empty() && HoldsDefaultStudy(installed))
    return installed.string();
  const fs::path source(FOWTCCD_SOURCE_DIR);
  if (HoldsDefaultStudy(source)) return source.string();
  throw InputError(
      "shipped data not found: neither " +
      (installed.empty()
           ? std::string("<dir of the executable>/../share/fowtccd")
           : installed.string()) +
      "/data nor " + source.string() + "/data holds " + kDefaultStudy +
      " (install again, or set FOWTCCD_DATA_DIR)");
}

std::string DataDir() {
  if (const char* env = std::getenv("FOWTCCD_DATA_DIR")) return env;
  return (fs::path(ShareDir()) / "data").string();
}

std::string DefaultConfigPath() {
  return (fs::path(DataDir()) / kDefaultStudy).string();
}

std::string ScriptPath(const std::string& name) {
  return (fs::path(DataDir()).parent_path() / "scripts" / name).string();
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
