// The OpenFAST .lin reader: exact parsing of small synthetic files (new and
// old table layouts), every malformed-input message with its file:line,
// selection by prefix, azimuth averaging, truncation against
// residualization on a hand-computed system, unit conversion, folder
// grouping, and the IEA-15MW UMaine semisubmersible .lin set.
#include "core/io/openfast_lin.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "tests/test_util.h"

namespace fowtccd {
namespace {

using ::fowtccd::testing::TempDir;
using ::fowtccd::testing::ThrowsWith;
using ::fowtccd::testing::WriteFile;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRpm = kPi / 30.0;  // rpm -> rad/s
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------
// A synthetic deck, rendered in OpenFAST's layout.

struct Row {
  std::string op;  // as printed (may be a comma-separated triple)
  char frame;      // 'T' or 'F'
  int order;       // derivative order (printed only in the new layout)
  std::string description;
};

struct Deck {
  bool order_column = true;  // new layout; old files lack it
  bool wind_line = true;     // old files lack `Wind Speed:`
  bool inputs_table = true;
  std::string rotor_speed = "0.7917";
  std::string azimuth = "1.2500";
  std::string wind = "14.0000";
  std::vector<Row> states, inputs, outputs;
  Eigen::MatrixXd A, B, C, D;
};

// File order: pitch (kept), azimuth (deleted), an HD state (dropped),
// generator speed (kept). Inputs: wind, an orientation triple, torque.
// Outputs: generator speed (rpm), a kN channel, a decoy whose name extends
// TwrBsMxt, and TwrBsMxt (kN-m).
Deck Reduction() {
  Deck d;
  d.states = {
      {"5.000E-02", 'F', 2,
       "ED Platform pitch tilt rotation DOF (internal DOF index = DOF_P), rad"},
      {"4.700E+00", 'F', 2,
       "ED Variable speed generator DOF (internal DOF index = DOF_GeAz), rad"},
      {"1.000E-03", 'F', 1, "HD RdtnPtfmP1"},
      {"8.000E-01", 'F', 2,
       "ED First time derivative of Variable speed generator DOF (internal "
       "DOF index = DOF_GeAz), rad/s"},
  };
  d.inputs = {
      {"1.400E+01", 'F', 0,
       "IfW Extended input: horizontal wind speed (steady/uniform wind), m/s"},
      {"1.000E+00, 2.000E+00, 3.000E+00", 'T', 0,
       "SrvD Nacelle orientation, rad"},
      {"2.000E+07", 'F', 0, "ED Generator torque, Nm"},
  };
  d.outputs = {
      {"7.600E+00", 'F', 0, "ED GenSpeed, (rpm)"},
      {"3.000E+02", 'F', 0, "ED TwrBsFxt, (kN)"},
      {"-1.000E+00", 'F', 0, "ED TwrBsMxt2, (kN-m)"},
      {"2.000E+04", 'F', 0, "ED TwrBsMxt, (kN-m)"},
  };
  d.A.resize(4, 4);
  d.A << -1, 0, 2, 0.5,  //
      0, 0, 0, 1,        // azimuth rate = generator speed
      3, 0, -4, 1,       //
      0.25, 0, -2, -0.5;
  d.B.resize(4, 3);
  d.B << 0.1, 9, 0,  //
      0, 0, 0,       //
      1, 9, -2,      //
      0.5, 9, -1;
  d.C.resize(4, 4);
  d.C << 1, 0, 2, 3,  //
      5, 0, 5, 5,     //
      7, 7, 7, 7,     //
      2, 0, -1, 4;
  d.D.resize(4, 3);
  d.D << 0.5, 0, 1,  //
      6, 6, 6,       //
      7, 7, 7,       //
      1, 0, 3;
  return d;
}

// Keeps [generator speed, pitch], [torque, wind], [TwrBsMxt, GenSpeed]: all
// three in an order different from the file's.
LinSelection ReductionSelection() {
  LinSelection s;
  s.state_prefixes = {
      "ED First time derivative of Variable speed generator DOF",
      "ED Platform pitch tilt rotation DOF"};
  s.state_names = {"gen_speed_radps", "platform_pitch_rad"};
  s.input_prefixes = {"ED Generator torque",
                      "IfW Extended input: horizontal wind speed"};
  s.input_names = {"gen_torque_Nm", "wind_mps"};
  s.output_prefixes = {"ED TwrBsMxt", "ED GenSpeed"};
  s.output_names = {"twr_bs_mxt_Nm", "gen_speed_radps"};
  return s;
}

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

void RenderTable(std::ostringstream& o, const char* title, const char* col,
                 const Deck& d, const std::vector<Row>& rows) {
  o << title << "\n";
  o << "   " << col << " Operating Point                     Rotating Frame?"
    << (d.order_column ? " Derivative Order" : "") << " Description\n";
  o << "   ---------- ---------------                     ---------------"
    << (d.order_column ? " ----------------" : "") << " -----------\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    char index[32];
    std::snprintf(index, sizeof(index), "%11d", static_cast<int>(i) + 1);
    o << index << "    " << rows[i].op << "                                 "
      << rows[i].frame;
    if (d.order_column) o << "               " << rows[i].order;
    o << "         " << rows[i].description << "\n";
  }
  o << "\n";
}

void RenderBlock(std::ostringstream& o, const char* name,
                 const Eigen::MatrixXd& m) {
  o << name << ": " << m.rows() << " x " << m.cols() << "\n";
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) o << Format(" %19.12E", m(r, c));
    o << "\n";
  }
}

std::string Render(const Deck& d) {
  std::ostringstream o;
  o << "\nLinearized model: Predictions were generated on 01-Jan-2021 at "
       "00:00:00 using OpenFAST, compiled as a 64-bit application using "
       "double precision\n linked with  NWTC Subroutine Library; ElastoDyn; "
       "InflowWind\n\nDescription from the FAST input file: synthetic deck\n\n"
       "Simulation information:\n";
  o << "   Simulation time:                   600.0000 s\n";
  o << "   Rotor Speed:                         " << d.rotor_speed
    << " rad/s\n";
  o << "   Azimuth:                             " << d.azimuth << " rad\n";
  if (d.wind_line) {
    o << "   Wind Speed:                         " << d.wind << " m/s\n";
  }
  o << "   Number of continuous states:         " << d.states.size() << "\n";
  o << "   Number of discrete states:           0\n";
  o << "   Number of constraint states:         0\n";
  o << "   Number of inputs:                    " << d.inputs.size() << "\n";
  o << "   Number of outputs:                   " << d.outputs.size() << "\n";
  o << "   Jacobians included in this file?    No\n\n";
  RenderTable(o, "Order of continuous states:", "Row/Column", d, d.states);
  std::vector<Row> derivs = d.states;
  for (Row& r : derivs)
    r.description = "First time derivative of " + r.description;
  RenderTable(o, "Order of continuous state derivatives:", "Row/Column", d,
              derivs);
  if (d.inputs_table) {
    RenderTable(o, "Order of inputs:", "    Column", d, d.inputs);
  }
  RenderTable(o, "Order of outputs:", "       Row", d, d.outputs);
  o << "\nLinearized state matrices:\n\n";
  RenderBlock(o, "A", d.A);
  RenderBlock(o, "B", d.B);
  RenderBlock(o, "C", d.C);
  RenderBlock(o, "D", d.D);
  return o.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// 1-based number of the first line containing `needle` (0 if none).
int LineOf(const std::string& text, const std::string& needle) {
  const std::vector<std::string> l = Lines(text);
  for (size_t i = 0; i < l.size(); ++i) {
    if (l[i].find(needle) != std::string::npos) return static_cast<int>(i) + 1;
  }
  return 0;
}

// Text with line `number` (1-based) replaced, removed or duplicated.
std::string SetLine(const std::string& text, int number, const std::string& s) {
  std::vector<std::string> l = Lines(text);
  l.at(number - 1) = s;
  return Join(l);
}
std::string EraseLine(const std::string& text, int number) {
  std::vector<std::string> l = Lines(text);
  l.erase(l.begin() + (number - 1));
  return Join(l);
}
std::string DuplicateLine(const std::string& text, int number) {
  std::vector<std::string> l = Lines(text);
  l.insert(l.begin() + number, l.at(number - 1));
  return Join(l);
}
// The first `count` lines.
std::string Head(const std::string& text, int count) {
  std::vector<std::string> l = Lines(text);
  l.resize(count);
  return Join(l);
}

std::string Replace(std::string s, const std::string& from,
                    const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// A temporary folder, removed with its files at the end of the test.
class Files {
 public:
  Files() : dir_(TempDir("lin")) {}
  ~Files() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Files(const Files&) = delete;
  Files& operator=(const Files&) = delete;
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = dir_ + "/" + name;
    WriteFile(path, text);
    return path;
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

// Reads `text` as a file and checks the error names `file:line: ` and
// contains `message`.
::testing::AssertionResult FailsAt(const std::string& text, int line,
                                   const std::string& message) {
  const Files f;
  const std::string path = f.Write("bad.1.lin", text);
  return ThrowsWith([&] { ReadLinFile(path); },
                    path + ":" + std::to_string(line) + ": " + message);
}

::testing::AssertionResult MatrixEq(const Eigen::MatrixXd& got,
                                    const Eigen::MatrixXd& want, double tol) {
  if (got.rows() != want.rows() || got.cols() != want.cols()) {
    return ::testing::AssertionFailure()
           << "size " << got.rows() << "x" << got.cols() << ", want "
           << want.rows() << "x" << want.cols();
  }
  if (!((got - want).array().abs() <= tol).all()) {
    return ::testing::AssertionFailure() << "got\n"
                                         << got << "\nwant\n"
                                         << want;
  }
  return ::testing::AssertionSuccess();
}

// ---------------------------------------------------------------------------
// Parsing.

TEST(OpenFastLin, ParsesSyntheticFileExactly) {
  const Files f;
  const Deck d = Reduction();
  const std::string text = Render(d);
  const LinFile lin = ReadLinFile(f.Write("deck.1.lin", text));
  EXPECT_DOUBLE_EQ(lin.rotor_speed_radps, 0.7917);
  EXPECT_DOUBLE_EQ(lin.azimuth_rad, 1.25);
  EXPECT_TRUE(lin.has_wind_speed);
  EXPECT_DOUBLE_EQ(lin.wind_speed_mps, 14.0);
  ASSERT_EQ(lin.states.size(), 4u);
  ASSERT_EQ(lin.inputs.size(), 3u);
  ASSERT_EQ(lin.outputs.size(), 4u);
  const double xop[] = {5e-2, 4.7, 1e-3, 0.8};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(lin.states[i].op, xop[i]);
    EXPECT_EQ(lin.states[i].description, d.states[i].description);
    EXPECT_EQ(lin.states[i].derivative_order, d.states[i].order);
    EXPECT_FALSE(lin.states[i].rotating_frame);
    EXPECT_EQ(lin.states[i].line, LineOf(text, d.states[i].description));
  }
  // The orientation triple keeps its first value; its frame flag is T.
  EXPECT_DOUBLE_EQ(lin.inputs[0].op, 14.0);
  EXPECT_DOUBLE_EQ(lin.inputs[1].op, 1.0);
  EXPECT_TRUE(lin.inputs[1].rotating_frame);
  EXPECT_FALSE(lin.inputs[2].rotating_frame);
  EXPECT_DOUBLE_EQ(lin.inputs[2].op, 2e7);
  EXPECT_EQ(lin.inputs[1].description, "SrvD Nacelle orientation, rad");
  EXPECT_EQ(lin.outputs[3].description, "ED TwrBsMxt, (kN-m)");
  EXPECT_DOUBLE_EQ(lin.outputs[2].op, -1.0);
  EXPECT_EQ(lin.outputs[0].line, LineOf(text, "ED GenSpeed, (rpm)"));
  EXPECT_TRUE(MatrixEq(lin.A, d.A, 0));
  EXPECT_TRUE(MatrixEq(lin.B, d.B, 0));
  EXPECT_TRUE(MatrixEq(lin.C, d.C, 0));
  EXPECT_TRUE(MatrixEq(lin.D, d.D, 0));
  EXPECT_EQ(lin.path, f.dir() + "/deck.1.lin");
}

TEST(OpenFastLin, ParsesOldLayoutWithoutOrderColumnOrWindSpeed) {
  const Files f;
  Deck d = Reduction();
  d.order_column = false;
  d.wind_line = false;
  const std::string text = Render(d);
  ASSERT_EQ(text.find("Derivative Order"), std::string::npos);
  const LinFile lin = ReadLinFile(f.Write("old.1.lin", text));
  EXPECT_FALSE(lin.has_wind_speed);
  EXPECT_EQ(lin.wind_speed_mps, 0.0);
  ASSERT_EQ(lin.states.size(), 4u);
  for (const LinEntry& e : lin.states) EXPECT_EQ(e.derivative_order, 0);
  EXPECT_EQ(lin.states[2].description, "HD RdtnPtfmP1");
  EXPECT_DOUBLE_EQ(lin.inputs[1].op, 1.0);
  EXPECT_TRUE(lin.inputs[1].rotating_frame);
  EXPECT_EQ(lin.outputs[1].description, "ED TwrBsFxt, (kN)");
  EXPECT_TRUE(MatrixEq(lin.A, d.A, 0));
  EXPECT_TRUE(MatrixEq(lin.D, d.D, 0));
  // A single old file still reduces (wind unknown: 0).
  const LinearPoint p = AverageAndReduce({lin}, ReductionSelection());
  EXPECT_EQ(p.wind_mps, 0.0);
}

TEST(OpenFastLin, AcceptsCrlfFortranExponentsAndSkipsOtherBlocks) {
  const Files f;
  std::string text = Render(Reduction());
  // A three-digit exponent printed without its E, and a Jacobian block the
  // reader does not need (written before the state matrices).
  const int a_row1 = LineOf(text, "A: 4 x 4") + 1;
  std::vector<std::string> l = Lines(text);
  l[a_row1 - 1].replace(l[a_row1 - 1].find("-1.000000000000E+00"), 19,
                        " -1.500000000000-100");
  l.insert(l.begin() + LineOf(text, "Linearized state matrices:") - 1,
           {"Jacobian matrices:", "", "dUdu: 2 x 2", "  1.0E+00  *****",
            "  0.0E+00  1.0E+00", ""});
  text.clear();
  for (const std::string& s : l) text += s + "\r\n";
  const LinFile lin = ReadLinFile(f.Write("crlf.1.lin", text));
  EXPECT_DOUBLE_EQ(lin.A(0, 0), -1.5e-100);
  EXPECT_EQ(lin.A(0, 2), 2.0);
  EXPECT_EQ(lin.outputs[0].description, "ED GenSpeed, (rpm)");
  EXPECT_DOUBLE_EQ(lin.rotor_speed_radps, 0.7917);
}

// ---------------------------------------------------------------------------
// Malformed files: each message names file:line.

TEST(OpenFastLin, RejectsOverflowFields) {
  const std::string text = Render(Reduction());
  const int a_row2 = LineOf(text, "A: 4 x 4") + 2;
  std::vector<std::string> l = Lines(text);
  std::string row = l[a_row2 - 1];
  row.replace(row.find("0.000000000000E+00"), 18, "*****");
  EXPECT_TRUE(FailsAt(SetLine(text, a_row2, row), a_row2,
                      "overflow field '*****' (OpenFAST could not print the "
                      "value) in A row 2, column 1"));
  // In a table's operating point and in a header value.
  const int pitch = LineOf(text, "ED Platform pitch tilt");
  EXPECT_TRUE(FailsAt(Replace(text, "5.000E-02", "**********"), pitch,
                      "overflow field '**********' (OpenFAST could not print "
                      "the value) in the operating point of row 1 of table "
                      "'Order of continuous states:'"));
  const int rotor = LineOf(text, "Rotor Speed:");
  EXPECT_TRUE(FailsAt(Replace(text, "0.7917 rad/s", "****** rad/s"), rotor,
                      "overflow field '******'"));
}

TEST(OpenFastLin, RejectsNonNumbersAndBadRows) {
  const std::string text = Render(Reduction());
  const int c_row1 = LineOf(text, "C: 4 x 4") + 1;
  std::string row = Lines(text)[c_row1 - 1];
  row.replace(row.find("0.000000000000E+00"), 18, "abc");
  EXPECT_TRUE(FailsAt(SetLine(text, c_row1, row), c_row1,
                      "expected a number in C row 1, column 2, got 'abc'"));
  const int hd = LineOf(text, "HD RdtnPtfmP1");
  EXPECT_TRUE(FailsAt(Replace(text, "1.000E-03", "1.0E-0x"), hd,
                      "expected a number in the operating point of row 3"));
  std::string bad_flag = Lines(text)[hd - 1];
  bad_flag.replace(bad_flag.find(" F "), 3, " X ");
  EXPECT_TRUE(FailsAt(SetLine(text, hd, bad_flag), hd,
                      "expected T or F (rotating frame?) in row 3 of table "
                      "'Order of continuous states:', got 'X'"));
  std::string renumbered = Lines(text)[hd - 1];
  renumbered.replace(renumbered.find("3 "), 2, "7 ");
  EXPECT_TRUE(FailsAt(SetLine(text, hd, renumbered), hd,
                      "row 3 of table 'Order of continuous states:' is "
                      "numbered 7, expected 3"));
  const int triple = LineOf(text, "SrvD Nacelle orientation");
  EXPECT_TRUE(
      FailsAt(Replace(text, "2.000E+00, 3.000E+00", "2.000E+00 3.000E+00"),
              triple, "expected three comma-separated values"));
}

TEST(OpenFastLin, RejectsWrongValueAndRowCounts) {
  const std::string text = Render(Reduction());
  // A row of B with a value missing, and with one too many.
  const int b_row3 = LineOf(text, "B: 4 x 3") + 3;
  const std::string row = Lines(text)[b_row3 - 1];
  const std::string shorter = row.substr(0, row.rfind(' '));
  EXPECT_TRUE(FailsAt(SetLine(text, b_row3, shorter), b_row3,
                      "row 3 of block 'B: 4 x 3' has 2 values, expected 3"));
  EXPECT_TRUE(FailsAt(SetLine(text, b_row3, row + "  1.0E+00"), b_row3,
                      "row 3 of block 'B: 4 x 3' has more than 3 values"));
  // A block with a row missing runs into the next block.
  const int a_row4 = LineOf(text, "A: 4 x 4") + 4;
  EXPECT_TRUE(FailsAt(EraseLine(text, a_row4), a_row4,
                      "block 'A: 4 x 4' ends after 3 of 4 rows"));
  // The last block with a row too many.
  const int d_row4 = LineOf(text, "D: 4 x 3") + 4;
  EXPECT_TRUE(FailsAt(DuplicateLine(text, d_row4), d_row4 + 1,
                      "block 'D: 4 x 3' has more rows than the header "
                      "announces"));
  // A table with fewer rows than the header says reaches its blank line.
  const int last_output = LineOf(text, "ED TwrBsMxt, (kN-m)");
  EXPECT_TRUE(FailsAt(EraseLine(text, last_output), last_output,
                      "expected row 4 of table 'Order of outputs:' (the "
                      "header says 4 outputs), got ''"));
  // ... and with more rows, the extra row is reported.
  const int torque = LineOf(text, "ED Generator torque, Nm");
  EXPECT_TRUE(FailsAt(
      Replace(text, "Number of inputs:                    3",
              "Number of inputs:                    2"),
      torque,
      "table 'Order of inputs:' (the header says 2 inputs) has more rows "
      "than the header announces"));
}

TEST(OpenFastLin, RejectsBlockDimensionsThatDisagreeWithTheHeader) {
  const std::string text = Render(Reduction());
  const int b = LineOf(text, "B: 4 x 3");
  EXPECT_TRUE(FailsAt(SetLine(text, b, "B: 4 x 2"), b,
                      "block 'B: 4 x 2' does not match the header: expected "
                      "B: 4 x 3 (states x inputs)"));
  const int c = LineOf(text, "C: 4 x 4");
  EXPECT_TRUE(FailsAt(SetLine(text, c, "C: 3 x 4"), c,
                      "block 'C: 3 x 4' does not match the header: expected "
                      "C: 4 x 4 (outputs x states)"));
}

TEST(OpenFastLin, RejectsTruncatedFiles) {
  const std::string text = Render(Reduction());
  // Inside a table: the error is at the last line and says what was due.
  const int second_output = LineOf(text, "ED TwrBsFxt, (kN)");
  EXPECT_TRUE(FailsAt(Head(text, second_output), second_output,
                      "unexpected end of file in table 'Order of outputs:' "
                      "after 2 of 4 rows (the header says 4 outputs)"));
  const int title = LineOf(text, "Order of inputs:");
  EXPECT_TRUE(FailsAt(Head(text, title + 1), title + 1,
                      "unexpected end of file in the column headings of "
                      "table 'Order of inputs:'"));
  // Inside a block.
  const int c_row2 = LineOf(text, "C: 4 x 4") + 2;
  EXPECT_TRUE(FailsAt(Head(text, c_row2), c_row2,
                      "unexpected end of file in block 'C: 4 x 4' after 2 "
                      "of 4 rows"));
  // In the header.
  const int rotor = LineOf(text, "Rotor Speed:");
  EXPECT_TRUE(FailsAt(Head(text, rotor), rotor,
                      "file ends without the required line 'Azimuth:'"));
}

TEST(OpenFastLin, RejectsMissingBlocksTablesAndHeaderLines) {
  const std::string text = Render(Reduction());
  const int d = LineOf(text, "D: 4 x 3");
  EXPECT_TRUE(FailsAt(Head(text, d - 1), d - 1,
                      "missing block 'D: 4 x 3' (the file ends here)"));
  const int matrices = LineOf(text, "Linearized state matrices:");
  EXPECT_TRUE(
      FailsAt(Head(text, matrices), matrices, "missing block 'A: 4 x 4'"));
  const int inputs = LineOf(text, "Number of inputs:");
  const std::string no_inputs = EraseLine(text, inputs);
  EXPECT_TRUE(FailsAt(no_inputs,
                      LineOf(no_inputs, "Order of continuous states:"),
                      "header ends without the required line 'Number of "
                      "inputs:'"));
  Deck deck = Reduction();
  deck.inputs_table = false;
  const std::string no_table = Render(deck);
  EXPECT_TRUE(FailsAt(no_table, LineOf(no_table, "Linearized state matrices:"),
                      "missing table 'Order of inputs:' (the header says 3 "
                      "inputs)"));
  const Files f;
  const std::string missing = f.dir() + "/none.1.lin";
  EXPECT_TRUE(ThrowsWith([&] { ReadLinFile(missing); },
                         missing + ": cannot open the file"));
}

// ---------------------------------------------------------------------------
// Selection, reduction, averaging, units.

TEST(OpenFastLin, TruncationKeepsSelectedRowsAndColumnsInSelectionOrder) {
  const Files f;
  const LinFile lin = ReadLinFile(f.Write("r.1.lin", Render(Reduction())));
  std::vector<std::string> kept;
  const LinearPoint p = AverageAndReduce({lin}, ReductionSelection(), &kept);
  // States [w, p] = file rows/columns [3, 0]; inputs [torque, wind] = [2, 0];
  // outputs [TwrBsMxt (kN-m), GenSpeed (rpm)] = [3, 0].
  Eigen::MatrixXd A(2, 2), B(2, 2), C(2, 2), D(2, 2);
  A << -0.5, 0.25, 0.5, -1;
  B << -1, 0.5, 0, 0.1;
  C << 4e3, 2e3, 3 * kRpm, 1 * kRpm;
  D << 3e3, 1e3, 1 * kRpm, 0.5 * kRpm;
  EXPECT_TRUE(MatrixEq(p.A, A, 1e-15));
  EXPECT_TRUE(MatrixEq(p.B, B, 1e-15));
  EXPECT_TRUE(MatrixEq(p.C, C, 1e-12));
  EXPECT_TRUE(MatrixEq(p.D, D, 1e-12));
  EXPECT_TRUE(MatrixEq(p.xop, Eigen::Vector2d(0.8, 0.05), 1e-15));
  EXPECT_TRUE(MatrixEq(p.uop, Eigen::Vector2d(2e7, 14), 1e-8));
  EXPECT_TRUE(MatrixEq(p.yop, Eigen::Vector2d(2e7, 7.6 * kRpm), 1e-8));
  EXPECT_EQ(p.wind_mps, 14.0);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[1], Reduction().states[0].description);
}

TEST(OpenFastLin, ResidualizationMatchesHandComputedCondensation) {
  const Files f;
  const LinFile lin = ReadLinFile(f.Write("r.1.lin", Render(Reduction())));
  LinSelection s = ReductionSelection();
  s.reduction = StateReduction::kResidualize;
  const LinearPoint p = AverageAndReduce({lin}, s);
  // One dropped state h (file index 2), A_dd = -4, so A_dd^-1 = -1/4:
  //   A_kd = [-2; 2], A_dk = [1, 3], B_d = [-2, 1], C_d = [-1; 2].
  //   A = A_kk + A_kd A_dk / 4 = [-0.5 0.25; 0.5 -1] + [-0.5 -1.5; 0.5 1.5]
  //   B = B_k + A_kd B_d / 4   = [-1 0.5; 0 0.1] + [1 -0.5; -1 0.5]
  //   C = C_k + C_d A_dk / 4   = [4 2; 3 1] + [-0.25 -0.75; 0.5 1.5]
  //   D = D_k + C_d B_d / 4    = [3 1; 1 0.5] + [0.5 -0.25; -1 0.5]
  // with the output rows then in N m and rad/s.
  Eigen::MatrixXd A(2, 2), B(2, 2), C(2, 2), D(2, 2);
  A << -1.0, -1.25, 1.0, 0.5;
  B << 0, 0, -1, 0.6;
  C << 3.75e3, 1.25e3, 3.5 * kRpm, 2.5 * kRpm;
  D << 3.5e3, 0.75e3, 0, 1.0 * kRpm;
  EXPECT_TRUE(MatrixEq(p.A, A, 1e-14));
  EXPECT_TRUE(MatrixEq(p.B, B, 1e-14));
  EXPECT_TRUE(MatrixEq(p.C, C, 1e-11));
  EXPECT_TRUE(MatrixEq(p.D, D, 1e-11));
  // Operating points are those of the kept entries, unchanged.
  EXPECT_TRUE(MatrixEq(p.xop, Eigen::Vector2d(0.8, 0.05), 1e-15));
}

TEST(OpenFastLin, ResidualizationTruncatesUncoupledStatesAndRejectsSingular) {
  const Files f;
  // An extra state with zero row and column of A (like HydroDyn's yaw
  // excitation states) but feeding an output: it has no static value, so
  // it is truncated and the result equals that of the deck without it.
  Deck d = Reduction();
  d.states.push_back({"0.000E+00", 'F', 1, "HD ExctnPtfmY1"});
  d.A.conservativeResize(5, 5);
  d.A.row(4).setZero();
  d.A.col(4).setZero();
  d.B.conservativeResize(5, 3);
  d.B.row(4) << 1, 2, 3;
  d.C.conservativeResize(4, 5);
  d.C.col(4).setConstant(9);
  LinSelection s = ReductionSelection();
  s.reduction = StateReduction::kResidualize;
  const LinearPoint with =
      AverageAndReduce({ReadLinFile(f.Write("u.1.lin", Render(d)))}, s);
  const LinearPoint without = AverageAndReduce(
      {ReadLinFile(f.Write("r.1.lin", Render(Reduction())))}, s);
  EXPECT_TRUE(MatrixEq(with.A, without.A, 0));
  EXPECT_TRUE(MatrixEq(with.B, without.B, 0));
  EXPECT_TRUE(MatrixEq(with.C, without.C, 0));
  EXPECT_TRUE(MatrixEq(with.D, without.D, 0));
  // A dropped state with a zero row but a coupled column: A_dd = 0.
  Deck singular = Reduction();
  singular.A.row(2).setZero();
  const std::string path = f.Write("s.1.lin", Render(singular));
  const LinFile lin = ReadLinFile(path);
  EXPECT_TRUE(ThrowsWith([&] { AverageAndReduce({lin}, s); },
                         path + ": cannot residualize: A_dd of the 1 dropped "
                                "states is singular or ill-conditioned"));
  EXPECT_TRUE(ThrowsWith([&] { AverageAndReduce({lin}, s); },
                         "use truncation (StateReduction::kTruncate)"));
  EXPECT_NO_THROW(AverageAndReduce({lin}, ReductionSelection()));
}

TEST(OpenFastLin, PrefixesMatchExactlyOneEntryWithDelimiters) {
  const Files f;
  const std::string text = Render(Reduction());
  const std::string path = f.Write("sel.1.lin", text);
  const LinFile lin = ReadLinFile(path);
  // "ED TwrBsMxt" skips "ED TwrBsMxt2, (kN-m)": row 0 of C is file row 3.
  const LinearPoint p = AverageAndReduce({lin}, ReductionSelection());
  EXPECT_DOUBLE_EQ(p.C(0, 0), 4e3);
  auto with_output = [&](const std::string& prefix) {
    LinSelection s = ReductionSelection();
    s.output_prefixes[0] = prefix;
    return s;
  };
  EXPECT_TRUE(
      ThrowsWith([&] { AverageAndReduce({lin}, with_output("ED TwrBsMx")); },
                 path + ": output prefix 'ED TwrBsMx' matches no "
                        "output description"));
  // Two identical descriptions: ambiguous, with both lines named.
  const std::string twice_path =
      f.Write("twice.1.lin", Replace(text, "ED TwrBsMxt2,", "ED TwrBsMxt,"));
  const LinFile twice = ReadLinFile(twice_path);
  EXPECT_TRUE(ThrowsWith(
      [&] { AverageAndReduce({twice}, ReductionSelection()); },
      twice_path + ": output prefix 'ED TwrBsMxt' matches 2 outputs (lines " +
          std::to_string(LineOf(text, "ED TwrBsMxt2")) + ", " +
          std::to_string(LineOf(text, "ED TwrBsMxt,")) + ")"));
  // Two prefixes for one entry.
  LinSelection dup = ReductionSelection();
  dup.input_prefixes[1] = "ED Generator torque, Nm";
  EXPECT_TRUE(ThrowsWith([&] { AverageAndReduce({lin}, dup); },
                         "input prefixes 'ED Generator torque' and 'ED "
                         "Generator torque, Nm' select the same input"));
  // The azimuth cannot be kept; the derivative prefix does not catch it.
  LinSelection az = ReductionSelection();
  az.state_prefixes[1] = "ED Variable speed generator DOF";
  EXPECT_TRUE(ThrowsWith(
      [&] { AverageAndReduce({lin}, az); },
      path + ":" + std::to_string(LineOf(text, "ED Variable speed")) +
          ": state prefix 'ED Variable speed generator DOF' selects the "
          "generator azimuth"));
  LinSelection names = ReductionSelection();
  names.output_names.pop_back();
  EXPECT_TRUE(ThrowsWith([&] { AverageAndReduce({lin}, names); },
                         "the selection has 2 output prefixes but 1 names"));
}

TEST(OpenFastLin, PaperDefaultSelection) {
  const LinSelection s = LinSelection::PaperDefault();
  ASSERT_EQ(s.state_prefixes.size(), 5u);
  ASSERT_EQ(s.state_names.size(), 5u);
  EXPECT_EQ(s.state_prefixes[1], "ED Platform pitch tilt rotation DOF");
  EXPECT_EQ(s.state_names[0], "platform_pitch_rate_radps");
  EXPECT_EQ(s.state_names[4], "gen_speed_radps");
  ASSERT_EQ(s.input_names.size(), 3u);
  EXPECT_EQ(s.input_names[0], "wind_mps");
  EXPECT_EQ(s.input_prefixes[2],
            "ED Extended input: collective blade-pitch command");
  ASSERT_EQ(s.output_prefixes.size(), 9u);
  ASSERT_EQ(s.output_names.size(), 9u);
  EXPECT_EQ(s.output_prefixes[2], "AD RtAeroFxh");
  EXPECT_EQ(s.output_names[2], "rotor_thrust_N");
  EXPECT_EQ(s.output_names[8], "rotor_wind_mps");
  EXPECT_EQ(s.reduction, StateReduction::kTruncate);
}

TEST(OpenFastLin, ConvertsOutputUnitsToSi) {
  const std::pair<const char*, double> cases[] = {
      {"ED TwrBsFxt, (kN)", 1e3},   {"ED TwrBsMyt, (kN-m)", 1e3},
      {"SrvD GenPwr, (kW)", 1e3},   {"ED PtfmPitch, (deg)", kDeg},
      {"ED GenSpeed, (rpm)", kRpm}, {"ED RotSpeedRate, (deg/s)", kDeg},
      {"AD RtVAvgxh, (m/s)", 1},    {"AD RtAeroFxh, (N)", 1},
      {"AD RtAeroMxh, (N-m)", 1},   {"AD RtTSR, (-)", 1},
      {"ED PtfmSurge, (m)", 1},     {"ED NcIMUTAxs, (m/s^2)", 1},
      {"AD RtArea, (m^2)", 1},
  };
  for (const auto& [desc, scale] : cases) {
    const std::optional<double> got = LinOutputSiScale(desc);
    ASSERT_TRUE(got.has_value()) << desc;
    EXPECT_DOUBLE_EQ(*got, scale) << desc;
  }
  EXPECT_FALSE(LinOutputSiScale("ED Foo, (furlong)").has_value());
  EXPECT_FALSE(LinOutputSiScale("ED Generator torque, Nm").has_value());

  // Selected outputs are scaled (C, D rows and yop); an unknown unit on a
  // selected output is an error, on an unselected one it is not.
  const Files f;
  Deck d = Reduction();
  const LinearPoint si = AverageAndReduce(
      {ReadLinFile(f.Write("si.1.lin", Render(d)))}, ReductionSelection());
  EXPECT_DOUBLE_EQ(si.yop(0), 2e4 * 1e3);   // kN-m -> N m
  EXPECT_DOUBLE_EQ(si.yop(1), 7.6 * kRpm);  // rpm -> rad/s
  d.outputs[1].description = "ED TwrBsFxt, (furlong)";
  const std::string text = Render(d);
  const std::string path = f.Write("furlong.1.lin", text);
  const LinFile lin = ReadLinFile(path);
  EXPECT_NO_THROW(AverageAndReduce({lin}, ReductionSelection()));
  LinSelection s = ReductionSelection();
  s.output_prefixes[1] = "ED TwrBsFxt";
  EXPECT_TRUE(ThrowsWith([&] { AverageAndReduce({lin}, s); },
                         path + ":" +
                             std::to_string(LineOf(text, "(furlong)")) +
                             ": output 'ED TwrBsFxt, (furlong)' has no unit "
                             "fowtccd can convert to SI"));
}

TEST(OpenFastLin, AveragesFilesElementwise) {
  const Files f;
  const Deck d1 = Reduction();
  Deck d2 = Reduction();
  d2.A *= 3;
  d2.B *= 3;
  d2.C *= 3;
  d2.D *= 3;
  d2.states[0].op = "1.500E-01";   // pitch 0.05 -> mean 0.1
  d2.states[1].op = "9.000E+00";   // azimuth: deleted, never averaged in
  d2.outputs[3].op = "4.000E+04";  // TwrBsMxt 2e4 -> mean 3e4 kN-m
  d2.azimuth = "2.5000";
  const LinFile a = ReadLinFile(f.Write("g.1.lin", Render(d1)));
  const LinFile b = ReadLinFile(f.Write("g.2.lin", Render(d2)));
  const LinearPoint one = AverageAndReduce({a}, ReductionSelection());
  const LinearPoint two = AverageAndReduce({a, b}, ReductionSelection());
  // Mean of M and 3 M is 2 M.
  EXPECT_TRUE(MatrixEq(two.A, 2 * one.A, 1e-14));
  EXPECT_TRUE(MatrixEq(two.B, 2 * one.B, 1e-14));
  EXPECT_TRUE(MatrixEq(two.C, 2 * one.C, 1e-10));
  EXPECT_TRUE(MatrixEq(two.D, 2 * one.D, 1e-10));
  EXPECT_DOUBLE_EQ(two.xop(1), 0.1);
  EXPECT_DOUBLE_EQ(two.xop(0), 0.8);
  EXPECT_DOUBLE_EQ(two.yop(0), 3e7);
  EXPECT_EQ(two.wind_mps, 14.0);
}

TEST(OpenFastLin, AveragingRejectsMixedOrderingsWindsAndRotatingFrames) {
  const Files f;
  const std::string text = Render(Reduction());
  const std::string p1 = f.Write("m.1.lin", text);
  Deck other = Reduction();
  std::swap(other.states[0], other.states[2]);
  const std::string p2 = f.Write("m.2.lin", Render(other));
  const LinFile a = ReadLinFile(p1), b = ReadLinFile(p2);
  const int row1 = LineOf(text, "ED Platform pitch tilt");
  EXPECT_TRUE(ThrowsWith(
      [&] {
        AverageAndReduce({a, b}, ReductionSelection());
      },
      p2 + ":" + std::to_string(row1) +
          ": mixed state orderings: state 1 is 'HD RdtnPtfmP1' here but '" +
          Reduction().states[0].description + "' in " + p1 + ":" +
          std::to_string(row1)));
  Deck fewer = Reduction();
  fewer.outputs.pop_back();
  fewer.C.conservativeResize(3, 4);
  fewer.D.conservativeResize(3, 3);
  const std::string p3 = f.Write("m.3.lin", Render(fewer));
  const LinFile c = ReadLinFile(p3);
  EXPECT_TRUE(ThrowsWith(
      [&] {
        AverageAndReduce({a, c}, ReductionSelection());
      },
      p3 + ": mixed output orderings: 3 outputs here, 4 in " + p1));
  Deck windy = Reduction();
  windy.wind = "14.5000";
  const std::string p4 = f.Write("m.4.lin", Render(windy));
  const LinFile w = ReadLinFile(p4);
  EXPECT_TRUE(ThrowsWith(
      [&] {
        AverageAndReduce({a, w}, ReductionSelection());
      },
      p4 + ": Wind Speed 14.5 m/s differs from 14 m/s in " + p1));
  // A rotating-frame entry cannot be averaged over azimuth (MBC3 needed),
  // but a single file is fine.
  Deck rotating = Reduction();
  rotating.outputs[0].frame = 'T';
  const std::string r_text = Render(rotating);
  const std::string p5 = f.Write("m.5.lin", r_text);
  const LinFile r = ReadLinFile(p5);
  EXPECT_NO_THROW(AverageAndReduce({r}, ReductionSelection()));
  EXPECT_TRUE(ThrowsWith(
      [&] {
        AverageAndReduce({r, r}, ReductionSelection());
      },
      p5 + ":" + std::to_string(LineOf(r_text, "ED GenSpeed")) +
          ": output 'ED GenSpeed, (rpm)' is in the rotating "
          "frame"));
  EXPECT_TRUE(ThrowsWith([&] { AverageAndReduce({}, ReductionSelection()); },
                         "no .lin files to average"));
}

// ---------------------------------------------------------------------------
// Folders.

Deck AtWind(const std::string& wind, double scale) {
  Deck d = Reduction();
  d.wind = wind;
  d.A *= scale;
  return d;
}

TEST(OpenFastLin, FolderGroupsAveragesAndSortsByWind) {
  const Files f;
  // Name order (a < b) is the reverse of wind order (9 > 6).
  f.Write("a_case.1.lin", Render(AtWind("9.0000", 1)));
  f.Write("b_case.1.lin", Render(AtWind("6.0000", 1)));
  f.Write("b_case.2.lin", Render(AtWind("6.0000", 3)));
  f.Write("notes.txt", "not a .lin file");
  const LinearModelSet set = ReadLinFolder(f.dir(), ReductionSelection());
  EXPECT_EQ(set.source, f.dir());
  ASSERT_EQ(set.points.size(), 2u);
  EXPECT_EQ(set.points[0].wind_mps, 6.0);
  EXPECT_EQ(set.points[1].wind_mps, 9.0);
  EXPECT_TRUE(MatrixEq(set.points[0].A, 2 * set.points[1].A, 1e-14));
  EXPECT_EQ(set.state_names, ReductionSelection().state_names);
  EXPECT_EQ(set.input_names, ReductionSelection().input_names);
  EXPECT_EQ(set.output_names, ReductionSelection().output_names);
}

TEST(OpenFastLin, FolderErrors) {
  const LinSelection s = ReductionSelection();
  {
    const Files f;
    f.Write("w.1.lin", Render(AtWind("6.0000", 1)));
    f.Write("w.3.lin", Render(AtWind("6.0000", 1)));
    f.Write("v.1.lin", Render(AtWind("8.0000", 1)));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           f.dir() + ": group 'w' has files up to w.3.lin but "
                                     "w.2.lin is missing"));
  }
  {
    const Files f;
    f.Write("w.1.lin", Render(AtWind("6.0000", 1)));
    f.Write("v.1.lin", Render(AtWind("6.0000", 2)));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           f.dir() + ": groups 'v' and 'w' are both at 6 m/s"));
  }
  {
    const Files f;
    const std::string bad = f.Write("w.lin", Render(AtWind("6.0000", 1)));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           bad + ": file name is not of the form name.K.lin"));
  }
  {
    const Files f;
    f.Write("w.1.lin", Render(AtWind("6.0000", 1)));
    f.Write("w.01.lin", Render(AtWind("6.0000", 1)));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           "same azimuth index as"));
  }
  {
    const Files f;
    Deck old = Reduction();
    old.wind_line = false;
    f.Write("w.1.lin", Render(old));
    f.Write("v.1.lin", Render(old));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           ": no Wind Speed line; cannot order the models"));
  }
  {
    const Files f;
    f.Write("w.1.lin", Render(AtWind("6.0000", 1)));
    const std::string p2 = f.Write("w.2.lin", Render(AtWind("6.5000", 1)));
    f.Write("v.1.lin", Render(AtWind("8.0000", 1)));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           p2 + ": Wind Speed 6.5 m/s differs from 6 m/s"));
  }
  {
    const Files f;
    f.Write("w.1.lin", Render(AtWind("6.0000", 1)));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           "needs linear models at two or more wind speeds"));
  }
  {
    const Files f;
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir(), s); },
                           f.dir() + ": no .lin files in the folder"));
    EXPECT_TRUE(ThrowsWith([&] { ReadLinFolder(f.dir() + "/nope", s); },
                           f.dir() + "/nope: not a folder"));
  }
}

// ---------------------------------------------------------------------------
// The IEA-15MW UMaine semisubmersible .lin set (OpenFAST, single precision).

constexpr char kRealDir[] = "openfast-lin/iea15-umainesemi";

// Frequencies (Hz) of the complex eigenvalue pairs of A, ascending.
std::vector<double> ModalFrequencies(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<double> f;
  for (int i = 0; i < A.rows(); ++i) {
    if (es.eigenvalues()(i).imag() > 0) {
      f.push_back(es.eigenvalues()(i).imag() / (2 * kPi));
    }
  }
  std::sort(f.begin(), f.end());
  return f;
}

TEST(OpenFastLin, RealFileDimensionsAndHeader) {
  FOWTCCD_REQUIRE_SHARED(path, std::string(kRealDir) + "/lin_00.1.lin");
  const LinFile lin = ReadLinFile(path);
  EXPECT_EQ(lin.states.size(), 106u);
  EXPECT_EQ(lin.inputs.size(), 10u);
  EXPECT_EQ(lin.outputs.size(), 108u);
  EXPECT_EQ(lin.A.rows(), 106);
  EXPECT_EQ(lin.B.cols(), 10);
  EXPECT_EQ(lin.C.rows(), 108);
  EXPECT_EQ(lin.D.rows(), 108);
  EXPECT_EQ(lin.D.cols(), 10);
  ASSERT_TRUE(lin.has_wind_speed);
  EXPECT_DOUBLE_EQ(lin.wind_speed_mps, 5.0);
  EXPECT_DOUBLE_EQ(lin.rotor_speed_radps, 0.3516);
  EXPECT_DOUBLE_EQ(lin.azimuth_rad, 0.0019);
  // Values as printed in the file (state 1, state 3, output 24, A row 6).
  EXPECT_DOUBLE_EQ(lin.states[0].op, 5.636);
  EXPECT_EQ(lin.states[0].derivative_order, 2);
  EXPECT_EQ(lin.states[10].derivative_order, 1);
  EXPECT_DOUBLE_EQ(lin.states[2].op, -4.887e-3);
  EXPECT_EQ(lin.outputs[23].description, "ED PtfmPitch, (deg)");
  EXPECT_DOUBLE_EQ(lin.outputs[23].op, -0.28);
  EXPECT_TRUE(lin.inputs[3].rotating_frame);  // blade 1 pitch command
  EXPECT_DOUBLE_EQ(lin.A(0, 5), 1.0);
  EXPECT_DOUBLE_EQ(lin.A(5, 2), -2.481);
}

TEST(OpenFastLin, RealFolderLoadsTwentyWinds) {
  FOWTCCD_REQUIRE_SHARED(probe, std::string(kRealDir) + "/lin_00.1.lin");
  const std::string dir = probe.substr(0, probe.rfind('/'));
  const LinearModelSet set = ReadLinFolder(dir, LinSelection::PaperDefault());
  ASSERT_EQ(set.points.size(), 20u);
  EXPECT_EQ(set.num_states(), 5);
  EXPECT_EQ(set.num_inputs(), 3);
  EXPECT_EQ(set.num_outputs(), 9);
  const int pitch = set.StateIndex("platform_pitch_rad");
  const int speed = set.StateIndex("gen_speed_radps");
  const int y_speed = set.OutputIndex("gen_speed_radps");
  const int y_pitch = set.OutputIndex("platform_pitch_rad");
  for (int k = 0; k < 20; ++k) {
    const LinearPoint& p = set.points[k];
    EXPECT_EQ(p.wind_mps, 5.0 + k);
    // Direct drive: generator speed = rotor speed (header of azimuth 1; at
    // 14 m/s the 12 azimuths differ by up to 1e-3 rad/s).
    char name[32];
    std::snprintf(name, sizeof(name), "/lin_%02d.1.lin", k);
    const LinFile first = ReadLinFile(dir + name);
    EXPECT_NEAR(p.xop(speed), first.rotor_speed_radps, 1e-3) << k;
    // Outputs in SI agree with the states (4 significant digits printed).
    EXPECT_NEAR(p.yop(y_speed), p.xop(speed), 2e-3 * p.xop(speed)) << k;
    EXPECT_NEAR(p.yop(y_pitch), p.xop(pitch),
                1e-3 * std::abs(p.xop(pitch)) + 1e-6)
        << k;
    EXPECT_NEAR(p.uop(set.InputIndex("wind_mps")), p.wind_mps, 1e-9);
  }
}

TEST(OpenFastLin, RealAzimuthAverageAt14MetersPerSecond) {
  FOWTCCD_REQUIRE_SHARED(probe, std::string(kRealDir) + "/lin_09.12.lin");
  const std::string dir = probe.substr(0, probe.rfind('/'));
  std::vector<LinFile> files;
  for (int k = 1; k <= 12; ++k) {
    files.push_back(ReadLinFile(dir + "/lin_09." + std::to_string(k) + ".lin"));
  }
  const LinearPoint p = AverageAndReduce(files, LinSelection::PaperDefault());
  EXPECT_EQ(p.wind_mps, 14.0);
  // Independent: the 12-file mean of a few raw entries, by hand. File
  // indices: pitch rate 7, pitch 2, tower rate 8, tower 3, generator speed
  // 9; inputs wind 0, torque 7, pitch 8; output TwrBsMyt 84 (kN-m).
  double a_tt = 0, a_sp = 0, b_gt = 0, c_myt = 0, x_pitch = 0, y_myt = 0;
  for (const LinFile& f : files) {
    a_tt += f.A(8, 3) / 12;
    a_sp += f.A(9, 7) / 12;
    b_gt += f.B(9, 7) / 12;
    c_myt += f.C(84, 2) / 12;
    x_pitch += f.states[2].op / 12;
    y_myt += f.outputs[84].op / 12;
  }
  ASSERT_EQ(files[0].outputs[84].description, "ED TwrBsMyt, (kN-m)");
  EXPECT_NEAR(p.A(2, 3), a_tt, 1e-12);
  EXPECT_NEAR(p.A(4, 0), a_sp, 1e-12);
  EXPECT_NEAR(p.B(4, 1), b_gt, 1e-20);
  EXPECT_NEAR(p.C(4, 1), 1e3 * c_myt, 1e-3);
  EXPECT_NEAR(p.xop(1), x_pitch, 1e-15);
  EXPECT_NEAR(p.yop(4), 1e3 * y_myt, 1e-3);
  // Constants from numpy (12-file means, /usr/bin/python3, 1.24).
  EXPECT_NEAR(p.A(0, 1), -1.8158333333e-01, 1e-10);
  EXPECT_NEAR(p.A(2, 0), -3.7386666667e+01, 1e-8);
  EXPECT_NEAR(p.A(4, 4), -9.9371666667e-02, 1e-10);
  EXPECT_NEAR(p.B(2, 2), -9.4967500000e+00, 1e-9);
  EXPECT_NEAR(p.B(4, 1), -3.1360000000e-09, 1e-18);
  EXPECT_NEAR(p.C(4, 0), 6.8312500000e+08, 1e-1);
  EXPECT_NEAR(p.D(4, 2), -8.5167500000e+05, 1e-4);
  EXPECT_NEAR(p.xop(1), 4.3527500000e-02, 1e-12);
  EXPECT_NEAR(p.xop(4), 7.9161666667e-01, 1e-10);
  EXPECT_NEAR(p.uop(1), 1.962e+07, 1e-3);
  EXPECT_NEAR(p.uop(2), 1.710e-01, 1e-12);
  EXPECT_NEAR(p.yop(0), 7.9162898883e-01, 1e-10);  // rpm -> rad/s
  EXPECT_NEAR(p.yop(1), 4.3524148222e-02, 1e-11);  // deg -> rad
  EXPECT_NEAR(p.yop(2), 1.35e6, 1e-3);             // already N
  EXPECT_NEAR(p.yop(5), 3.9296666667e+07, 1e-2);   // kN-m -> N m
  EXPECT_NEAR(p.yop(7), 6.868, 1e-12);
  // Truncated modes (numpy: 0.035405 and 0.446647 Hz).
  const std::vector<double> f = ModalFrequencies(p.A);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0], 0.0354051, 1e-6);
  EXPECT_NEAR(f[1], 0.4466475, 1e-6);
}

TEST(OpenFastLin, RealModalFrequenciesOfTheTruncatedModel) {
  FOWTCCD_REQUIRE_SHARED(probe, std::string(kRealDir) + "/lin_00.1.lin");
  const std::string dir = probe.substr(0, probe.rfind('/'));
  const LinearModelSet set = ReadLinFolder(dir, LinSelection::PaperDefault());
  // Damped frequencies (Hz) of platform pitch and tower fore-aft, computed
  // with numpy from the raw files (5x5 block of A; the 12-file mean at 14
  // m/s). FACTS quotes 0.033-0.037 and 0.446-0.448 Hz for the ROSCO set;
  // here pitch leaves that range near 6 and 11-12 m/s (region changes,
  // where the pitch mode's damping peaks) and the tower ends at 0.4456.
  struct Modes {
    double wind, pitch_hz, tower_hz;
  };
  const Modes kNumpy[] = {
      {5, 0.036841, 0.447525},  {6, 0.037459, 0.447457},
      {7, 0.035910, 0.447467},  {8, 0.035831, 0.447374},
      {9, 0.035823, 0.447267},  {10, 0.036030, 0.447289},
      {11, 0.039910, 0.447235}, {12, 0.038215, 0.446801},
      {13, 0.036655, 0.446722}, {14, 0.035405, 0.446647},
      {15, 0.034384, 0.446528}, {16, 0.033726, 0.446414},
      {17, 0.033349, 0.446330}, {18, 0.033179, 0.446215},
      {19, 0.033168, 0.446126}, {20, 0.033292, 0.446036},
      {21, 0.033379, 0.445927}, {22, 0.033522, 0.445839},
      {23, 0.033668, 0.445746}, {24, 0.033811, 0.445635},
  };
  ASSERT_EQ(set.points.size(), 20u);
  for (size_t k = 0; k < set.points.size(); ++k) {
    const LinearPoint& p = set.points[k];
    ASSERT_EQ(p.wind_mps, kNumpy[k].wind);
    const std::vector<double> f = ModalFrequencies(p.A);
    ASSERT_EQ(f.size(), 2u) << p.wind_mps;
    EXPECT_NEAR(f[0], kNumpy[k].pitch_hz, 1e-6) << p.wind_mps;
    EXPECT_NEAR(f[1], kNumpy[k].tower_hz, 1e-6) << p.wind_mps;
    EXPECT_GE(f[0], 0.033) << p.wind_mps;
    EXPECT_LE(f[0], 0.040) << p.wind_mps;
    EXPECT_GE(f[1], 0.44) << p.wind_mps;
    EXPECT_LE(f[1], 0.45) << p.wind_mps;
  }
}

TEST(OpenFastLin, RealResidualizationLowersTheTowerMode) {
  FOWTCCD_REQUIRE_SHARED(probe, std::string(kRealDir) + "/lin_09.12.lin");
  const std::string dir = probe.substr(0, probe.rfind('/'));
  std::vector<LinFile> files;
  for (int k = 1; k <= 12; ++k) {
    files.push_back(ReadLinFile(dir + "/lin_09." + std::to_string(k) + ".lin"));
  }
  LinSelection s = LinSelection::PaperDefault();
  s.reduction = StateReduction::kResidualize;
  // The two HydroDyn yaw excitation states are uncoupled (zero rows and
  // columns of A) and truncated; the other 98 dropped states condense.
  const LinearPoint p = AverageAndReduce(files, s);
  // numpy, same 12-file mean: 0.0346774 and 0.3918865 Hz; A(2, 0) -35.1496.
  const std::vector<double> f = ModalFrequencies(p.A);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0], 0.0346774, 1e-6);
  EXPECT_NEAR(f[1], 0.3918865, 1e-6);
  EXPECT_NEAR(p.A(2, 0), -3.5149577837e+01, 1e-7);
  EXPECT_NEAR(p.A(0, 1), -1.2944461033e-01, 1e-9);
}

}  // namespace
}  // namespace fowtccd
