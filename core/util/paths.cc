#include "core/util/paths.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/util/error.h"

namespace fowtccd {
namespace fs = std::filesystem;

namespace {

constexpr const char* kDefaultStudy = "iea15-volturnus-s.yaml";

bool HoldsDefaultStudy(const fs::path& share) {
  std::error_code ec;
  return fs::is_regular_file(share / "data" / kDefaultStudy, ec);
}

// The files holding this code: the executable (/proc/self/exe) and, when
// this code is in a shared object (the Python module), that object
// (dladdr).
std::vector<fs::path> CodeFiles() {
  std::vector<fs::path> files;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) files.push_back(exe);
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&HoldsDefaultStudy), &info) != 0 &&
      info.dli_fname != nullptr && info.dli_fname[0] == '/') {
    const fs::path so(info.dli_fname);
    if (files.empty() || fs::weakly_canonical(so, ec) != files.front()) files.push_back(so);
  }
  return files;
}

// <prefix>/share/fowtccd of an install holding this code: the executable in
// <prefix>/bin, the Python module in <prefix>/lib/python3/dist-packages, so
// the first of 1-3 folders up that has share/fowtccd with the default study
// ("" when none has; the first candidate when none holds the study, for the
// message).
fs::path InstalledShareDir(bool* found) {
  fs::path first;
  *found = false;
  for (const fs::path& file : CodeFiles()) {
    fs::path dir = file.parent_path();
    for (int up = 1; up <= 3; ++up) {
      dir = dir.parent_path();
      const fs::path share = (dir / "share" / "fowtccd").lexically_normal();
      if (first.empty()) first = share;
      if (HoldsDefaultStudy(share)) {
        *found = true;
        return share;
      }
    }
  }
  return first;
}

}  // namespace

std::string ShareDir() {
  bool found = false;
  const fs::path installed = InstalledShareDir(&found);
  if (found) return installed.string();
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
