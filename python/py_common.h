// Shared pieces of the fowtccd Python module (python/module.cc): the
// config argument, argument checks naming the Python argument, and the
// conversions of results (JSON, CSV) to Python objects.
#ifndef FOWTCCD_PYTHON_PY_COMMON_H_
#define FOWTCCD_PYTHON_PY_COMMON_H_

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/util/error.h"

namespace fowtccd::py {

namespace pyb = pybind11;

// The `config` argument as a file the core reads: None -> the shipped
// default; a str or os.PathLike -> that file; a dict -> a variant of the
// default, written to a temporary folder as
//   {"schema_version": 1, "base": <the default's absolute path>, ...dict}
// (JSON, which YAML reads; the study file's `base:` inheritance, docs/cli.md
// "Study files": a mapping merges key by key, None removes a key). The
// temporary folder is removed when the ConfigFile is destroyed. Must be
// built with the GIL held.
class ConfigFile {
 public:
  explicit ConfigFile(const pyb::object& config);
  ~ConfigFile();
  ConfigFile(const ConfigFile&) = delete;
  ConfigFile& operator=(const ConfigFile&) = delete;

  const std::string& path() const { return path_; }
  // Whether the caller gave a config (a path or a dict), not None.
  bool given() const { return given_; }

  // Runs f; for a dict, an InputError from it naming the temporary file
  // names "the config dict" instead (its line numbers are those of the
  // dict's JSON text, json.dumps(..., indent=2)).
  template <class F>
  auto Named(F&& f) const -> decltype(f()) {
    if (temp_dir_.empty()) return f();
    try {
      return f();
    } catch (const InputError& e) {
      throw InputError(Renamed(e.what()));
    }
  }

 private:
  std::string Renamed(const std::string& message) const;
  std::string path_;
  std::string temp_dir_;  // "" unless a dict
  bool given_ = false;
};

// The optional float argument `name`: nullopt for None; else a finite
// value, or InputError "name: expected a number, got ...".
std::optional<double> OptionalFloat(const pyb::object& value, const char* name);

// Checks of the CLI's flags, with the same messages naming the Python
// argument ("theta_max_deg: expected a bound in (0, 45] deg, got -1").
double CheckThetaMax(double v, const char* name = "theta_max_deg");
double CheckOmegaMax(double v, const char* name = "omega_max_radps");
double CheckLength(double v, const char* name);
// threads: 1..1024 as given, 0 every hardware thread.
int CheckThreads(int threads);

// The JSON value as Python objects (null -> None, objects -> dict, arrays
// -> list).
pyb::object FromJson(const nlohmann::json& j);

// A CSV text with a header line as a dict column -> array: NumPy int64
// for a count column (iteration, case, iterations, feasible, admissible,
// n_infeasible_cases) without empty fields, bool when every field is true
// or false, float64 when every field is a number ("" -> NaN, "inf"), else
// a list of str.
pyb::dict ColumnsFromCsv(const std::string& csv);

}  // namespace fowtccd::py

#endif  // FOWTCCD_PYTHON_PY_COMMON_H_
