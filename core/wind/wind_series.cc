#include "core/wind/wind_series.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/matio_util.h"
#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {

double WindSeries::Mean() const {
  double s = 0;
  for (double v : speed_mps) s += v;
  return s / speed_mps.size();
}

double WindSeries::StandardDeviation() const {
  const double m = Mean();
  double s = 0;
  for (double v : speed_mps) s += (v - m) * (v - m);
  return std::sqrt(s / speed_mps.size());
}

double WindSeries::At(double t) const {
  if (t <= t_s.front()) return speed_mps.front();
  if (t >= t_s.back()) return speed_mps.back();
  const size_t i = std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin() - 1;
  const double a = (t - t_s[i]) / (t_s[i + 1] - t_s[i]);
  return speed_mps[i] + a * (speed_mps[i + 1] - speed_mps[i]);
}

namespace {
void CheckSample(const std::string& where, double t, double w, double t_prev,
                 bool first) {
  if (!std::isfinite(t) || !std::isfinite(w)) {
    throw InputError(where + ": non-finite time or wind speed");
  }
  if (!first && !(t > t_prev)) {
    throw InputError(where + ": time " + Num(t) + " s does not increase (previous " +
                     Num(t_prev) + " s)");
  }
  if (w < 0) throw InputError(where + ": negative wind speed " + Num(w) + " m/s");
  if (w > 100) {
    throw InputError(where + ": wind speed " + Num(w) +
                     " m/s is not plausible (> 100 m/s)");
  }
}
}  // namespace

void ValidateWindSeries(const WindSeries& w) {
  if (w.t_s.size() != w.speed_mps.size() || w.t_s.size() < 2) {
    throw InputError(w.source + ": a wind series needs two or more samples");
  }
  for (size_t i = 0; i < w.t_s.size(); ++i) {
    CheckSample(w.source + ": sample " + std::to_string(i), w.t_s[i],
                w.speed_mps[i], i ? w.t_s[i - 1] : 0, i == 0);
  }
}

WindSeries ReadWndFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open wind file");
  WindSeries w;
  w.source = path;
  std::string line;
  int n = 0;
  size_t columns = 0;  // of the first data row; every row must match
  int first_row = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string_view text = TrimBlanks(line);
    if (text.empty() || text[0] == '!' || text[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    std::string token;
    while (ss >> token) {
      double x = 0;
      if (!ParseDouble(token, &x) || !std::isfinite(x)) {
        throw InputError(Located(path, n,
                                 "column " + std::to_string(row.size() + 1) +
                                     ": expected a finite number, got '" +
                                     token.substr(0, 40) + "'"));
      }
      row.push_back(x);
    }
    if (columns == 0) {
      if (row.size() < 2) {
        throw InputError(Located(path, n,
                                 "expected 'time speed ...' (two or more "
                                 "columns), got " + std::to_string(row.size())));
      }
      columns = row.size();
      first_row = n;
    } else if (row.size() != columns) {
      throw InputError(Located(path, n,
                               "expected " + std::to_string(columns) +
                                   " columns (as on line " +
                                   std::to_string(first_row) + "), got " +
                                   std::to_string(row.size())));
    }
    CheckSample(path + ":" + std::to_string(n), row[0], row[1],
                w.t_s.empty() ? 0 : w.t_s.back(), w.t_s.empty());
    w.t_s.push_back(row[0]);
    w.speed_mps.push_back(row[1]);
  }
  if (w.t_s.size() < 2) throw InputError(path + ": fewer than two wind samples");
  return w;
}

WindSeries ReadWeisWindMat(const std::string& path) {
  matio::File mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw InputError(path + ": cannot open as a MATLAB file");
  matio::Var chan(Mat_VarRead(mat.get(), "Chan"));
  if (!chan || chan->class_type != MAT_C_STRUCT) {
    throw InputError(path + ": Chan: expected a struct with tt and RtVAvgxh");
  }
  auto field = [&](const char* name) {
    matvar_t* f = Mat_VarGetStructFieldByName(chan.get(), name, 0);
    if (!f || f->class_type != MAT_C_DOUBLE || f->isComplex || !f->data) {
      throw InputError(path + ": Chan." + name + ": expected a real double vector");
    }
    const size_t n = matio::NumElements(f);
    const double* d = static_cast<const double*>(f->data);
    return std::vector<double>(d, d + n);
  };
  WindSeries w;
  w.source = path;
  w.t_s = field("tt");
  w.speed_mps = field("RtVAvgxh");
  if (w.t_s.size() != w.speed_mps.size()) {
    throw InputError(path + ": Chan.tt and Chan.RtVAvgxh differ in length");
  }
  ValidateWindSeries(w);
  return w;
}

WindSeries ReadWindFile(const std::string& path) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".wnd")) return ReadWndFile(path);
  if (ends(".mat")) return ReadWeisWindMat(path);
  throw InputError(path + ": unknown wind file type (expected .wnd or .mat)");
}

WindOnMesh ResampleWind(const WindSeries& w, int nodes, double horizon,
                        double t0) {
  if (nodes < 2) throw InputError("wind mesh needs at least two nodes");
  const double tol = 1e-9 * std::max(1.0, horizon);
  if (t0 < w.t_s.front() - tol || t0 + horizon > w.t_s.back() + tol) {
    throw InputError(w.source + ": horizon [" + Num(t0) + ", " + Num(t0 + horizon) +
                     "] s exceeds the series [" + Num(w.t_s.front()) + ", " +
                     Num(w.t_s.back()) + "] s");
  }
  WindOnMesh m;
  m.t_s = Eigen::VectorXd::LinSpaced(nodes, t0, t0 + horizon);
  m.w_mps.resize(nodes);
  for (int k = 0; k < nodes; ++k) m.w_mps(k) = w.At(m.t_s(k));
  m.dw_dt_mps2.resize(nodes);
  const double h = horizon / (nodes - 1);
  for (int k = 0; k < nodes; ++k) {
    if (k == 0) {
      m.dw_dt_mps2(k) = (m.w_mps(1) - m.w_mps(0)) / h;
    } else if (k == nodes - 1) {
      m.dw_dt_mps2(k) = (m.w_mps(k) - m.w_mps(k - 1)) / h;
    } else {
      m.dw_dt_mps2(k) = (m.w_mps(k + 1) - m.w_mps(k - 1)) / (2 * h);
    }
  }
  return m;
}

}  // namespace fowtccd
