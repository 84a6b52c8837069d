// The input readers (.lin, the study YAML, .wnd) under mutated real inputs,
// as a careless user or a damaged file would give them: lines deleted,
// duplicated or swapped, a column dropped, a number replaced by inf, -inf,
// nan, an overflow or text, the file truncated, bytes flipped. Every reader
// must either return a result whose numbers are all finite or throw
// InputError; any other exception (or a crash) fails. The mutations are
// seeded, so a failure names a reproducible case. A few mutations that are
// known to be wrong inputs must be rejected with file:line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "core/config/study_config.h"
#include "core/io/openfast_lin.h"
#include "core/util/error.h"
#include "core/util/paths.h"
#include "core/util/text.h"
#include "core/wind/wind_series.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    const size_t nl = text.find('\n', start);
    const size_t end = nl == std::string::npos ? text.size() : nl;
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// [begin, end) of each blank-separated token of `line`.
std::vector<std::pair<size_t, size_t>> Tokens(const std::string& line) {
  std::vector<std::pair<size_t, size_t>> t;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t b = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > b) t.emplace_back(b, i);
  }
  return t;
}

bool IsNumberToken(const std::string& s) {
  double x;
  std::string t = s;
  while (!t.empty() && (t.back() == ',' || t.back() == ']')) t.pop_back();
  return ParseDouble(t, &x);
}

enum class Kind { kDelete, kDuplicate, kSwap, kDropColumn, kBadValue, kTruncate, kFlip, kNone };

// What a mutation did: `line` is the original text of the line it changed.
struct Mutation {
  Kind kind = Kind::kNone;
  std::string line;
};

// One seeded mutation of `text`; `what` describes it (for failure messages).
std::string Mutate(const std::string& text, std::mt19937& rng, std::string* what,
                   Mutation* m) {
  static const char* kBad[] = {"inf", "-inf", "nan", "NaN", "1e999", "-1e999",
                               "abc", "*****", "1.2.3", "+", "1e", ".inf"};
  auto pick = [&rng](size_t n) { return static_cast<size_t>(rng() % n); };
  std::vector<std::string> lines = SplitLines(text);
  if (lines.empty()) return text;
  const size_t k = pick(lines.size());
  const std::string at = "line " + std::to_string(k + 1);
  m->line = lines[k];
  switch (rng() % 8) {
    case 0:
      *what = "delete " + at;
      m->kind = Kind::kDelete;
      lines.erase(lines.begin() + k);
      return JoinLines(lines);
    case 1:
      *what = "duplicate " + at;
      m->kind = Kind::kDuplicate;
      lines.insert(lines.begin() + k, lines[k]);
      return JoinLines(lines);
    case 2: {
      const size_t j = pick(lines.size());
      *what = "swap " + at + " and line " + std::to_string(j + 1);
      m->kind = Kind::kSwap;
      std::swap(lines[k], lines[j]);
      return JoinLines(lines);
    }
    case 3: {  // drop one column of a row
      const auto t = Tokens(lines[k]);
      if (t.empty()) break;
      const auto [b, e] = t[pick(t.size())];
      *what = "drop column '" + lines[k].substr(b, e - b) + "' of " + at;
      m->kind = Kind::kDropColumn;
      lines[k].erase(b, e - b);
      return JoinLines(lines);
    }
    case 4:
    case 5: {  // replace a token (a number, mostly) with a bad value
      const auto t = Tokens(lines[k]);
      if (t.empty()) break;
      std::vector<std::pair<size_t, size_t>> numbers;
      for (const auto& p : t) {
        if (IsNumberToken(lines[k].substr(p.first, p.second - p.first))) numbers.push_back(p);
      }
      const auto& use = !numbers.empty() && rng() % 4 != 0 ? numbers : t;
      const auto [b, e] = use[pick(use.size())];
      const std::string bad = kBad[pick(std::size(kBad))];
      *what = "replace '" + lines[k].substr(b, e - b) + "' by '" + bad + "' on " + at;
      m->kind = Kind::kBadValue;
      lines[k].replace(b, e - b, bad);
      return JoinLines(lines);
    }
    case 6: {
      const size_t n = pick(text.size());
      *what = "truncate at byte " + std::to_string(n);
      m->kind = Kind::kTruncate;
      return text.substr(0, n);
    }
    default: {
      std::string s = text;
      const size_t n = pick(s.size());
      const int flip = 1 + static_cast<int>(pick(255));
      *what = "xor byte " + std::to_string(n) + " with " + std::to_string(flip);
      m->kind = Kind::kFlip;
      s[n] = static_cast<char>(s[n] ^ flip);
      return s;
    }
  }
  *what = "no change (blank " + at + ")";
  m->kind = Kind::kNone;
  return text;
}

// Runs `read` on `cases` seeded mutations of `text` written to `path`.
// `read` returns whether every number of its result is finite;
// `must_reject(m)` says the mutation is a known-wrong input (InputError).
template <class Read, class MustReject>
void RunMutations(const std::string& text, const std::string& path, int cases,
                  uint32_t seed, Read read, MustReject must_reject) {
  std::mt19937 rng(seed);
  int rejected = 0, required = 0;
  for (int i = 0; i < cases; ++i) {
    std::string what;
    Mutation m;
    const std::string mutated = Mutate(text, rng, &what, &m);
    const bool must = must_reject(m);
    required += must;
    testing::WriteFile(path, mutated);
    const std::string label = path + ", mutation " + std::to_string(i) + " (" + what + ")";
    try {
      EXPECT_TRUE(read(path)) << label << ": accepted with a non-finite number";
      EXPECT_FALSE(must) << label << ": accepted";
    } catch (const InputError& e) {
      ++rejected;
      // The message names the file (and it is one line).
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << label << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << label << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << label << ": threw " << typeid(e).name() << " '" << e.what()
                    << "' instead of InputError";
    } catch (...) {
      ADD_FAILURE() << label << ": threw a non-standard exception";
    }
  }
  // Most mutations break the file: a reader that rejects nothing is broken.
  EXPECT_GT(rejected, cases / 4) << path;
  ::testing::Test::RecordProperty(fs::path(path).filename().string() + "_rejected", rejected);
  ::testing::Test::RecordProperty(fs::path(path).filename().string() + "_must_reject", required);
}

bool Finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

bool LinFinite(const LinFile& f) {
  bool ok = std::isfinite(f.rotor_speed_radps) && std::isfinite(f.azimuth_rad) &&
            std::isfinite(f.wind_speed_mps) && Finite(f.A) && Finite(f.B) &&
            Finite(f.C) && Finite(f.D);
  for (const auto* t : {&f.states, &f.inputs, &f.outputs}) {
    for (const LinEntry& e : *t) ok = ok && std::isfinite(e.op);
  }
  return ok;
}

// Every field of a config block that holds only doubles.
template <class T>
bool AllDoublesFinite(const T& block) {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(double) == 0);
  double v[sizeof(T) / sizeof(double)];
  std::memcpy(v, &block, sizeof(T));
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

bool ConfigFinite(const StudyConfig& c) {
  bool ok = AllDoublesFinite(c.environment) && AllDoublesFinite(c.drivetrain) &&
            AllDoublesFinite(c.rna) &&
            AllDoublesFinite(c.tower) && AllDoublesFinite(c.platform) &&
            AllDoublesFinite(c.mooring) && AllDoublesFinite(c.constraints);
  const ScheduleConfig& d = c.schedule;  // holds the peak-shaving table too
  for (double x : {d.rated_power_W, d.rated_gen_speed_radps, d.min_gen_speed_radps,
                   d.optimal_tsr, d.fine_pitch_rad, d.max_pitch_rad, d.cut_in_wind_mps,
                   d.cut_out_wind_mps}) {
    ok = ok && std::isfinite(x);
  }
  for (const auto* column : {&d.peak_shaving.wind_mps, &d.peak_shaving.min_blade_pitch_rad,
                             &d.peak_shaving.max_gen_speed_radps}) {
    for (double x : *column) ok = ok && std::isfinite(x);
  }
  const ObjectiveConfig& j = c.objective;  // may hold enums besides its doubles
  for (double x : {j.power_weight, j.torque_penalty, j.pitch_penalty, j.platform_pitch_penalty}) {
    ok = ok && std::isfinite(x);
  }
  const CostConfig& k = c.cost;  // holds an enum besides its doubles
  for (double x : {k.fixed_charge_rate, k.wake_loss_factor, k.opex_per_kw_yr,
                   k.capital_at_min_plant_per_kw, k.capital_at_max_plant_per_kw,
                   k.spacing_cost_factor, k.diameter_cost_factor, k.weibull_shape,
                   k.weibull_scale_mps}) {
    ok = ok && std::isfinite(x);
  }
  ok = ok && std::isfinite(c.rotor.tip_radius_m) && std::isfinite(c.rotor.hub_height_m) &&
       std::isfinite(c.rotor.shaft_tilt_deg) && std::isfinite(c.rotor.rotor_inertia_kgm2);
  for (const AxisGrid* g : {&c.plant_grid.column_spacing_m, &c.plant_grid.column_diameter_m}) {
    ok = ok && std::isfinite(g->min) && std::isfinite(g->max);
  }
  for (const auto* v : {&c.linearization.wind_speeds_mps, &c.wind_cases.mean_speeds_mps}) {
    for (double x : *v) ok = ok && std::isfinite(x);
  }
  ok = ok && std::isfinite(c.wind_cases.horizon_s) && std::isfinite(c.wind_cases.time_step_s) &&
       std::isfinite(c.wind_cases.turbulence_reference_intensity) &&
       std::isfinite(c.wind_cases.turbulence_scale_parameter_m);
  return ok;
}

bool WindFinite(const WindSeries& w) {
  bool ok = w.t_s.size() == w.speed_mps.size() && w.t_s.size() >= 2;
  for (size_t i = 0; ok && i < w.t_s.size(); ++i) {
    ok = std::isfinite(w.t_s[i]) && std::isfinite(w.speed_mps[i]);
  }
  return ok;
}

// The shipped study, with the rotor table made absolute so a copy elsewhere
// still finds it.
std::string ShippedYaml() {
  std::string text = testing::ReadFile(DefaultConfigPath());
  const std::string key = "performance_table: iea15_rotor_performance.txt";
  const size_t t = text.find(key);
  EXPECT_NE(t, std::string::npos) << "test bug: rotor table line not found";
  if (t != std::string::npos) {
    text.replace(t, key.size(),
                 "performance_table: " + DataDir() + "/iea15_rotor_performance.txt");
  }
  const std::string ps_key = "peak_shaving_table: iea15_peak_shaving.txt";
  const size_t ps = text.find(ps_key);
  EXPECT_NE(ps, std::string::npos) << "test bug: peak-shaving table line not found";
  if (ps != std::string::npos) {
    text.replace(ps, ps_key.size(),
                 "peak_shaving_table: " + DataDir() + "/iea15_peak_shaving.txt");
  }
  const std::string cc_key = "capital_table: paper_capital_cost.txt";
  const size_t cc = text.find(cc_key);
  EXPECT_NE(cc, std::string::npos) << "test bug: capital table line not found";
  if (cc != std::string::npos) {
    text.replace(cc, cc_key.size(), "capital_table: " + DataDir() + "/paper_capital_cost.txt");
  }
  return text;
}

int LineNumberOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << needle << "' not found";
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// A .wnd data row (not blank, not a comment): every token is a number.
bool IsWndDataRow(const std::string& line) {
  const std::string_view t = TrimBlanks(line);
  return !t.empty() && t[0] != '!' && t[0] != '#';
}

// A wind row that lost a column or got a non-number must be rejected.
bool WndMustReject(const Mutation& m) {
  return (m.kind == Kind::kDropColumn || m.kind == Kind::kBadValue) &&
         IsWndDataRow(m.line);
}

// A `key: ...` line of a YAML mapping given twice must be rejected.
bool YamlMustReject(const Mutation& m) {
  if (m.kind != Kind::kDuplicate) return false;
  const std::string_view t = TrimBlanks(m.line);
  size_t i = 0;
  while (i < t.size() && (std::isalnum(static_cast<unsigned char>(t[i])) || t[i] == '_')) ++i;
  return i > 0 && i < t.size() && t[i] == ':';
}

// In a .lin file the lines made only of numbers are the rows of A, B, C, D
// (tables and header lines carry text): one that lost an entry or got a
// non-number must be rejected.
bool LinMustReject(const Mutation& m) {
  if (m.kind != Kind::kDropColumn && m.kind != Kind::kBadValue) return false;
  const auto t = Tokens(m.line);
  if (t.empty()) return false;
  for (const auto& [b, e] : t) {
    double x;
    if (!ParseDouble(std::string_view(m.line).substr(b, e - b), &x)) return false;
  }
  return true;
}

TEST(ReaderMutation, LinFilesGiveFiniteResultsOrInputError) {
  FOWTCCD_REQUIRE_SHARED(a, "openfast-lin/iea15-umainesemi/lin_06.1.lin");
  FOWTCCD_REQUIRE_SHARED(b, "openfast-lin/iea15-umainesemi/lin_09.7.lin");
  const std::string dir = testing::TempDir("mutlin");
  int seed = 1;
  for (const std::string& src : {a, b}) {
    RunMutations(testing::ReadFile(src), dir + "/" + fs::path(src).filename().string(),
                 80, 1000 + seed++,
                 [](const std::string& p) { return LinFinite(ReadLinFile(p)); },
                 LinMustReject);
  }
}

TEST(ReaderMutation, StudyYamlGivesFiniteResultsOrInputError) {
  const std::string dir = testing::TempDir("mutyaml");
  RunMutations(ShippedYaml(), dir + "/study.yaml", 160, 2000,
               [](const std::string& p) { return ConfigFinite(LoadStudyConfig(p)); },
               YamlMustReject);
}

// A data row of the peak-shaving table (not blank, not a comment) that lost
// a column or got a non-number must be rejected.
bool PeakShavingMustReject(const Mutation& m) {
  const std::string_view t = TrimBlanks(m.line);
  return (m.kind == Kind::kDropColumn || m.kind == Kind::kBadValue) && !t.empty() &&
         t[0] != '#';
}

TEST(ReaderMutation, PeakShavingTableGivesFiniteResultsOrInputError) {
  const std::string dir = testing::TempDir("mutps");
  RunMutations(testing::ReadFile(DataDir() + "/iea15_peak_shaving.txt"),
               dir + "/iea15_peak_shaving.txt", 120, 4000,
               [](const std::string& p) {
                 const PeakShavingTable t = ReadPeakShavingTable(p);
                 bool ok = true;
                 for (const auto* c : {&t.wind_mps, &t.min_blade_pitch_rad,
                                       &t.max_gen_speed_radps}) {
                   for (double x : *c) ok = ok && std::isfinite(x);
                 }
                 return ok;
               },
               PeakShavingMustReject);
}

TEST(ReaderMutation, WndFilesGiveFiniteResultsOrInputError) {
  FOWTCCD_REQUIRE_SHARED(step, "wind/long_step_wind.wnd");
  const std::string dir = testing::TempDir("mutwnd");
  auto read = [](const std::string& p) { return WindFinite(ReadWndFile(p)); };
  RunMutations(testing::ReadFile(step), dir + "/step.wnd", 100, 3000, read, WndMustReject);
  FOWTCCD_REQUIRE_SHARED(gust, "wind/NL_Turb.wnd");
  // Its header and first 150 rows (the file has 37,000).
  const std::vector<std::string> lines = SplitLines(testing::ReadFile(gust));
  const std::string head =
      JoinLines(std::vector<std::string>(lines.begin(), lines.begin() + 160));
  RunMutations(head, dir + "/gust.wnd", 100, 3001, read, WndMustReject);
}

// The row `779.0  0.00 0.00 ...` with its speed missing is not a 0 m/s wind
// inside a 16 m/s series.
TEST(ReaderMutation, WndRowWithAMissingColumnIsRejected) {
  FOWTCCD_REQUIRE_SHARED(step, "wind/long_step_wind.wnd");
  std::vector<std::string> lines = SplitLines(testing::ReadFile(step));
  size_t row = 0, first = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!lines[i].empty() && lines[i][0] != '!' && first == 0) first = i + 1;
    if (lines[i].rfind("779.0", 0) == 0) row = i;
  }
  ASSERT_GT(row, 0u) << "test bug: no row at t = 779 s";
  const auto t = Tokens(lines[row]);
  ASSERT_EQ(t.size(), 8u);
  ASSERT_EQ(lines[row].substr(t[1].first, t[1].second - t[1].first), "16.00");
  lines[row].erase(t[1].first, t[1].second - t[1].first);
  const std::string path = testing::TempDir("mutwnd") + "/step.wnd";
  testing::WriteFile(path, JoinLines(lines));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { ReadWndFile(path); },
      path + ":" + std::to_string(row + 1) + ": expected 8 columns (as on line " +
          std::to_string(first) + "), got 7"));
}

TEST(ReaderMutation, WndNonFiniteOrTextInAnUnusedColumnIsRejected) {
  FOWTCCD_REQUIRE_SHARED(gust, "wind/NL_Turb.wnd");
  const std::vector<std::string> all = SplitLines(testing::ReadFile(gust));
  const std::string dir = testing::TempDir("mutwnd");
  for (const char* bad : {"inf", "-inf", "nan", "gusty"}) {
    std::vector<std::string> lines(all.begin(), all.begin() + 40);
    const size_t row = 30;  // a data row
    const auto t = Tokens(lines[row]);
    ASSERT_EQ(t.size(), 9u);
    lines[row].replace(t[6].first, t[6].second - t[6].first, bad);  // column 7
    const std::string path = dir + "/gust.wnd";
    testing::WriteFile(path, JoinLines(lines));
    EXPECT_TRUE(testing::ThrowsWith([&] { ReadWndFile(path); },
                                    path + ":31: column 7: expected a finite number, got '" +
                                        bad + "'"));
  }
}

TEST(ReaderMutation, YamlKeyGivenTwiceIsRejected) {
  const std::string text = ShippedYaml();
  const std::string key = "  draft_m: 20.0";
  const int line = LineNumberOf(text, key);
  std::string twice = text;
  twice.insert(text.find(key), "  draft_m: 25.0\n");  // the value that would win
  const std::string path = testing::TempDir("mutyaml") + "/study.yaml";
  testing::WriteFile(path, twice);
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { LoadStudyConfig(path); },
      path + ":" + std::to_string(line + 1) + ": platform.draft_m: key given twice (first on line " +
          std::to_string(line) + ")"));
  // Top level, and inside a list of mappings.
  testing::WriteFile(path, "a: 1\nb:\n  c: [{k: 1}, {k: 2, k: 3}]\na: 2\n");
  EXPECT_TRUE(testing::ThrowsWith([&] { LoadStudyConfig(path); },
                                  path + ":3: b.c[1].k: key given twice"));
  testing::WriteFile(path, "a: 1\nb: 2\na: 2\n");
  EXPECT_TRUE(testing::ThrowsWith([&] { LoadStudyConfig(path); },
                                  path + ":3: a: key given twice (first on line 1)"));
}

}  // namespace
}  // namespace fowtccd
