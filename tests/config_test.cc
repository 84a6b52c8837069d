// Study configuration: the default loads, and every kind of bad input is an
// error naming file, line and key.
#include "core/config/study_config.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "core/config/canonical_settings.h"
#include "core/config/yaml_section.h"
#include "core/ocp/ocp_problem.h"
#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

using testing::ThrowsWith;
namespace fs = std::filesystem;

std::string DefaultText() { return testing::ReadFile(DefaultConfigPath()); }

// Writes the default text with `from` replaced by `to` into a temp file and
// loads it (the rotor table path is made absolute so it still resolves).
StudyConfig LoadEdited(const std::string& from, const std::string& to,
                       std::string* path_out = nullptr) {
  std::string text = DefaultText();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not found";
  text.replace(at, from.size(), to);
  const std::string table = DataDir() + "/iea15_rotor_performance.txt";
  const std::string key = "performance_table: iea15_rotor_performance.txt";
  const size_t t = text.find(key);
  if (t != std::string::npos) {
    text.replace(t, key.size(), "performance_table: " + table);
  }
  const std::string ps_key = "peak_shaving_table: iea15_peak_shaving.txt";
  const size_t ps = text.find(ps_key);
  if (ps != std::string::npos) {
    text.replace(ps, ps_key.size(),
                 "peak_shaving_table: " + DataDir() + "/iea15_peak_shaving.txt");
  }
  const std::string cc_key = "capital_table: paper_capital_cost.txt";
  const size_t cc = text.find(cc_key);
  if (cc != std::string::npos) {
    text.replace(cc, cc_key.size(), "capital_table: " + DataDir() + "/paper_capital_cost.txt");
  }
  const std::string path = testing::TempDir("config") + "/study.yaml";
  testing::WriteFile(path, text);
  if (path_out) *path_out = path;
  return LoadStudyConfig(path);
}

int LineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

TEST(StudyConfig, DefaultLoadsWithPaperValues) {
  const StudyConfig& c = testing::DefaultConfig();
  EXPECT_EQ(c.plant_grid.column_spacing_m.count, 7);
  EXPECT_EQ(c.plant_grid.column_diameter_m.Values().front(), 6.0);
  EXPECT_EQ(c.plant_grid.column_diameter_m.Values().back(), 24.0);
  EXPECT_EQ(c.linearization.wind_speeds_mps.size(), 23u);
  EXPECT_EQ(c.wind_cases.mean_speeds_mps.size(), 11u);
  EXPECT_DOUBLE_EQ(c.constraints.blade_pitch_max_rad, 0.3948);
  EXPECT_DOUBLE_EQ(c.constraints.gen_speed_max_radps, 0.7850);
  EXPECT_DOUBLE_EQ(c.cost.fixed_charge_rate, 0.056);
  EXPECT_DOUBLE_EQ(c.platform.nominal_column_spacing_m, 51.75);
  EXPECT_EQ(c.objective.control_penalty, ControlPenalty::kDeviation);
}

TEST(StudyConfig, UnknownKeyNamesFileLineAndKey) {
  std::string path;
  const std::string edit = "  tip_radius_m: 120.97";
  EXPECT_TRUE(ThrowsWith(
      [&] { LoadEdited(edit, edit + "\n    tip_radius_typo: 1.0", &path); },
      "turbine.rotor.tip_radius_typo: unknown key"));
  EXPECT_TRUE(ThrowsWith(
      [&] { LoadEdited(edit, edit + "\n    tip_radius_typo: 1.0"); },
      "study.yaml:" + std::to_string(LineOf(DefaultText(), edit) + 1) + ":"));
}

TEST(StudyConfig, MissingKeyNamed) {
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("    hub_height_m: 150.0", "    # removed"); },
      "turbine.rotor: missing key 'hub_height_m'"));
}

TEST(StudyConfig, WrongTypeNamed) {
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("  draft_m: 20.0", "  draft_m: deep"); },
      "platform.draft_m: expected a number in (0, inf], got 'deep'"));
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("  nodes: 2500", "  nodes: 2500.5"); },
      "solver.nodes: expected an integer"));
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("environment:\n  gravity_mps2: 9.80665",
                      "environment: 3\nenv2:\n  gravity_mps2: 9.80665"); },
      "environment: expected a mapping"));
}

TEST(StudyConfig, OutOfRangeNamed) {
  std::string path;
  const std::string edit = "  generator_efficiency: 0.9655";
  EXPECT_TRUE(ThrowsWith(
      [&] { LoadEdited(edit, "  generator_efficiency: 1.5", &path); },
      "turbine.drivetrain.generator_efficiency: value 1.5 is out of range (0, 1]"));
  EXPECT_TRUE(ThrowsWith(
      [] {
        LoadEdited("column_spacing_m: {min: 36.0, max: 78.0, count: 7}",
                   "column_spacing_m: {min: 36.0, max: 30.0, count: 7}");
      },
      "plant_grid.column_spacing_m.max: must be greater than min"));
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("backend: ceres", "backend: osqp"); },
      "solver.backend: expected one of {ceres, ipopt}, got 'osqp'"));
  const std::string edit2 = "  control_penalty: deviation";
  EXPECT_TRUE(ThrowsWith(
      [&] { LoadEdited(edit2, "  control_penalty: relative"); },
      "study.yaml:" + std::to_string(LineOf(DefaultText(), edit2)) +
          ": objective.control_penalty: expected one of {deviation, absolute}, got 'relative'"));
  EXPECT_EQ(LoadEdited(edit2, "  control_penalty: absolute").objective.control_penalty,
            ControlPenalty::kAbsolute);
}

TEST(StudyConfig, ListErrorsNamed) {
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("wind_speeds_mps: [3, 4, 5,", "wind_speeds_mps: [3, 5, 4,"); },
      "linearization.wind_speeds_mps: must be strictly increasing"));
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("1010, 1011]", "1010]"); },
      "wind_cases.seeds: needs one seed per mean speed (11), got 10"));
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("mean_speeds_mps: [4, 6,", "mean_speeds_mps: [4, x,"); },
      "wind_cases.mean_speeds_mps[1]: expected a number"));
}

TEST(StudyConfig, SyntaxAndFileErrors) {
  EXPECT_TRUE(ThrowsWith([] { LoadStudyConfig("/nonexistent/study.yaml"); },
                         "/nonexistent/study.yaml: cannot open"));
  const std::string path = testing::TempDir("config") + "/bad.yaml";
  testing::WriteFile(path, "name: x\nturbine: [unclosed\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(path); }, "YAML syntax error"));
  testing::WriteFile(path, "- a list\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(path); },
                         "bad.yaml:1: expected a mapping at the top level"));
}

// What a study file has no use for is refused at its line before any value
// is read (yaml_section.h).
TEST(StudyConfig, AliasesAnchorsTagsAndSecondDocumentsRefused) {
  EXPECT_TRUE(ThrowsWith(
      [] { LoadEdited("  nodes: 2500", "  nodes: &n 2500\n  nodes_copy: *n"); },
      "YAML anchors (&name) are not accepted"));
  const std::string path = testing::TempDir("config") + "/structure.yaml";
  testing::WriteFile(path, "a: 1\nb: *x\n");
  // An alias without its anchor is a yaml-cpp syntax error; either way refused.
  EXPECT_THROW(LoadStudyConfig(path), InputError);
  const std::string text = DefaultText();
  testing::WriteFile(path, text + "---\nname: second\n");
  const int second = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(path); },
                         "structure.yaml:" + std::to_string(second) +
                             ": a second YAML document"));
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("  nodes: 2500", "  nodes: !!int 2500"); },
                         "YAML tags (tag:yaml.org,2002:int) are not accepted"));
}

// 10 levels of 10 aliases (9 KB) would expand to 10^10 nodes: refused at the
// first anchor without walking them (the duplicate-key walk used to hang).
TEST(StudyConfig, AliasBombRefusedQuickly) {
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) text += (j ? ", " : "") + prev;
    text += "]\n";
  }
  const std::string path = testing::TempDir("config") + "/bomb.yaml";
  testing::WriteFile(path, text);
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(path); }, "bomb.yaml:1: YAML anchors"));
}

// Integers are decimal: YAML 1.1's octal (0241 = 161) and hex are not read.
TEST(StudyConfig, IntegersAreDecimal) {
  EXPECT_EQ(LoadEdited("  nodes: 2500", "  nodes: 0241").solver.nodes, 241);
  EXPECT_EQ(LoadEdited("  nodes: 2500", "  nodes: +2500").solver.nodes, 2500);
  for (const char* bad : {"0x9c4", "0o4704", "2_500", "+", "25e2", "99999999999999999999"}) {
    EXPECT_TRUE(ThrowsWith([&] { LoadEdited("  nodes: 2500", std::string("  nodes: ") + bad); },
                           "solver.nodes: expected an integer"))
        << bad;
  }
}

TEST(StudyConfig, CrossFieldChecks) {
  EXPECT_TRUE(ThrowsWith(
      [] {
        LoadEdited("min_gen_speed_radps: 0.523598775",
                   "min_gen_speed_radps: 0.9");
      },
      "min_gen_speed_radps: must be below rated_gen_speed_radps"));
  // Bounds that would start after the horizon are never enforced.
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("bounds_start_s: 10.0", "bounds_start_s: 600"); },
                         "constraints.bounds_start_s: must be below wind_cases.horizon_s (600 s)"));
}

// Sizes are bounded before any work (issue 20): the limit is in the message.
TEST(StudyConfig, SizesBoundedBeforeWork) {
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("  nodes: 2500", "  nodes: 1000000"); },
                         "solver.nodes: value 1000000 is out of range [3, 100000]"));
  EXPECT_EQ(LoadEdited("  nodes: 2500", "  nodes: 100000").solver.nodes, kMaxSolverNodes);
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("horizon_s: 600.0", "horizon_s: 100000"); },
                         "wind_cases.time_step_s: horizon_s / time_step_s = 2e+06 samples, "
                         "more than the 1e+06"));
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("spacing_cost_factor: 1.0", "spacing_cost_factor: 1e308"); },
                         "cost.spacing_cost_factor: value 1e308 is out of range (0, 100]"));
}

// The peak-shaving table: the shipped one loads with its source's values
// (ROSCO's DISCON PS_BldPitchMin and rated_rotor_speed at 25 m/s, OpenFAST's
// SS2py.mat point at 10 m/s); interpolation is linear and held outside;
// every malformed line is named by file and line.
TEST(PeakShavingTable, ShippedTableAndInterpolation) {
  const PeakShavingTable& t = testing::DefaultConfig().schedule.peak_shaving;
  ASSERT_GE(t.wind_mps.size(), 2u);
  EXPECT_DOUBLE_EQ(t.wind_mps.front(), 3.0);   // PS_WindSpeeds(1)
  EXPECT_DOUBLE_EQ(t.wind_mps.back(), 25.0);   // PS_WindSpeeds(60)
  EXPECT_DOUBLE_EQ(t.MinBladePitch(25.0), 0.3013);    // PS_BldPitchMin(60)
  EXPECT_DOUBLE_EQ(t.MaxGenSpeed(25.0), 0.7916813478);  // ROSCO yaml rated
  EXPECT_NEAR(t.MinBladePitch(10.0), 0.04281, 1e-6);  // SS2py uop(3), 10 m/s
  EXPECT_NEAR(t.MaxGenSpeed(10.0), 0.6985, 1e-6);     // SS2py xop(5), 10 m/s
  EXPECT_DOUBLE_EQ(t.MinBladePitch(1.0), t.MinBladePitch(3.0));  // held
  EXPECT_DOUBLE_EQ(t.MaxGenSpeed(40.0), t.MaxGenSpeed(25.0));

  const std::string path = testing::TempDir("config") + "/ps.txt";
  testing::WriteFile(path, "# c\n\n4 0.1 0.5\n6 0.3 0.7  # end\n");
  const PeakShavingTable small = ReadPeakShavingTable(path);
  EXPECT_DOUBLE_EQ(small.MinBladePitch(4.5), 0.15);
  EXPECT_DOUBLE_EQ(small.MaxGenSpeed(5.0), 0.6);
  EXPECT_DOUBLE_EQ(small.MinBladePitch(7.0), 0.3);
  EXPECT_EQ(PeakShavingTable{}.MinBladePitch(5.0), -INFINITY);  // no table
  EXPECT_EQ(PeakShavingTable{}.MaxGenSpeed(5.0), INFINITY);

  struct Bad {
    std::string text, message;
  } bad[] = {
      {"4 0.1 0.5\n6 0.3\n", "ps.txt:2: expected three numbers"},
      {"4 0.1 0.5\n6 0.3 0.7 1\n", "ps.txt:2: expected three finite numbers"},
      {"4 0.1 0.5\n6 x 0.7\n", "ps.txt:2: expected three finite numbers"},
      {"4 0.1 0.5\n6 nan 0.7\n", "ps.txt:2: expected three finite numbers"},
      {"4 0.1 0.5\n4 0.3 0.7\n", "ps.txt:2: wind_mps must increase strictly"},
      {"0 0.1 0.5\n4 0.3 0.7\n", "ps.txt:1: wind_mps must be > 0"},
      {"4 2.0 0.5\n6 0.3 0.7\n", "ps.txt:1: min_blade_pitch_rad must be in"},
      {"4 0.1 0.5\n6 0.3 0\n", "ps.txt:2: max_gen_speed_radps must be > 0"},
      {"# only\n4 0.1 0.5\n", "needs at least two rows"},
  };
  for (const Bad& b : bad) {
    testing::WriteFile(path, b.text);
    EXPECT_TRUE(ThrowsWith([&] { ReadPeakShavingTable(path); }, b.message))
        << b.text;
  }
  EXPECT_TRUE(ThrowsWith([] { ReadPeakShavingTable("/nonexistent/ps.txt"); },
                         "/nonexistent/ps.txt: cannot read the peak-shaving table"));
  // The config names the key when the table is missing.
  EXPECT_TRUE(ThrowsWith(
      [] {
        LoadEdited("peak_shaving_table: iea15_peak_shaving.txt",
                   "peak_shaving_table: missing_table.txt");
      },
      "turbine.schedule.peak_shaving_table: "));
  EXPECT_TRUE(ThrowsWith(
      [] {
        LoadEdited("peak_shaving_table: iea15_peak_shaving.txt",
                   "peak_shaving_table: missing_table.txt");
      },
      "missing_table.txt: cannot read the peak-shaving table"));
  EXPECT_TRUE(ThrowsWith(
      [] {
        LoadEdited("    peak_shaving_table: iea15_peak_shaving.txt\n", "");
      },
      "peak_shaving_table'"));
}

// data/iea15_peak_shaving.txt is what scripts/make-peak-shaving-table.sh
// derives from the sources in ../shared/data (byte for byte); the tool's bad
// input is a one-line error naming the file, with exit status 2.
TEST(PeakShavingTable, ShippedTableIsTheToolsDerivation) {
  const std::string deck = "openfast-model/IEA-15-240-RWT-UMaineSemi/";
  FOWTCCD_REQUIRE_SHARED(discon, deck + "IEA-15-240-RWT-UMaineSemi_DISCON.IN");
  FOWTCCD_REQUIRE_SHARED(yaml, deck + "IEA-15-240-RWT-UMaineSemi_ROSCO.yaml");
  FOWTCCD_REQUIRE_SHARED(mat, "weis-lpv/SS2py.mat");
  const std::string tool = FOWTCCD_PEAK_SHAVING_TOOL_PATH;
  const std::string out = testing::TempDir("config") + "/derived.txt";
  const testing::CommandRun r = testing::RunCommand(
      tool + " --discon=" + discon + " --rosco-yaml=" + yaml + " --weis-mat=" + mat +
      " --out=" + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(testing::ReadFile(out),
            testing::ReadFile(DataDir() + "/iea15_peak_shaving.txt"));

  const std::string bad = testing::TempDir("config") + "/bad_DISCON.IN";
  testing::WriteFile(bad, "60   ! PS_BldPitchMin_N\n0.1 0.2  ! PS_WindSpeeds - x\n");
  const testing::CommandRun e = testing::RunCommand(
      tool + " --discon=" + bad + " --rosco-yaml=" + yaml + " --out=" + out + ".bad");
  EXPECT_EQ(e.code, 2) << e.out;
  EXPECT_NE(e.out.find(bad + ": no entry PS_BldPitchMin"), std::string::npos) << e.out;
  EXPECT_FALSE(std::filesystem::exists(out + ".bad"));
  const testing::CommandRun m = testing::RunCommand(tool + " --out=" + out);
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_NE(m.out.find("--discon, --rosco-yaml and --out are required"), std::string::npos)
      << m.out;
}

// Keys that nothing reads are not accepted: a config still holding one gets
// the unknown-key error with its file and line.
TEST(StudyConfig, UnusedKeysAreUnknown) {
  struct Case {
    std::string anchor, added, key;
  } cases[] = {
      {"  backend: ceres", "  max_iterations: 500", "solver.max_iterations"},
      {"  backend: ceres", "  tolerance: 1.0e-8", "solver.tolerance"},
      {"  pitch_stiffness_nominal_Nmprad: 2.6e8", "  fairlead_depth_m: 14.0",
       "mooring.fairlead_depth_m"},
      {"  water_density_kgpm3: 1025.0", "  water_depth_m: 200.0",
       "environment.water_depth_m"},
  };
  for (const Case& c : cases) {
    const std::string line = std::to_string(LineOf(DefaultText(), c.anchor) + 1);
    EXPECT_TRUE(ThrowsWith([&] { LoadEdited(c.anchor, c.anchor + "\n" + c.added); },
                           "study.yaml:" + line + ":"))
        << c.key;
    EXPECT_TRUE(ThrowsWith([&] { LoadEdited(c.anchor, c.anchor + "\n" + c.added); },
                           c.key + ": unknown key"))
        << c.key;
  }
}

// The bounds and weights of Problem (OC) come from the config alone.
TEST(StudyConfig, OcpOptionsAreTheConfigValues) {
  const StudyConfig& c = testing::DefaultConfig();
  const OcpOptions o = OcpOptionsFromConfig(c);
  std::string err;
  EXPECT_TRUE(o.IsValid(&err)) << err;
  EXPECT_EQ(o.omega_max_radps, c.constraints.gen_speed_max_radps);
  EXPECT_DOUBLE_EQ(o.theta_max_rad, c.constraints.platform_pitch_max_deg * M_PI / 180);
  EXPECT_EQ(o.torque_max_Nm, c.constraints.gen_torque_max_Nm);
  EXPECT_EQ(o.pitch_max_rad, c.constraints.blade_pitch_max_rad);
  EXPECT_EQ(o.bounds_start_s, c.constraints.bounds_start_s);
  EXPECT_EQ(o.power_weight, c.objective.power_weight);
  EXPECT_EQ(o.torque_penalty, c.objective.torque_penalty);
  EXPECT_EQ(o.pitch_penalty, c.objective.pitch_penalty);
  EXPECT_EQ(o.platform_pitch_penalty, c.objective.platform_pitch_penalty);
  EXPECT_EQ(o.gen_efficiency, c.drivetrain.generator_efficiency);
  ASSERT_EQ(o.output_bounds.size(), 2u);
  EXPECT_EQ(o.output_bounds[0].name, "twr_bs_fxt_N");
  EXPECT_EQ(o.output_bounds[0].max, c.constraints.tower_base_shear_max_N);
  EXPECT_EQ(o.output_bounds[1].name, "twr_bs_mxt_Nm");
  EXPECT_EQ(o.output_bounds[1].max, c.constraints.tower_base_ss_moment_max_Nm);

  const OcpOptions given = OcpOptionsFromConfig(c, 4.0, 0.7);
  EXPECT_DOUBLE_EQ(given.theta_max_rad, 4.0 * M_PI / 180);
  EXPECT_EQ(given.omega_max_radps, 0.7);
  EXPECT_FALSE(OcpOptionsFromConfig(c, std::nullopt, 0.0).IsValid(nullptr));
}

// --- base: inheritance (core/config/yaml_section.h) ---

// Whether two YAML trees hold the same values: mappings as unordered sets of
// keys, lists in order, scalars as written.
::testing::AssertionResult SameTree(const YAML::Node& a, const YAML::Node& b,
                                    const std::string& path = "") {
  if (a.Type() != b.Type()) return ::testing::AssertionFailure() << path << ": types differ";
  if (a.IsScalar() && a.Scalar() != b.Scalar()) {
    return ::testing::AssertionFailure() << path << ": " << a.Scalar() << " vs " << b.Scalar();
  }
  if (a.IsSequence() || a.IsMap()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << path << ": sizes differ";
  }
  if (a.IsSequence()) {
    for (size_t i = 0; i < a.size(); ++i) {
      auto r = SameTree(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!r) return r;
    }
  }
  if (a.IsMap()) {
    for (const auto& kv : a) {
      const std::string k = kv.first.Scalar();
      if (!b[k]) return ::testing::AssertionFailure() << path << "." << k << ": only in one";
      auto r = SameTree(kv.second, b[k], path + "." + k);
      if (!r) return r;
    }
  }
  return ::testing::AssertionSuccess();
}

// A base study (the default text, `edits` applied) with its two tables in
// dir/base/, and a variant folder dir/variant/ beside it without tables.
struct Chain {
  std::string dir, base, variant_dir;
  std::string base_text;
};
Chain MakeChain(const std::string& tag,
                const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  Chain c;
  c.dir = testing::TempDir(tag);
  fs::create_directories(c.dir + "/base");
  fs::create_directories(c.dir + "/variant");
  for (const char* t :
       {"iea15_rotor_performance.txt", "iea15_peak_shaving.txt", "paper_capital_cost.txt"}) {
    fs::copy_file(DataDir() + "/" + t, c.dir + "/base/" + t);
  }
  c.base_text = testing::Edited(DefaultText(), edits);
  c.base = c.dir + "/base/study.yaml";
  testing::WriteFile(c.base, c.base_text);
  c.variant_dir = c.dir + "/variant";
  return c;
}

std::string WriteVariant(const Chain& c, const std::string& text,
                         const std::string& name = "v.yaml") {
  const std::string path = c.variant_dir + "/" + name;
  testing::WriteFile(path, text);
  return path;
}

const char* kVariant =
    "schema_version: 1\n"
    "base: ../base/study.yaml\n"
    "solver:\n"
    "  nodes: 241\n"
    "linearization:\n"
    "  wind_speeds_mps: [3, 11, 25]\n";

// A variant overriding one scalar and one list is the base with exactly
// those two changed (the merged tree equals the edited full copy's), and the
// base's relative table paths resolve against the base's folder although
// the variant is in another folder.
TEST(StudyInheritance, OverridesOneScalarAndOneListAndKeepsTheRest) {
  const Chain c = MakeChain("inherit");
  const std::string v = WriteVariant(c, kVariant);
  const std::string full = c.dir + "/base/full.yaml";
  testing::WriteFile(full, testing::Edited(c.base_text,
                                           {{"  nodes: 2500", "  nodes: 241"},
                                            {"wind_speeds_mps: [3, 4, 5, 6, 7, 8, 9, 10, 11, "
                                             "12, 13, 14, 15, 16, 17, 18, 19,\n"
                                             "                    20, 21, 22, 23, 24, 25]",
                                             "wind_speeds_mps: [3, 11, 25]"}}));
  EXPECT_TRUE(SameTree(YamlSection::LoadFile(v).Tree(), YamlSection::LoadFile(full).Tree()));
  EXPECT_FALSE(SameTree(YamlSection::LoadFile(v).Tree(), YamlSection::LoadFile(c.base).Tree()));
  // The store's key is the merged YAML's: the variant shares the full copy's.
  EXPECT_EQ(CanonicalSettingsText(v), CanonicalSettingsText(full));
  EXPECT_NE(CanonicalSettingsText(v), CanonicalSettingsText(c.base));

  const StudyConfig sv = LoadStudyConfig(v), sb = LoadStudyConfig(c.base);
  EXPECT_EQ(sv.solver.nodes, 241);
  EXPECT_EQ(sv.linearization.wind_speeds_mps, (std::vector<double>{3, 11, 25}));
  EXPECT_EQ(sb.solver.nodes, 2500);
  EXPECT_EQ(sv.solver.backend, sb.solver.backend);
  EXPECT_EQ(sv.wind_cases.seeds, sb.wind_cases.seeds);
  EXPECT_EQ(sv.constraints.gen_speed_max_radps, sb.constraints.gen_speed_max_radps);
  EXPECT_EQ(sv.cost.capital_model, sb.cost.capital_model);
  EXPECT_EQ(sv.cost.capital_table.capital_per_kW, sb.cost.capital_table.capital_per_kW);
  EXPECT_EQ(sv.name, sb.name);
  EXPECT_EQ(sv.source_file, v);
  // The tables are named in the base only: they resolve in dir/base/.
  EXPECT_EQ(fs::path(sv.rotor.performance_table).lexically_normal(),
            fs::path(c.dir + "/base/iea15_rotor_performance.txt").lexically_normal());
  EXPECT_EQ(fs::path(sv.cost.capital_table.path).lexically_normal(),
            fs::path(c.dir + "/base/paper_capital_cost.txt").lexically_normal());
  EXPECT_EQ(sv.schedule.peak_shaving.wind_mps, sb.schedule.peak_shaving.wind_mps);
  // One the variant names resolves in the variant's folder.
  fs::create_directories(c.variant_dir + "/tables");
  testing::WriteFile(c.variant_dir + "/tables/ps.txt", "4 0.1 0.5\n6 0.3 0.7\n");
  const std::string own = WriteVariant(
      c, std::string(kVariant) + "turbine:\n  schedule:\n    peak_shaving_table: tables/ps.txt\n",
      "own.yaml");
  const StudyConfig so = LoadStudyConfig(own);
  EXPECT_EQ(so.schedule.peak_shaving.wind_mps, (std::vector<double>{4, 6}));
  EXPECT_EQ(fs::path(so.rotor.performance_table).lexically_normal(),
            fs::path(c.dir + "/base/iea15_rotor_performance.txt").lexically_normal());
}

// Bases chain; the nearest file wins.
TEST(StudyInheritance, BasesChain) {
  const Chain c = MakeChain("inherit_chain");
  WriteVariant(c, kVariant, "middle.yaml");
  const std::string top = WriteVariant(
      c, "schema_version: 1\nbase: middle.yaml\nsolver:\n  backend: ipopt\n", "top.yaml");
  const StudyConfig s = LoadStudyConfig(top);
  EXPECT_EQ(s.solver.nodes, 241);  // from middle.yaml
  EXPECT_EQ(s.solver.backend, "ipopt");
  EXPECT_EQ(s.linearization.wind_speeds_mps.size(), 3u);
  EXPECT_EQ(s.wind_cases.mean_speeds_mps.size(), 11u);  // from the base
}

// `key: null` in a variant removes the inherited key: a variant switches the
// capital cost model without the other model's key; null for a key the base
// chain does not have is refused, naming the line.
TEST(StudyInheritance, NullRemovesAnInheritedKey) {
  const Chain c = MakeChain("inherit_null");
  const std::string v = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\ncost:\n  capital_model: steel_mass\n"
         "  capital_table: null\n  capital_at_min_plant_per_kw: 4740.7\n"
         "  capital_at_max_plant_per_kw: 5407.2\n");
  const StudyConfig s = LoadStudyConfig(v);
  EXPECT_EQ(s.cost.capital_model, CapitalModel::kSteelMass);
  EXPECT_EQ(s.cost.capital_at_max_plant_per_kw, 5407.2);
  EXPECT_TRUE(s.cost.capital_table.capital_per_kW.empty());
  // Without the null the base's table key is refused beside steel_mass.
  const std::string kept = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\ncost:\n  capital_model: steel_mass\n"
         "  capital_at_min_plant_per_kw: 4740.7\n  capital_at_max_plant_per_kw: 5407.2\n",
      "kept.yaml");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(kept); },
                         "cost.capital_table: only with capital_model: paper_table"));
  const std::string absent = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\ncost:\n  no_such_key: ~\n", "absent.yaml");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(absent); },
                         absent + ":4: cost.no_such_key: null removes an inherited key"));
}

// An error names the file and line the value was written in: the derived
// file's for its own values, the base's for inherited ones.
TEST(StudyInheritance, ErrorsNameTheFileTheValueWasWrittenIn) {
  const Chain c = MakeChain("inherit_errors");
  const std::string v = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\nsolver:\n  nodes: 1000000\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(v); },
                         v + ":4: solver.nodes: value 1000000 is out of range"));
  const std::string list = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\nwind_cases:\n  mean_speeds_mps:\n"
         "    [4, x, 8, 10, 12, 14, 16, 18, 20, 22, 24]\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(list); },
                         list + ":5: wind_cases.mean_speeds_mps[1]: expected a number"));
  // A cross-field rule broken by the derived value names it.
  const std::string cross = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\nturbine:\n  schedule:\n"
         "    min_gen_speed_radps: 0.9\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(cross); },
                         cross + ":5: turbine.schedule.min_gen_speed_radps: must be below"));
  const std::string unknown = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\nconstraints:\n  gen_speed_max_radps: 0.9\n"
         "  gen_speed_max_typo: 0.9\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(unknown); },
                         unknown + ":5: constraints.gen_speed_max_typo: unknown key"));
  const std::string top_unknown =
      WriteVariant(c, "schema_version: 1\nbase: ../base/study.yaml\nsolvers: {}\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(top_unknown); },
                         top_unknown + ":3: solvers: unknown key"));

  // A bad value the variant inherits names the base's line.
  const Chain bad = MakeChain("inherit_errors_base", {{"  nodes: 2500", "  nodes: 1000000"}});
  const std::string ok = WriteVariant(bad, kVariant);
  const std::string inherits = WriteVariant(
      bad, "schema_version: 1\nbase: ../base/study.yaml\nsolver:\n  backend: ipopt\n",
      "inherits.yaml");
  EXPECT_EQ(LoadStudyConfig(ok).solver.nodes, 241);  // overridden: no error
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(inherits); },
                         bad.base + ":" + std::to_string(LineOf(bad.base_text, "  nodes: 1000000")) +
                             ": solver.nodes: value 1000000 is out of range"));
  const Chain typo = MakeChain("inherit_errors_typo",
                               {{"  backend: ceres", "  backend: ceres\n  backend_typo: 1"}});
  const std::string v2 = WriteVariant(typo, kVariant);
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(v2); },
                         typo.base + ":" +
                             std::to_string(LineOf(typo.base_text, "  backend_typo")) +
                             ": solver.backend_typo: unknown key"));
  // A missing key names the mapping where it should be.
  const Chain missing = MakeChain("inherit_errors_missing", {{"  backend: ceres\n", ""}});
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(WriteVariant(missing, kVariant)); },
                         "solver: missing key 'backend'"));
}

// The strict rules hold in every file of a chain; bases that cannot be read
// or close a cycle, and schema versions that differ, are refused.
TEST(StudyInheritance, RefusesBadChains) {
  const Chain c = MakeChain("inherit_refused");
  const std::string dup = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\nsolver:\n  nodes: 241\n  nodes: 242\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(dup); },
                         dup + ":5: solver.nodes: key given twice"));
  const std::string anchor = WriteVariant(
      c, "schema_version: 1\nbase: ../base/study.yaml\nsolver:\n  nodes: &n 241\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(anchor); }, anchor + ":4: YAML anchors"));
  const std::string gone = WriteVariant(c, "schema_version: 1\nbase: nowhere.yaml\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(gone); },
                         gone + ":2: base: cannot open the base study file"));
  const std::string list = WriteVariant(c, "schema_version: 1\nbase: [a.yaml]\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(list); },
                         list + ":2: base: expected the file name"));
  // Cycles, of one file and of two.
  const std::string self = WriteVariant(c, "schema_version: 1\nbase: self.yaml\n", "self.yaml");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(self); },
                         self + ":2: base: the chain of bases is a cycle: " + self + " -> "));
  const std::string a = WriteVariant(c, "schema_version: 1\nbase: b.yaml\n", "a.yaml");
  const std::string b = WriteVariant(c, "schema_version: 1\nbase: a.yaml\n", "b.yaml");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(a); },
                         "base: the chain of bases is a cycle: " + a + " -> " + b + " -> "));
  // schema_version: in every file, the same.
  const std::string none = WriteVariant(c, "base: ../base/study.yaml\nsolver:\n  nodes: 241\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(none); },
                         none + ":1: top level: missing key 'schema_version'"));
  const std::string two = WriteVariant(c, "schema_version: 2\nbase: ../base/study.yaml\n");
  EXPECT_TRUE(ThrowsWith([&] { LoadStudyConfig(two); },
                         two + ":1: schema_version: 2 differs from the base's 1 (" + c.base +
                             ":" + std::to_string(LineOf(c.base_text, "schema_version")) + ")"));
}

// The results store's key is computed on the merged YAML: the shipped
// paper-pipeline variant and a full copy with the same values (another
// folder, its own copies of the tables) have one key, and it is not the
// default's.
TEST(StudyInheritance, PaperPipelineKeyIsThatOfTheEquivalentFullFile) {
  const std::string variant = DataDir() + "/paper-pipeline.yaml";
  const std::string dir = testing::TempDir("inherit_key");
  for (const char* t :
       {"iea15_rotor_performance.txt", "iea15_peak_shaving.txt", "paper_capital_cost.txt"}) {
    fs::copy_file(DataDir() + "/" + t, dir + "/" + t);
  }
  const std::string full = dir + "/full.yaml";
  testing::WriteFile(full, testing::Edited(DefaultText(),
                                           {{"name: IEA-15MW on VolturnUS-S (fowtccd default)",
                                             "name: a full copy"},
                                            {"hydrostatics: geometric", "hydrostatics: nominal"},
                                            {"gen_speed_max_radps: 0.7850",
                                             "gen_speed_max_radps: 0.9424"},
                                            {"output_bounds: true", "output_bounds: false"}}));
  EXPECT_EQ(CanonicalSettingsText(variant), CanonicalSettingsText(full));
  EXPECT_NE(CanonicalSettingsText(variant), CanonicalSettingsText(DefaultConfigPath()));
  const std::string key = CanonicalSettingsText(variant);
  EXPECT_EQ(key.find("\nbase:"), std::string::npos) << key;
  EXPECT_NE(key.rfind("base:", 0), 0u) << key;

  const StudyConfig p = LoadStudyConfig(variant);
  EXPECT_EQ(p.platform.hydrostatics, Hydrostatics::kNominal);
  EXPECT_EQ(p.constraints.gen_speed_max_radps, 0.9424);
  EXPECT_FALSE(p.constraints.output_bounds);
  EXPECT_TRUE(OcpOptionsFromConfig(p).output_bounds.empty());
  EXPECT_EQ(p.rotor.performance_table, testing::DefaultConfig().rotor.performance_table);
  EXPECT_EQ(p.name, "IEA-15MW on VolturnUS-S (the paper authors' pipeline)");
  // The cost section is the base's.
  EXPECT_EQ(p.cost.capital_model, testing::DefaultConfig().cost.capital_model);
  EXPECT_EQ(p.cost.capital_table.path, testing::DefaultConfig().cost.capital_table.path);
}

// platform.hydrostatics is a required choice, geometric in the default
// file, whose WAMIT stiffness is 2.182173e5 m^4 x rho g with its rho and g.
TEST(StudyConfig, HydrostaticsSwitch) {
  const StudyConfig& c = testing::DefaultConfig();
  EXPECT_EQ(c.platform.hydrostatics, Hydrostatics::kGeometric);
  EXPECT_NEAR(c.platform.wamit_hydrostatic_pitch_stiffness_Nmprad,
              2.182173e5 * c.environment.water_density_kgpm3 * c.environment.gravity_mps2,
              1e3);
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("  hydrostatics: geometric", "  hydrostatics: wamit"); },
                         "platform.hydrostatics: expected one of {geometric, nominal}"));
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("  hydrostatics: geometric\n", ""); },
                         "platform: missing key 'hydrostatics'"));
  EXPECT_EQ(LoadEdited("  hydrostatics: geometric", "  hydrostatics: nominal").platform.hydrostatics,
            Hydrostatics::kNominal);
}

// constraints.output_bounds is a required boolean, true in the default file;
// false: Problem (OC) has no output bound.
TEST(StudyConfig, OutputBoundsSwitch) {
  EXPECT_TRUE(testing::DefaultConfig().constraints.output_bounds);
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("output_bounds: true", "output_bounds: off2"); },
                         "constraints.output_bounds: expected true or false"));
  EXPECT_TRUE(ThrowsWith([] { LoadEdited("  output_bounds: true\n", ""); },
                         "constraints: missing key 'output_bounds'"));
  StudyConfig c = LoadEdited("output_bounds: true", "output_bounds: false");
  EXPECT_FALSE(c.constraints.output_bounds);
  const OcpOptions o = OcpOptionsFromConfig(c);
  EXPECT_TRUE(o.output_bounds.empty());
  EXPECT_TRUE(o.IsValid(nullptr));
}

// OcpOptions has no values of its own: every member left unset is invalid.
TEST(StudyConfig, UnsetOcpOptionIsInvalid) {
  EXPECT_FALSE(OcpOptions{}.IsValid(nullptr));
  const OcpOptions good = OcpOptionsFromConfig(testing::DefaultConfig());
  for (double OcpOptions::*m :
       {&OcpOptions::omega_max_radps, &OcpOptions::theta_max_rad, &OcpOptions::torque_max_Nm,
        &OcpOptions::pitch_max_rad, &OcpOptions::power_weight, &OcpOptions::torque_penalty,
        &OcpOptions::pitch_penalty, &OcpOptions::platform_pitch_penalty,
        &OcpOptions::gen_efficiency, &OcpOptions::bounds_start_s}) {
    OcpOptions o = good;
    o.*m = OcpOptions::kUnset;
    EXPECT_FALSE(o.IsValid(nullptr));
  }
  OcpOptions o = good;
  o.control_penalty.reset();
  EXPECT_FALSE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace fowtccd
