#include "core/io/matlab_lpv.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/io/matio_util.h"
#include "core/io/openfast_units.h"
#include "core/model/fowt_model.h"
#include "core/util/error.h"

namespace fowtccd {

namespace {

using matio::NumElements;

std::string CharData(const matvar_t* v) {
  if (v == nullptr || v->class_type != MAT_C_CHAR || v->data == nullptr) return "";
  const size_t n = NumElements(v);
  std::string s;
  if (v->data_size == 1) {
    s.assign(static_cast<const char*>(v->data), n);
  } else if (v->data_size == 2) {
    const auto* p = static_cast<const uint16_t*>(v->data);
    for (size_t i = 0; i < n; ++i) s.push_back(p[i] < 128 ? char(p[i]) : '?');
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw InputError(path_ + ": " + where + ": " + what);
  }
  Eigen::MatrixXd Matrix(matvar_t* s, size_t idx, const char* field,
                         const std::string& where) const {
    matvar_t* f = Mat_VarGetStructFieldByName(s, field, idx);
    const std::string w = where + "." + field;
    if (f == nullptr) Fail(w, "missing field");
    if (f->class_type != MAT_C_DOUBLE || f->isComplex || f->data == nullptr ||
        f->rank != 2) {
      Fail(w, "expected a real double matrix");
    }
    Eigen::Map<const Eigen::MatrixXd> m(static_cast<const double*>(f->data),
                                        f->dims[0], f->dims[1]);
    if (!m.allFinite()) Fail(w, "has non-finite entries");
    return m;
  }
  Eigen::VectorXd Vector(matvar_t* s, size_t idx, const char* field, int n,
                         const std::string& where) const {
    Eigen::MatrixXd m = Matrix(s, idx, field, where);
    if (m.size() != n || (m.rows() != 1 && m.cols() != 1)) {
      Fail(where + "." + field, "expected " + std::to_string(n) + " entries, got " +
                                    std::to_string(m.rows()) + " x " +
                                    std::to_string(m.cols()));
    }
    return Eigen::Map<Eigen::VectorXd>(m.data(), n);
  }

 private:
  std::string path_;
};

}  // namespace

LinearModelSet ReadWeisMat(const std::string& path, const MatLayout& layout) {
  matio::File mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InputError(path + ": cannot open as a MATLAB file");
  const Reader r(path);
  matio::Var chan(Mat_VarRead(mat.get(), "Chan"));
  if (!chan) r.Fail("Chan", "variable not found (expected the WEIS LPV export)");
  matio::Var outname(Mat_VarRead(mat.get(), "OutName"));
  if (!outname) r.Fail("OutName", "variable not found");
  if (outname->class_type != MAT_C_CELL) r.Fail("OutName", "expected a cell array");
  std::vector<std::string> names;
  for (size_t i = 0; i < NumElements(outname.get()); ++i) {
    names.push_back(CharData(Mat_VarGetCell(outname.get(), static_cast<int>(i))));
    if (names.back().empty()) {
      r.Fail("OutName{" + std::to_string(i + 1) + "}", "expected a name");
    }
  }
  // Entries: a cell array of structs or a struct array.
  std::vector<std::pair<matvar_t*, size_t>> entries;
  if (chan->class_type == MAT_C_CELL) {
    for (size_t k = 0; k < NumElements(chan.get()); ++k) {
      matvar_t* c = Mat_VarGetCell(chan.get(), static_cast<int>(k));
      if (c == nullptr || c->class_type != MAT_C_STRUCT) {
        r.Fail("Chan{" + std::to_string(k + 1) + "}", "expected a struct");
      }
      entries.push_back({c, 0});
    }
  } else if (chan->class_type == MAT_C_STRUCT) {
    for (size_t k = 0; k < NumElements(chan.get()); ++k) entries.push_back({chan.get(), k});
  } else {
    r.Fail("Chan", "expected a cell array of structs or a struct array");
  }

  // Output selection and units.
  std::vector<int> out_index;
  std::vector<double> out_scale;
  LinearModelSet set;
  set.source = path;
  for (const OpenFastChannel& ch : PaperOutputChannels()) {
    const auto it = std::find(names.begin(), names.end(), ch.openfast);
    if (it == names.end() && ch.optional) continue;
    if (it == names.end()) r.Fail("OutName", std::string("no output '") + ch.openfast + "'");
    double f = 1;
    OpenFastUnitToSi(ch.unit, &f);
    out_index.push_back(static_cast<int>(it - names.begin()));
    out_scale.push_back(f);
    set.output_names.push_back(ch.fowtccd);
  }
  const std::vector<std::string> paper(StateNames().begin(), StateNames().end());
  set.input_names.assign(InputNames().begin(), InputNames().end());
  if (layout.num_inputs != 3) throw InputError(path + ": layout needs 3 inputs");

  for (size_t k = 0; k < entries.size(); ++k) {
    matvar_t* s = entries[k].first;
    const size_t idx = entries[k].second;
    const std::string where = "Chan{" + std::to_string(k + 1) + "}";
    const Eigen::MatrixXd A = r.Matrix(s, idx, "A", where);
    const int n = static_cast<int>(A.rows());
    if (A.cols() != n) r.Fail(where + ".A", "expected a square matrix");
    if (n < 5) r.Fail(where + ".A", "expected at least the five paper states");
    const Eigen::MatrixXd B = r.Matrix(s, idx, "B", where);
    const Eigen::MatrixXd C = r.Matrix(s, idx, "C", where);
    const Eigen::MatrixXd D = r.Matrix(s, idx, "D", where);
    const int p = static_cast<int>(names.size());
    if (B.rows() != n || B.cols() != 3) r.Fail(where + ".B", "expected " + std::to_string(n) + " x 3");
    if (C.rows() != p || C.cols() != n) {
      r.Fail(where + ".C", "expected " + std::to_string(p) + " x " + std::to_string(n) +
                               " (one row per OutName)");
    }
    if (D.rows() != p || D.cols() != 3) r.Fail(where + ".D", "expected " + std::to_string(p) + " x 3");
    const Eigen::VectorXd xop = r.Vector(s, idx, "xop", n, where);
    const Eigen::VectorXd uop = r.Vector(s, idx, "uop", 3, where);
    const Eigen::VectorXd yop = r.Vector(s, idx, "yop", p, where);
    const Eigen::VectorXd ws = r.Vector(s, idx, "WindSpeed", 1, where);

    // State permutation: paper states first, then the remaining ones.
    std::vector<int> perm = layout.paper_state_index;
    for (int i = 0; i < n; ++i) {
      if (std::find(perm.begin(), perm.end(), i) == perm.end()) perm.push_back(i);
    }
    if (static_cast<int>(perm.size()) != n) r.Fail(where, "bad state layout");
    if (k == 0) {
      set.state_names = paper;
      for (int i = 5; i < n; ++i) set.state_names.push_back("hydro_state_" + std::to_string(i - 4));
    } else if (set.num_states() != n) {
      r.Fail(where + ".A", "has " + std::to_string(n) + " states, Chan{1} has " +
                               std::to_string(set.num_states()) + " (P1)");
    }
    LinearPoint lp;
    lp.wind_mps = ws(0);
    lp.A.resize(n, n);
    lp.B.resize(n, 3);
    lp.xop.resize(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) lp.A(i, j) = A(perm[i], perm[j]);
      lp.B.row(i) = B.row(perm[i]);
      lp.xop(i) = xop(perm[i]);
    }
    lp.uop = uop;
    const int q = static_cast<int>(out_index.size());
    lp.C.resize(q, n);
    lp.D.resize(q, 3);
    lp.yop.resize(q);
    for (int o = 0; o < q; ++o) {
      for (int j = 0; j < n; ++j) lp.C(o, j) = out_scale[o] * C(out_index[o], perm[j]);
      lp.D.row(o) = out_scale[o] * D.row(out_index[o]);
      lp.yop(o) = out_scale[o] * yop(out_index[o]);
    }
    set.points.push_back(std::move(lp));
  }
  std::stable_sort(set.points.begin(), set.points.end(),
                   [](const LinearPoint& a, const LinearPoint& b) {
                     return a.wind_mps < b.wind_mps;
                   });
  set.Validate();
  return set;
}

}  // namespace fowtccd
