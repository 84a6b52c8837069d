#include "core/io/openfast_lin.h"

#include <Eigen/LU>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <utility>

#include "core/io/openfast_units.h"
#include "core/model/fowt_model.h"
#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {

namespace {

namespace fs = std::filesystem;

// Residualization refuses an A_dd whose reciprocal condition number (1-norm
// estimate) is below this: it is singular to working precision.
constexpr double kMinResidualizeRcond = 1e-10;

// Files averaged together, and distinct groups, must agree / differ in
// wind speed by this much (the header prints four decimals).
constexpr double kWindTolerance = 1e-6;

// The generator azimuth: a displacement without equilibrium (it grows with
// time), always deleted.
constexpr char kAzimuthPrefix[] = "ED Variable speed generator DOF";

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

[[noreturn]] void Fail(const std::string& path, int line,
                       const std::string& message) {
  throw InputError(Located(path, line, message));
}

// Splits `s` at whitespace and, optionally, commas (which are dropped).
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view s) : s_(s) {}

  // Next token, or empty at the end of the text.
  std::string_view Next(bool stop_at_comma = false) {
    SkipSpace();
    const size_t b = pos_;
    while (pos_ < s_.size() && !IsSpace(s_[pos_]) &&
           !(stop_at_comma && s_[pos_] == ',')) {
      ++pos_;
    }
    return s_.substr(b, pos_ - b);
  }

  // Consumes a ',' (after optional spaces) if there is one.
  bool Comma() {
    SkipSpace();
    if (pos_ < s_.size() && s_[pos_] == ',') {
      ++pos_;
      return true;
    }
    return false;
  }

  std::string_view Rest() {
    SkipSpace();
    return TrimBlanks(s_.substr(pos_));
  }

 private:
  void SkipSpace() {
    while (pos_ < s_.size() && IsSpace(s_[pos_])) ++pos_;
  }

  std::string_view s_;
  size_t pos_ = 0;
};

// A Fortran-printed real. `what` says where it is, for the message.
double ParseNumber(std::string_view tok, const std::string& path, int line,
                   const std::string& what) {
  if (tok.find('*') != std::string_view::npos) {
    Fail(path, line,
         "overflow field '" + std::string(tok) +
             "' (OpenFAST could not print the value) in " + what);
  }
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;  // from_chars rejects a leading '+'
  double v = 0;
  std::from_chars_result r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr != e && (*r.ptr == '+' || *r.ptr == '-') &&
      r.ptr + 1 != e &&
      std::all_of(r.ptr + 1, e, [](char c) { return c >= '0' && c <= '9'; })) {
    // Fortran drops the 'E' of three-digit exponents: 1.234-100.
    std::string with_e(b, r.ptr);
    with_e += 'E';
    with_e.append(r.ptr, e);
    const char* we = with_e.data() + with_e.size();
    r = std::from_chars(with_e.data(), we, v);
    if (r.ec == std::errc() && r.ptr == we) r.ptr = e;
  }
  if (r.ec == std::errc::result_out_of_range) {
    Fail(path, line,
         "number '" + std::string(tok) + "' out of range in " + what);
  }
  if (r.ec != std::errc() || r.ptr != e) {
    Fail(path, line,
         "expected a number in " + what + ", got '" + std::string(tok) + "'");
  }
  if (!std::isfinite(v)) {
    Fail(path, line, "non-finite value '" + std::string(tok) + "' in " + what);
  }
  return v;
}

int ParseInt(std::string_view tok, const std::string& path, int line,
             const std::string& what) {
  if (tok.find('*') != std::string_view::npos) {
    Fail(path, line,
         "overflow field '" + std::string(tok) +
             "' (OpenFAST could not print the value) in " + what);
  }
  int v = 0;
  const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc() || p != tok.data() + tok.size()) {
    Fail(path, line,
         "expected an integer in " + what + ", got '" + std::string(tok) + "'");
  }
  return v;
}

bool IsInteger(std::string_view tok) {
  if (tok.empty()) return false;
  return std::all_of(tok.begin(), tok.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

// `NAME: R x C`, the header of a matrix block.
bool IsBlockHeader(std::string_view t, std::string* name, int* rows,
                   int* cols) {
  const size_t colon = t.find(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  Tokenizer tk(t.substr(colon + 1));
  const std::string_view r = tk.Next(), x = tk.Next(), c = tk.Next();
  // (At most 9 digits: stoi cannot overflow.)
  if (!IsInteger(r) || x != "x" || !IsInteger(c) || !tk.Rest().empty() ||
      r.size() > 9 || c.size() > 9) {
    return false;
  }
  *name = std::string(TrimBlanks(t.substr(0, colon)));
  *rows = std::stoi(std::string(r));
  *cols = std::stoi(std::string(c));
  return true;
}

// The header lines the reader uses, in the order of kHeaderKeys.
enum HeaderField {
  kRotorSpeed,
  kAzimuth,
  kWindSpeed,
  kNumStates,
  kNumDiscreteStates,
  kNumConstraintStates,
  kNumInputs,
  kNumOutputs,
  kNumHeaderKeys
};
struct HeaderKey {
  const char* key;
  bool required;  // only Wind Speed is missing from old files
  bool count;     // a non-negative integer, else a real
};
constexpr HeaderKey kHeaderKeys[kNumHeaderKeys] = {
    {"Rotor Speed:", true, false},
    {"Azimuth:", true, false},
    {"Wind Speed:", false, false},
    {"Number of continuous states:", true, true},
    {"Number of discrete states:", true, true},
    {"Number of constraint states:", true, true},
    {"Number of inputs:", true, true},
    {"Number of outputs:", true, true},
};

class LinParser {
 public:
  LinParser(std::string path, const std::string& text)
      : path_(std::move(path)) {
    size_t b = 0;
    while (b < text.size()) {
      size_t e = text.find('\n', b);
      if (e == std::string::npos) e = text.size();
      lines_.emplace_back(text.data() + b, e - b);
      b = e + 1;
    }
  }

  LinFile Parse() {
    file_.path = path_;
    size_t i = 0;
    while (i < lines_.size()) {
      const std::string_view t = TrimBlanks(lines_[i]);
      const int number = static_cast<int>(i) + 1;
      std::string name;
      int rows = 0, cols = 0;
      if (t.empty()) {
        ++i;
      } else if (StartsWith(t, "Order of ")) {
        EndHeader(number);
        i = ParseTable(i, std::string(t));
      } else if (t == "Linearized state matrices:" ||
                 t == "Jacobian matrices:") {
        EndHeader(number);
        EndTables(number);
        ++i;
      } else if (IsBlockHeader(t, &name, &rows, &cols)) {
        EndHeader(number);
        EndTables(number);
        i = ParseBlock(i, name, rows, cols);
      } else if (!header_done_) {
        ParseHeaderLine(t, number);
        ++i;
      } else {
        // A row where the previous table or block should have ended?
        const char c0 = t[0];
        if (!last_item_.empty() && ((c0 >= '0' && c0 <= '9') || c0 == '-' ||
                                    c0 == '+' || c0 == '.' || c0 == '*')) {
          Fail(path_, number,
               last_item_ + " has more rows than the header announces: '" +
                   std::string(t) + "'");
        }
        Fail(path_, number,
             "unexpected line '" + std::string(t) +
                 "' (expected a table, 'Linearized state matrices:' or a "
                 "matrix block)");
      }
    }
    const int last = LastLine();
    EndHeader(last, /*at_eof=*/true);
    EndTables(last);
    RequireBlock("A", n_x_ > 0, n_x_, n_x_, &file_.A);
    RequireBlock("B", n_x_ > 0 && n_u_ > 0, n_x_, n_u_, &file_.B);
    RequireBlock("C", n_y_ > 0 && n_x_ > 0, n_y_, n_x_, &file_.C);
    RequireBlock("D", n_y_ > 0 && n_u_ > 0, n_y_, n_u_, &file_.D);
    return std::move(file_);
  }

 private:
  int LastLine() const { return static_cast<int>(lines_.size()); }

  void ParseHeaderLine(std::string_view t, int number) {
    for (int k = 0; k < kNumHeaderKeys; ++k) {
      const std::string_view key = kHeaderKeys[k].key;
      if (!StartsWith(t, key)) continue;
      if (header_line_[k] != 0) {
        Fail(path_, number,
             "duplicate header line '" + std::string(key) +
                 "' (first at line " + std::to_string(header_line_[k]) + ")");
      }
      header_line_[k] = number;
      Tokenizer tk(t.substr(key.size()));
      const std::string_view tok = tk.Next();
      const std::string what = "header line '" + std::string(key) + "'";
      if (tok.empty()) Fail(path_, number, "missing value in " + what);
      if (kHeaderKeys[k].count) {
        const int n = ParseInt(tok, path_, number, what);
        if (n < 0) Fail(path_, number, "negative count in " + what);
        header_value_[k] = n;
      } else {
        header_value_[k] = ParseNumber(tok, path_, number, what);
      }
      return;
    }
    // Other header lines (versions, description, time) are not needed.
  }

  // The header ends at the first table or block; check what it gave.
  void EndHeader(int number, bool at_eof = false) {
    if (header_done_) return;
    for (int k = 0; k < kNumHeaderKeys; ++k) {
      if (kHeaderKeys[k].required && header_line_[k] == 0) {
        Fail(path_, number,
             std::string(at_eof ? "file ends" : "header ends") +
                 " without the required line '" + kHeaderKeys[k].key + "'");
      }
    }
    header_done_ = true;
    file_.rotor_speed_radps = header_value_[kRotorSpeed];
    file_.azimuth_rad = header_value_[kAzimuth];
    file_.has_wind_speed = header_line_[kWindSpeed] != 0;
    file_.wind_speed_mps = header_value_[kWindSpeed];
    n_x_ = static_cast<int>(header_value_[kNumStates]);
    n_xd_ = static_cast<int>(header_value_[kNumDiscreteStates]);
    n_z_ = static_cast<int>(header_value_[kNumConstraintStates]);
    n_u_ = static_cast<int>(header_value_[kNumInputs]);
    n_y_ = static_cast<int>(header_value_[kNumOutputs]);
  }

  // The tables end at the first matrix block; check the required ones.
  void EndTables(int number) {
    if (tables_done_) return;
    tables_done_ = true;
    auto require = [&](const char* title, int count, const char* what) {
      if (count > 0 && table_line_.count(title) == 0) {
        Fail(path_, number,
             std::string("missing table '") + title + "' (the header says " +
                 std::to_string(count) + " " + what + ")");
      }
    };
    require("Order of continuous states:", n_x_, "continuous states");
    require("Order of inputs:", n_u_, "inputs");
    require("Order of outputs:", n_y_, "outputs");
  }

  // Parses the table whose title is at line index `i`; returns the index of
  // the line after it.
  size_t ParseTable(size_t i, const std::string& title) {
    const int number = static_cast<int>(i) + 1;
    if (tables_done_) {
      Fail(path_, number, "table '" + title + "' after the matrices");
    }
    int count = 0;
    const char* what = nullptr;
    std::vector<LinEntry>* out = nullptr;
    if (title == "Order of continuous states:") {
      count = n_x_, what = "continuous states", out = &file_.states;
    } else if (title == "Order of continuous state derivatives:") {
      count = n_x_, what = "continuous states";
    } else if (title == "Order of discrete states:") {
      count = n_xd_, what = "discrete states";
    } else if (title == "Order of constraint states:") {
      count = n_z_, what = "constraint states";
    } else if (title == "Order of inputs:") {
      count = n_u_, what = "inputs", out = &file_.inputs;
    } else if (title == "Order of outputs:") {
      count = n_y_, what = "outputs", out = &file_.outputs;
    } else {
      Fail(path_, number, "unknown table '" + title + "'");
    }
    const auto [it, inserted] = table_line_.emplace(title, number);
    if (!inserted) {
      Fail(path_, number,
           "second table '" + title + "' (first at line " +
               std::to_string(it->second) + ")");
    }
    const std::string expected =
        "(the header says " + std::to_string(count) + " " + what + ")";
    if (i + 2 >= lines_.size()) {
      Fail(path_, LastLine(),
           "unexpected end of file in the column headings of table '" + title +
               "' " + expected);
    }
    // Old files have no derivative-order column; the heading says which.
    const bool has_order =
        lines_[i + 1].find("Derivative Order") != std::string_view::npos;
    std::vector<LinEntry> entries;
    entries.reserve(std::min<size_t>(count, lines_.size() - i));
    for (int k = 0; k < count; ++k) {
      const size_t li = i + 3 + k;
      if (li >= lines_.size()) {
        Fail(path_, LastLine(),
             "unexpected end of file in table '" + title + "' after " +
                 std::to_string(k) + " of " + std::to_string(count) + " rows " +
                 expected);
      }
      entries.push_back(ParseRow(li, has_order, k + 1, title, expected));
    }
    if (out != nullptr) *out = std::move(entries);
    last_item_ = "table '" + title + "' " + expected;
    return i + 3 + count;
  }

  LinEntry ParseRow(size_t li, bool has_order, int index,
                    const std::string& title, const std::string& expected) {
    const int number = static_cast<int>(li) + 1;
    const std::string_view t = TrimBlanks(lines_[li]);
    const std::string row =
        "row " + std::to_string(index) + " of table '" + title + "'";
    Tokenizer tk(t);
    const std::string_view index_tok = tk.Next();
    if (!IsInteger(index_tok)) {
      Fail(path_, number,
           "expected " + row + " " + expected + ", got '" + std::string(t) +
               "'");
    }
    if (ParseInt(index_tok, path_, number, row) != index) {
      Fail(path_, number,
           row + " is numbered " + std::string(index_tok) + ", expected " +
               std::to_string(index));
    }
    LinEntry e;
    e.line = number;
    const std::string op_what = "the operating point of " + row;
    e.op = ParseNumber(tk.Next(true), path_, number, op_what);
    // Orientations are printed as three comma-separated values; the entry
    // keeps the first.
    if (tk.Comma()) {
      ParseNumber(tk.Next(true), path_, number, op_what);
      if (!tk.Comma()) {
        Fail(path_, number,
             "expected three comma-separated values in " + op_what);
      }
      ParseNumber(tk.Next(true), path_, number, op_what);
    }
    const std::string_view flag = tk.Next();
    if (flag != "T" && flag != "F") {
      Fail(path_, number,
           "expected T or F (rotating frame?) in " + row + ", got '" +
               std::string(flag) + "'");
    }
    e.rotating_frame = flag == "T";
    if (has_order) {
      const std::string_view order = tk.Next();
      if (order.empty()) {
        Fail(path_, number, "missing derivative order in " + row);
      }
      e.derivative_order =
          ParseInt(order, path_, number, "the derivative order of " + row);
    }
    e.description = std::string(tk.Rest());
    if (e.description.empty()) {
      Fail(path_, number, "missing description in " + row);
    }
    return e;
  }

  // Parses (A, B, C, D) or skips (any other name) the block whose header is
  // at line index `i`; returns the index of the line after it.
  size_t ParseBlock(size_t i, const std::string& name, int rows, int cols) {
    const int number = static_cast<int>(i) + 1;
    const std::string block = "block '" + name + ": " + std::to_string(rows) +
                              " x " + std::to_string(cols) + "'";
    Eigen::MatrixXd* out = nullptr;
    int want_rows = 0, want_cols = 0;
    std::string dims;
    if (name == "A") {
      out = &file_.A, want_rows = n_x_, want_cols = n_x_;
      dims = "states x states";
    } else if (name == "B") {
      out = &file_.B, want_rows = n_x_, want_cols = n_u_;
      dims = "states x inputs";
    } else if (name == "C") {
      out = &file_.C, want_rows = n_y_, want_cols = n_x_;
      dims = "outputs x states";
    } else if (name == "D") {
      out = &file_.D, want_rows = n_y_, want_cols = n_u_;
      dims = "outputs x inputs";
    }
    if (out != nullptr) {
      if (rows != want_rows || cols != want_cols) {
        Fail(path_, number,
             block + " does not match the header: expected " + name + ": " +
                 std::to_string(want_rows) + " x " + std::to_string(want_cols) +
                 " (" + dims + ")");
      }
      const auto [it, inserted] = block_line_.emplace(name, number);
      if (!inserted) {
        Fail(path_, number,
             "second " + block + " (first at line " +
                 std::to_string(it->second) + ")");
      }
    }
    // A row of a block with no columns is not written. The size check comes
    // before the allocation, which a corrupt header could make huge.
    const int row_lines = cols > 0 ? rows : 0;
    const size_t available = lines_.size() - i - 1;
    if (static_cast<size_t>(row_lines) > available) {
      Fail(path_, LastLine(),
           "unexpected end of file in " + block + " after " +
               std::to_string(available) + " of " + std::to_string(rows) +
               " rows");
    }
    if (out != nullptr) out->setZero(rows, cols);
    for (int r = 0; out != nullptr && r < row_lines; ++r) {
      const size_t li = i + 1 + r;
      const int row_number = static_cast<int>(li) + 1;
      const std::string_view t = TrimBlanks(lines_[li]);
      std::string dummy;
      int dr = 0, dc = 0;
      if (t.empty() || IsBlockHeader(t, &dummy, &dr, &dc)) {
        Fail(path_, row_number,
             block + " ends after " + std::to_string(r) + " of " +
                 std::to_string(rows) + " rows");
      }
      Tokenizer tk(t);
      int c = 0;
      for (std::string_view tok = tk.Next(); !tok.empty(); tok = tk.Next()) {
        if (c == cols) {
          Fail(path_, row_number,
               "row " + std::to_string(r + 1) + " of " + block +
                   " has more than " + std::to_string(cols) + " values");
        }
        (*out)(r, c) = ParseNumber(tok, path_, row_number,
                                   name + " row " + std::to_string(r + 1) +
                                       ", column " + std::to_string(c + 1));
        ++c;
      }
      if (c != cols) {
        Fail(path_, row_number,
             "row " + std::to_string(r + 1) + " of " + block + " has " +
                 std::to_string(c) + " values, expected " +
                 std::to_string(cols));
      }
    }
    last_item_ = block;
    return i + 1 + row_lines;
  }

  void RequireBlock(const std::string& name, bool required, int rows, int cols,
                    Eigen::MatrixXd* m) {
    if (block_line_.count(name) != 0) return;
    if (required) {
      Fail(path_, LastLine(),
           "missing block '" + name + ": " + std::to_string(rows) + " x " +
               std::to_string(cols) + "' (the file ends here)");
    }
    m->setZero(rows, cols);
  }

  const std::string path_;
  std::vector<std::string_view> lines_;  // views into the caller's text
  LinFile file_;
  bool header_done_ = false;
  bool tables_done_ = false;
  int header_line_[kNumHeaderKeys] = {};
  double header_value_[kNumHeaderKeys] = {};
  int n_x_ = 0, n_xd_ = 0, n_z_ = 0, n_u_ = 0, n_y_ = 0;
  std::map<std::string, int> table_line_;
  std::map<std::string, int> block_line_;
  std::string last_item_;  // the last table or block, for messages
};

// Prefix match with the delimiter rule of LinSelection.
bool PrefixMatches(const std::string& description, const std::string& prefix) {
  if (description.compare(0, prefix.size(), prefix) != 0) return false;
  if (description.size() == prefix.size()) return true;
  const char next = description[prefix.size()];
  return next == ',' || next == ' ' || next == '(';
}

// Indices of the entries the prefixes select, in prefix order.
std::vector<int> Select(const LinFile& file,
                        const std::vector<LinEntry>& entries,
                        const std::vector<std::string>& prefixes,
                        const std::string& kind) {
  std::vector<int> out;
  for (size_t j = 0; j < prefixes.size(); ++j) {
    std::vector<int> hits;
    for (size_t i = 0; i < entries.size(); ++i) {
      if (PrefixMatches(entries[i].description, prefixes[j])) {
        hits.push_back(static_cast<int>(i));
      }
    }
    if (hits.empty()) {
      Fail(file.path, 0,
           kind + " prefix '" + prefixes[j] + "' matches no " + kind +
               " description");
    }
    if (hits.size() > 1) {
      std::string at;
      for (int h : hits) {
        at += (at.empty() ? "" : ", ") + std::to_string(entries[h].line);
      }
      Fail(file.path, 0,
           kind + " prefix '" + prefixes[j] + "' matches " +
               std::to_string(hits.size()) + " " + kind + "s (lines " + at +
               "); it must match exactly one");
    }
    const auto dup = std::find(out.begin(), out.end(), hits[0]);
    if (dup != out.end()) {
      Fail(file.path, entries[hits[0]].line,
           kind + " prefixes '" + prefixes[dup - out.begin()] + "' and '" +
               prefixes[j] + "' select the same " + kind);
    }
    out.push_back(hits[0]);
  }
  return out;
}

void CheckSameEntries(const LinFile& a, const LinFile& b,
                      const std::vector<LinEntry>& ea,
                      const std::vector<LinEntry>& eb,
                      const std::string& kind) {
  if (ea.size() != eb.size()) {
    Fail(b.path, 0,
         "mixed " + kind + " orderings: " + std::to_string(eb.size()) + " " +
             kind + "s here, " + std::to_string(ea.size()) + " in " + a.path);
  }
  for (size_t i = 0; i < ea.size(); ++i) {
    if (ea[i].description != eb[i].description) {
      Fail(b.path, eb[i].line,
           "mixed " + kind + " orderings: " + kind + " " +
               std::to_string(i + 1) + " is '" + eb[i].description +
               "' here but '" + ea[i].description + "' in " + a.path + ":" +
               std::to_string(ea[i].line));
    }
  }
}

void CheckShape(const LinFile& f, const Eigen::MatrixXd& m, int rows, int cols,
                const char* name) {
  if (m.rows() != rows || m.cols() != cols) {
    Fail(f.path, 0,
         std::string(name) + " is " + std::to_string(m.rows()) + " x " +
             std::to_string(m.cols()) + ", expected " + std::to_string(rows) +
             " x " + std::to_string(cols) + " from the tables");
  }
}

Eigen::VectorXd Ops(const std::vector<LinEntry>& entries) {
  Eigen::VectorXd v(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) v(i) = entries[i].op;
  return v;
}

void CheckSelectionSizes(const LinSelection& s, const std::string& where) {
  auto check = [&](size_t prefixes, size_t names, const char* kind) {
    if (prefixes != names) {
      Fail(where, 0,
           std::string("the selection has ") + std::to_string(prefixes) + " " +
               kind + " prefixes but " + std::to_string(names) + " names");
    }
  };
  check(s.state_prefixes.size(), s.state_names.size(), "state");
  check(s.input_prefixes.size(), s.input_names.size(), "input");
  check(s.output_prefixes.size(), s.output_names.size(), "output");
}

}  // namespace

LinFile ReadLinFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return LinParser(path, text.str()).Parse();
}

std::optional<double> LinOutputSiScale(const std::string& description) {
  const std::string_view d = TrimBlanks(description);
  if (d.empty() || d.back() != ')') return std::nullopt;
  const size_t open = d.rfind('(');
  if (open == std::string_view::npos) return std::nullopt;
  double scale = 0;
  const std::string unit(TrimBlanks(d.substr(open + 1, d.size() - open - 2)));
  if (!OpenFastUnitToSi(unit, &scale)) return std::nullopt;
  return scale;
}

LinSelection LinSelection::PaperDefault() {
  LinSelection s;
  s.state_prefixes = {
      "ED First time derivative of Platform pitch tilt rotation DOF",
      "ED Platform pitch tilt rotation DOF",
      "ED First time derivative of 1st tower fore-aft bending mode DOF",
      "ED 1st tower fore-aft bending mode DOF",
      "ED First time derivative of Variable speed generator DOF",
  };
  s.state_names.assign(StateNames().begin(), StateNames().end());
  s.input_prefixes = {"IfW Extended input: horizontal wind speed",
                      "ED Generator torque",
                      "ED Extended input: collective blade-pitch command"};
  s.input_names.assign(InputNames().begin(), InputNames().end());
  for (const OpenFastChannel& ch : PaperOutputChannels()) {
    s.output_prefixes.push_back(ch.openfast);
    s.output_names.push_back(ch.fowtccd);
    s.output_optional.push_back(ch.optional);
  }
  return s;
}

LinSelection LinSelection::Resolved(const LinFile& file) const {
  LinSelection r = *this;
  r.output_optional.clear();
  if (output_optional.empty()) return r;
  if (output_optional.size() != output_prefixes.size()) {
    Fail(file.path, 0,
         "the selection has " + std::to_string(output_prefixes.size()) +
             " output prefixes but " + std::to_string(output_optional.size()) +
             " optional flags");
  }
  r.output_prefixes.clear();
  r.output_names.clear();
  for (size_t j = 0; j < output_prefixes.size(); ++j) {
    const bool present = std::any_of(
        file.outputs.begin(), file.outputs.end(), [&](const LinEntry& e) {
          return PrefixMatches(e.description, output_prefixes[j]);
        });
    if (!present && output_optional[j]) continue;
    r.output_prefixes.push_back(output_prefixes[j]);
    if (j < output_names.size()) r.output_names.push_back(output_names[j]);
  }
  return r;
}

LinearPoint AverageAndReduce(const std::vector<LinFile>& files,
                             const LinSelection& requested,
                             std::vector<std::string>* state_names) {
  if (files.empty()) {
    throw InputError("AverageAndReduce: no .lin files to average");
  }
  const LinFile& f0 = files[0];
  CheckSelectionSizes(requested, f0.path);
  const LinSelection selection = requested.Resolved(f0);
  const int n = static_cast<int>(f0.states.size());
  const int m = static_cast<int>(f0.inputs.size());
  const int p = static_cast<int>(f0.outputs.size());

  // 1. Plain average (see the header for why it is the MBC3 one here).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n),
                  B = Eigen::MatrixXd::Zero(n, m);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(p, n),
                  D = Eigen::MatrixXd::Zero(p, m);
  Eigen::VectorXd xop = Eigen::VectorXd::Zero(n),
                  uop = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd yop = Eigen::VectorXd::Zero(p);
  for (const LinFile& f : files) {
    CheckSameEntries(f0, f, f0.states, f.states, "state");
    CheckSameEntries(f0, f, f0.inputs, f.inputs, "input");
    CheckSameEntries(f0, f, f0.outputs, f.outputs, "output");
    if (f.has_wind_speed != f0.has_wind_speed) {
      Fail(f.path, 0,
           std::string(f.has_wind_speed ? "has a Wind Speed line and "
                                        : "lacks the Wind Speed line of ") +
               f0.path + (f.has_wind_speed ? " does not" : ""));
    }
    if (f.has_wind_speed &&
        std::abs(f.wind_speed_mps - f0.wind_speed_mps) > kWindTolerance) {
      Fail(f.path, 0,
           "Wind Speed " + Num(f.wind_speed_mps) + " m/s differs from " +
               Num(f0.wind_speed_mps) + " m/s in " + f0.path +
               "; files averaged together must share one wind speed");
    }
    CheckShape(f, f.A, n, n, "A");
    CheckShape(f, f.B, n, m, "B");
    CheckShape(f, f.C, p, n, "C");
    A += f.A;
    B += f.B;
    C += f.C;
    // A file without outputs or inputs may have no D at all.
    if (f.D.size() != 0 || p * m != 0) {
      CheckShape(f, f.D, p, m, "D");
      D += f.D;
    }
    xop += Ops(f.states);
    uop += Ops(f.inputs);
    yop += Ops(f.outputs);
  }
  const double inv = 1.0 / static_cast<double>(files.size());
  A *= inv, B *= inv, C *= inv, D *= inv;
  xop *= inv, uop *= inv, yop *= inv;  // the azimuth op is deleted below

  // 2.-3. Azimuth, selections.
  int azimuth = -1;
  for (int i = 0; i < n; ++i) {
    if (!PrefixMatches(f0.states[i].description, kAzimuthPrefix)) continue;
    if (azimuth >= 0) {
      Fail(f0.path, f0.states[i].line,
           std::string("second generator azimuth state '") + kAzimuthPrefix +
               "' (first at line " + std::to_string(f0.states[azimuth].line) +
               ")");
    }
    azimuth = i;
  }
  const std::vector<int> ks =
      Select(f0, f0.states, selection.state_prefixes, "state");
  const std::vector<int> us =
      Select(f0, f0.inputs, selection.input_prefixes, "input");
  const std::vector<int> ys =
      Select(f0, f0.outputs, selection.output_prefixes, "output");
  for (size_t j = 0; j < ks.size(); ++j) {
    if (ks[j] == azimuth) {
      Fail(f0.path, f0.states[azimuth].line,
           "state prefix '" + selection.state_prefixes[j] +
               "' selects the generator azimuth, which is always deleted "
               "(it has no equilibrium)");
    }
  }
  if (files.size() > 1) {
    auto fixed = [&](const std::vector<LinEntry>& e, const std::vector<int>& s,
                     const char* kind) {
      for (int i : s) {
        if (e[i].rotating_frame) {
          Fail(f0.path, e[i].line,
               std::string(kind) + " '" + e[i].description +
                   "' is in the rotating frame: averaging it over azimuth "
                   "needs the MBC3 transform, which this reader does not do");
        }
      }
    };
    fixed(f0.states, ks, "state");
    fixed(f0.inputs, us, "input");
    fixed(f0.outputs, ys, "output");
  }

  // 4. State reduction.
  std::vector<int> dropped;
  for (int i = 0; i < n; ++i) {
    if (i == azimuth || std::find(ks.begin(), ks.end(), i) != ks.end())
      continue;
    if (selection.reduction == StateReduction::kResidualize &&
        (A.row(i).array() == 0).all() && (A.col(i).array() == 0).all()) {
      continue;  // uncoupled: truncation is exact for the others
    }
    dropped.push_back(i);
  }
  LinearPoint out;
  out.A = A(ks, ks);
  out.B = B(ks, us);
  out.C = C(ys, ks);
  out.D = D(ys, us);
  if (selection.reduction == StateReduction::kResidualize && !dropped.empty()) {
    if (files.size() > 1) {
      for (int i : dropped) {
        if (f0.states[i].rotating_frame) {
          Fail(f0.path, f0.states[i].line,
               "cannot residualize rotating-frame state '" +
                   f0.states[i].description +
                   "' averaged over azimuth (needs MBC3); use truncation");
        }
      }
    }
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A(dropped, dropped));
    const double rcond = lu.rcond();
    if (!(rcond > kMinResidualizeRcond)) {
      Fail(f0.path, 0,
           "cannot residualize: A_dd of the " + std::to_string(dropped.size()) +
               " dropped states is singular or ill-conditioned (reciprocal "
               "condition number " +
               Num(rcond) +
               "); use truncation (StateReduction::kTruncate) or keep more "
               "states");
    }
    const Eigen::MatrixXd a_kd = A(ks, dropped);
    const Eigen::MatrixXd c_d = C(ys, dropped);
    const Eigen::MatrixXd inv_a_dk = lu.solve(A(dropped, ks).eval());
    const Eigen::MatrixXd inv_b_d = lu.solve(B(dropped, us).eval());
    out.A -= a_kd * inv_a_dk;
    out.B -= a_kd * inv_b_d;
    out.C -= c_d * inv_a_dk;
    out.D -= c_d * inv_b_d;
  }
  out.xop = xop(ks);
  out.uop = uop(us);
  out.yop = yop(ys);

  // 5. Output units.
  for (size_t j = 0; j < ys.size(); ++j) {
    const LinEntry& e = f0.outputs[ys[j]];
    const std::optional<double> scale = LinOutputSiScale(e.description);
    if (!scale) {
      Fail(f0.path, e.line,
           "output '" + e.description +
               "' has no unit fowtccd can convert to SI (expected a "
               "description ending in e.g. '(kN)', '(deg)', '(rpm)')");
    }
    out.C.row(j) *= *scale;
    out.D.row(j) *= *scale;
    out.yop(j) *= *scale;
  }
  out.wind_mps = f0.has_wind_speed ? f0.wind_speed_mps : 0.0;
  if (state_names != nullptr) {
    state_names->clear();
    for (int i : ks) state_names->push_back(f0.states[i].description);
  }
  return out;
}

LinearModelSet ReadLinFolder(const std::string& folder,
                             const LinSelection& selection) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) Fail(folder, 0, "not a folder");
  // name -> azimuth index -> path
  std::map<std::string, std::map<int, std::string>> groups;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const fs::path& path = it->path();
    if (path.extension() != ".lin" || !it->is_regular_file(ec)) continue;
    const std::string stem = path.stem().string();
    const size_t dot = stem.rfind('.');
    const std::string index =
        dot == std::string::npos ? "" : stem.substr(dot + 1);
    if (!IsInteger(index) || index.size() > 6 || std::stoi(index) < 1) {
      Fail(path.string(), 0,
           "file name is not of the form name.K.lin (K = azimuth index 1, 2, "
           "...)");
    }
    const auto [where, inserted] =
        groups[stem.substr(0, dot)].emplace(std::stoi(index), path.string());
    if (!inserted) {
      Fail(path.string(), 0, "same azimuth index as " + where->second);
    }
  }
  if (ec) Fail(folder, 0, "cannot list the folder: " + ec.message());
  if (groups.empty()) Fail(folder, 0, "no .lin files in the folder");

  struct Group {
    std::string name;
    LinearPoint point;
  };
  std::vector<Group> points;
  std::optional<LinSelection> resolved;  // on the first file read
  for (const auto& [name, by_index] : groups) {
    int k = 1;
    for (const auto& entry : by_index) {
      if (entry.first != k) {
        Fail(folder, 0,
             "group '" + name + "' has files up to " + name + "." +
                 std::to_string(by_index.rbegin()->first) + ".lin but " + name +
                 "." + std::to_string(k) + ".lin is missing");
      }
      ++k;
    }
    std::vector<LinFile> files;
    for (const auto& entry : by_index)
      files.push_back(ReadLinFile(entry.second));
    if (!files[0].has_wind_speed) {
      Fail(files[0].path, 0,
           "no Wind Speed line; cannot order the models (read old-format "
           "files one by one with ReadLinFile)");
    }
    if (!resolved) resolved = selection.Resolved(files[0]);
    points.push_back({name, AverageAndReduce(files, *resolved)});
  }
  std::stable_sort(points.begin(), points.end(),
                   [](const Group& a, const Group& b) {
                     return a.point.wind_mps < b.point.wind_mps;
                   });
  LinearModelSet set;
  set.source = folder;
  set.state_names = selection.state_names;
  set.input_names = selection.input_names;
  set.output_names = resolved->output_names;
  for (size_t k = 0; k < points.size(); ++k) {
    if (k > 0 && points[k].point.wind_mps - points[k - 1].point.wind_mps <=
                     kWindTolerance) {
      Fail(folder, 0,
           "groups '" + points[k - 1].name + "' and '" + points[k].name +
               "' are both at " + Num(points[k].point.wind_mps) + " m/s");
    }
    set.points.push_back(std::move(points[k].point));
  }
  set.Validate();
  return set;
}

}  // namespace fowtccd
