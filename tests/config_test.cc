// Study configuration: the default loads, and every kind of bad input is an
// error naming file, line and key.
#include "core/config/study_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "core/ocp/ocp_problem.h"
#include "core/util/paths.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

using testing::ThrowsWith;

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
