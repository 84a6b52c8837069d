// Where fowtccd finds its shipped data and the optional shared reference data.
#ifndef FOWTCCD_CORE_UTIL_PATHS_H_
#define FOWTCCD_CORE_UTIL_PATHS_H_

#include <string>

namespace fowtccd {

// The project's data/ folder. FOWTCCD_DATA_DIR overrides the compiled-in
// source location (for installed copies).
std::string DataDir();

// The default study file: DataDir()/iea15-volturnus-s.yaml.
std::string DefaultConfigPath();

// The shared reference data folder (../shared/data beside the project), or
// FOWTCCD_SHARED_DATA if set. May not exist: callers check.
std::string SharedDataDir();

// Resolves `path` relative to the folder of `relative_to_file` unless it is
// absolute.
std::string ResolveRelative(const std::string& path,
                            const std::string& relative_to_file);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_PATHS_H_
