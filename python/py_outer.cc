// fowtccd.sweep and fowtccd.optimize: the CLI's commands (RunSweep,
// RunOptimize of apps/fowtccd, compiled into the module) with their gflags
// set from the Python arguments, then their files read back. The flags are
// process-global: one command runs at a time (a mutex), every flag is
// restored after it (gflags::FlagSaver), and the GIL is released while it
// runs.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "apps/fowtccd/commands.h"
#include "apps/mpi/mpi_session.h"
#include "core/util/error.h"
#include "python/py_common.h"
#include "python/py_module.h"

namespace fowtccd::py {

namespace {

namespace fs = std::filesystem;

std::mutex g_flags_mutex;

// A Python value as the text of flag `name`: bool true/false, int decimal,
// float round-trip, str as is, os.PathLike its path; a tuple or list its
// elements joined by "x" (grid, initial) or ",".
std::string FlagText(const std::string& name, const pyb::handle& v) {
  if (pyb::isinstance<pyb::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (pyb::isinstance<pyb::int_>(v)) return std::to_string(v.cast<long long>());
  if (pyb::isinstance<pyb::float_>(v)) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v.cast<double>());
    return buf;
  }
  if (pyb::isinstance<pyb::str>(v)) return v.cast<std::string>();
  if (pyb::isinstance<pyb::tuple>(v) || pyb::isinstance<pyb::list>(v)) {
    const std::string sep = name == "grid" || name == "initial" ? "x" : ",";
    std::string out;
    for (const pyb::handle& e : v) out += (out.empty() ? "" : sep) + FlagText(name, e);
    return out;
  }
  if (pyb::hasattr(v, "__fspath__")) return pyb::str(v.attr("__fspath__")()).cast<std::string>();
  if (pyb::hasattr(v, "item")) return FlagText(name, v.attr("item")());  // NumPy scalars
  throw UsageError(name + ": unexpected value " + pyb::repr(v).cast<std::string>());
}

// "--flag-name: ..." of the CLI as "flag_name: ..." (the Python argument).
std::string PythonMessage(const std::string& m) {
  if (m.rfind("--", 0) != 0) return m;
  const size_t colon = m.find(": ");
  if (colon == std::string::npos || m.find(' ') < colon) return m;
  std::string name = m.substr(2, colon - 2);
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name + m.substr(colon);
}

// Discards std::cout and std::cerr while it lives (quiet=True).
class Silence {
 public:
  explicit Silence(bool on) : on_(on) {
    if (!on_) return;
    out_ = std::cout.rdbuf(&null_);
    err_ = std::cerr.rdbuf(&null_);
  }
  ~Silence() {
    if (!on_) return;
    std::cout.rdbuf(out_);
    std::cerr.rdbuf(err_);
  }

 private:
  struct NullBuffer : std::streambuf {
    int overflow(int c) override { return c; }
  };
  bool on_;
  NullBuffer null_;
  std::streambuf *out_ = nullptr, *err_ = nullptr;
};

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` with `flags` set (and --config when given); returns the
// output folder.
std::string RunCommand(const char* what, int (*command)(),
                       const std::vector<std::pair<std::string, pyb::object>>& flags,
                       const pyb::object& config, bool quiet) {
  if (LaunchedByMpi()) {
    throw UsageError(std::string(what) + ": the Python module runs in one process; under "
                     "mpirun use the fowtccd CLI");
  }
  std::vector<std::pair<std::string, std::string>> texts;
  std::string out;
  for (const auto& [name, value] : flags) {
    if (value.is_none()) continue;
    texts.emplace_back(name, FlagText(name, value));
    if (name == "out") out = texts.back().second;
  }
  if (out.empty()) throw UsageError("out: the output folder is required");
  const ConfigFile file(config);
  if (file.given()) texts.emplace_back("config", file.path());
  const pyb::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(g_flags_mutex);
  const gflags::FlagSaver saver;
  for (const auto& [name, text] : texts) {
    if (gflags::SetCommandLineOption(name.c_str(), text.c_str()).empty()) {
      const std::string type = gflags::GetCommandLineFlagInfoOrDie(name.c_str()).type;
      throw UsageError(name + ": expected " +
                       (type == "bool"     ? "True or False"
                        : type == "double" ? "a number"
                        : type == "string" ? "a str"
                                           : "an integer") +
                       ", got '" + text + "'");
    }
  }
  const Silence silence(quiet);
  try {
    file.Named(command);
  } catch (const InputError& e) {
    throw InputError(PythonMessage(e.what()));
  }
  return out;
}

}  // namespace

pyb::dict Sweep(const std::vector<std::pair<std::string, pyb::object>>& flags,
                const pyb::object& config, bool quiet) {
  const fs::path out = RunCommand("sweep", cli::RunSweep, flags, config, quiet);
  pyb::dict d = FromJson(nlohmann::json::parse(ReadText(out / "summary.json")));
  d["lcoe"] = ColumnsFromCsv(ReadText(out / "lcoe.csv"));
  d["store"] = (out / "results.sqlite").string();
  return d;
}

pyb::dict Optimize(const std::vector<std::pair<std::string, pyb::object>>& flags,
                   const pyb::object& config, bool quiet) {
  const fs::path out = RunCommand("optimize", cli::RunOptimize, flags, config, quiet);
  pyb::dict d = FromJson(nlohmann::json::parse(ReadText(out / "summary.json")));
  d["history"] = ColumnsFromCsv(ReadText(out / "history.csv"));
  d["store"] = (out / "results.sqlite").string();
  return d;
}

}  // namespace fowtccd::py
