#include "python/py_common.h"

#include <pybind11/numpy.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "core/util/error.h"
#include "core/util/paths.h"
#include "core/util/text.h"

namespace fowtccd::py {

namespace fs = std::filesystem;

namespace {

// The dict as the JSON text of a study variant of the default.
std::string VariantText(const pyb::dict& config) {
  pyb::dict variant;
  variant["schema_version"] = 1;
  variant["base"] = fs::absolute(DefaultConfigPath()).string();
  for (const auto& item : config) {
    if (!pyb::isinstance<pyb::str>(item.first)) {
      throw InputError("config: expected a dict with str keys, got the key " +
                       pyb::repr(item.first).cast<std::string>());
    }
    variant[item.first] = item.second;
  }
  // A base the dict names resolves against the working folder (the
  // temporary file's folder would mean nothing to the caller).
  if (config.contains("base") && pyb::isinstance<pyb::str>(config["base"])) {
    variant["base"] = fs::absolute(config["base"].cast<std::string>()).string();
  }
  // NumPy scalars and arrays as their Python values.
  const pyb::cpp_function plain([](const pyb::object& o) -> pyb::object {
    if (pyb::hasattr(o, "tolist")) return o.attr("tolist")();
    throw pyb::type_error("config: " + pyb::repr(o).cast<std::string>() +
                          " is not a YAML value");
  });
  return pyb::module_::import("json")
      .attr("dumps")(variant, pyb::arg("indent") = 2, pyb::arg("default") = plain)
      .cast<std::string>();
}

}  // namespace

ConfigFile::ConfigFile(const pyb::object& config) {
  if (config.is_none()) {
    path_ = DefaultConfigPath();
    return;
  }
  given_ = true;
  if (pyb::isinstance<pyb::dict>(config)) {
    const std::string text = VariantText(config.cast<pyb::dict>());
    std::string pattern = (fs::temp_directory_path() / "fowtccd-config-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("config: cannot create a temporary folder in " +
                               fs::temp_directory_path().string());
    }
    temp_dir_ = pattern;
    path_ = (fs::path(temp_dir_) / "config.yaml").string();
    std::ofstream(path_) << text << "\n";
    return;
  }
  const pyb::object os = pyb::module_::import("os");
  pyb::object path;
  try {
    path = os.attr("fspath")(config);
  } catch (const pyb::error_already_set&) {
    throw InputError("config: expected a path, a dict or None, got " +
                     pyb::repr(config).cast<std::string>());
  }
  if (!pyb::isinstance<pyb::str>(path)) {
    throw InputError("config: expected a str path, got " + pyb::repr(path).cast<std::string>());
  }
  path_ = path.cast<std::string>();
  if (path_.empty()) throw InputError("config: expected a study YAML file, got an empty path");
}

std::string ConfigFile::Renamed(const std::string& message) const {
  std::string m = message;
  for (size_t at; (at = m.find(path_)) != std::string::npos;) {
    m.replace(at, path_.size(), "the config dict");
  }
  return m;
}

ConfigFile::~ConfigFile() {
  if (temp_dir_.empty()) return;
  std::error_code ec;
  fs::remove_all(temp_dir_, ec);
}

std::optional<double> OptionalFloat(const pyb::object& value, const char* name) {
  if (value.is_none()) return std::nullopt;
  double v = 0;
  try {
    v = pyb::float_(value).cast<double>();
  } catch (const pyb::error_already_set&) {
    throw InputError(std::string(name) + ": expected a number, got " +
                     pyb::repr(value).cast<std::string>());
  }
  return v;
}

double CheckThetaMax(double v, const char* name) {
  if (!(v > 0 && v <= 45)) {
    throw UsageError(std::string(name) + ": expected a bound in (0, 45] deg, got " + Num(v));
  }
  return v;
}

double CheckOmegaMax(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw UsageError(std::string(name) + ": expected a positive speed in rad/s, got " + Num(v));
  }
  return v;
}

double CheckLength(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw UsageError(std::string(name) + ": expected a positive length in m, got " + Num(v));
  }
  return v;
}

int CheckThreads(int threads) {
  if (!(threads >= 0 && threads <= 1024)) {
    throw UsageError("threads: expected 0 (all hardware threads) .. 1024, got " +
                     std::to_string(threads));
  }
  if (threads > 0) return threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

pyb::object FromJson(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return pyb::none();
    case nlohmann::json::value_t::boolean:
      return pyb::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return pyb::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return pyb::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return pyb::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return pyb::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      pyb::list l;
      for (const auto& v : j) l.append(FromJson(v));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      pyb::dict d;
      for (const auto& [k, v] : j.items()) d[pyb::str(k)] = FromJson(v);
      return std::move(d);
    }
    default:
      return pyb::none();
  }
}

namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// Columns that hold counts: int64 when no field is empty.
bool CountColumn(const std::string& name) {
  return name == "iteration" || name == "case" || name == "iterations" ||
         name == "n_infeasible_cases" || name == "feasible" || name == "admissible";
}

// The column `name` as int64 (a count column, every field an integer),
// bool (every field true or false), float64 (every field a number, "" NaN)
// or a list of str.
pyb::object Column(const std::string& name, const std::vector<std::string>& fields) {
  bool integer = CountColumn(name), boolean = true, number = true;
  std::vector<double> values;
  for (const std::string& f : fields) {
    double v = std::nan("");
    number = number && (f.empty() || ParseDouble(f, &v));
    integer = integer && !f.empty() && f.find_first_not_of("-0123456789") == std::string::npos;
    boolean = boolean && (f == "true" || f == "false");
    values.push_back(v);
  }
  const auto n = static_cast<pyb::ssize_t>(fields.size());
  if (boolean && n > 0) {
    pyb::array_t<bool> a(n);
    for (pyb::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = fields[i] == "true";
    return std::move(a);
  }
  if (!number) {
    pyb::list l;
    for (const std::string& f : fields) l.append(f);
    return std::move(l);
  }
  if (integer) {
    pyb::array_t<long long> a(n);
    for (pyb::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = std::stoll(fields[i]);
    return std::move(a);
  }
  pyb::array_t<double> a(n);
  for (pyb::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = values[i];
  return std::move(a);
}

}  // namespace

pyb::dict ColumnsFromCsv(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = SplitLine(line);
  std::vector<std::vector<std::string>> columns(names.size());
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitLine(line);
    for (size_t c = 0; c < names.size(); ++c) {
      columns[c].push_back(c < fields.size() ? fields[c] : "");
    }
  }
  pyb::dict out;
  for (size_t c = 0; c < names.size(); ++c) out[pyb::str(names[c])] = Column(names[c], columns[c]);
  return out;
}

}  // namespace fowtccd::py
