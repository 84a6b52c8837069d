// Where fowtccd finds its shipped data and the optional shared reference data.
#ifndef FOWTCCD_CORE_UTIL_PATHS_H_
#define FOWTCCD_CORE_UTIL_PATHS_H_

#include <string>

namespace fowtccd {

// The folder of the shipped files (data/, scripts/, docs/): an installed
// copy's <prefix>/share/fowtccd when it holds data/iea15-volturnus-s.yaml,
// <prefix> found from the running executable (<prefix>/bin) or from the
// shared object holding this code (the Python module,
// <prefix>/lib/python3/dist-packages); else the source folder compiled in
// (a build tree). Neither: InputError naming both places.
std::string ShareDir();

// The shipped data folder: FOWTCCD_DATA_DIR if set, else ShareDir()/data.
std::string DataDir();

// The default study file: DataDir()/iea15-volturnus-s.yaml.
std::string DefaultConfigPath();

// A shipped script (e.g. "plot_sweep.py"): DataDir()/../scripts/<name>.
std::string ScriptPath(const std::string& name);

// The shared reference data folder (../shared/data beside the project), or
// FOWTCCD_SHARED_DATA if set. May not exist: callers check.
std::string SharedDataDir();

// Resolves `path` relative to the folder of `relative_to_file` unless it is
// absolute.
std::string ResolveRelative(const std::string& path,
                            const std::string& relative_to_file);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_PATHS_H_
