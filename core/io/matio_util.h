// Small RAII and size helpers over libmatio (internal to the readers of
// MATLAB files: core/io/matlab_lpv.cc, core/wind/wind_series.cc).
#ifndef FOWTCCD_CORE_IO_MATIO_UTIL_H_
#define FOWTCCD_CORE_IO_MATIO_UTIL_H_

#include <matio.h>

#include <cstddef>
#include <memory>

namespace fowtccd::matio {

struct FileCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using File = std::unique_ptr<mat_t, FileCloser>;
using Var = std::unique_ptr<matvar_t, VarFreer>;

// Number of elements of a variable (product of its dimensions).
inline size_t NumElements(const matvar_t* v) {
  size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

}  // namespace fowtccd::matio

#endif  // FOWTCCD_CORE_IO_MATIO_UTIL_H_
