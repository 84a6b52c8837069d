#include "tests/test_util.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/lpv/lpv_model.h"
#include "core/lpv/plant_grid.h"
#include "core/util/paths.h"

namespace fowtccd::testing {
namespace fs = std::filesystem;

const StudyConfig& DefaultConfig() {
  static const StudyConfig c = LoadStudyConfig(DefaultConfigPath());
  return c;
}

const LpvModel& NominalRomLpv() {
  static const LpvModel lpv = [] {
    const StudyConfig& c = DefaultConfig();
    return LpvModel::Build(*DesignModelSet(
        BuildDesign(c, LoadRotorPerformance(c), c.platform.nominal_column_spacing_m,
                    c.platform.nominal_column_diameter_m),
        "rom"));
  }();
  return lpv;
}

std::string TempDir(const std::string& tag) {
  std::random_device rd;
  const fs::path p = fs::temp_directory_path() /
                     ("fowtccd-test-" + tag + "-" + std::to_string(rd()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Edited(std::string text,
                   const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [a, b] : edits) {
    const size_t at = text.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) text.replace(at, a.size(), b);
  }
  return text;
}

std::string ShortSweepConfig(const std::string& dir,
                             const std::vector<std::pair<std::string, std::string>>& more) {
  std::filesystem::create_directories(dir);
  const std::string table = "performance_table: iea15_rotor_performance.txt";
  std::string text = Edited(ReadFile(DefaultConfigPath()),
                            {{"horizon_s: 600.0", "horizon_s: 60.0"},
                             {"nodes: 2500", "nodes: 241"},
                             {table, "performance_table: " + DataDir() +
                                         "/iea15_rotor_performance.txt"},
                             {"peak_shaving_table: iea15_peak_shaving.txt",
                              "peak_shaving_table: " + DataDir() +
                                  "/iea15_peak_shaving.txt"},
                             {"capital_table: paper_capital_cost.txt",
                              "capital_table: " + DataDir() + "/paper_capital_cost.txt"}});
  text = Edited(text, more);
  const std::string path = dir + "/short.yaml";
  WriteFile(path, text);
  return path;
}

std::string SharedData(const std::string& relative) {
  const fs::path p = fs::path(SharedDataDir()) / relative;
  return fs::exists(p) ? p.string() : "";
}

std::string CliVersion() {
  static const std::string version = [] {
    const CommandRun r = RunCommand(std::string(FOWTCCD_CLI_PATH) + " --version");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.rfind("fowtccd ", 0), 0u) << r.out;
    EXPECT_FALSE(r.out.empty() || r.out.back() != '\n') << r.out;
    return r.out.size() > 9 ? r.out.substr(8, r.out.size() - 9) : std::string();
  }();
  return version;
}

CommandRun RunCommand(const std::string& command) {
  CommandRun r{0, ""};
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return {-1, "popen failed: " + command};
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace fowtccd::testing
