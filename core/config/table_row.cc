#include "core/config/table_row.h"

#include <cmath>
#include <sstream>

#include "core/util/error.h"
#include "core/util/text.h"

namespace fowtccd {

bool ReadTableRow(std::string line, const std::string& path, int number, int n,
                  const std::string& columns, double* v) {
  const size_t hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  if (IsBlank(line)) return false;
  std::istringstream tokens(line);
  std::string token;
  const std::string count = n == 3 ? "three" : std::to_string(n);
  int k = 0;
  while (tokens >> token) {
    if (k == n || !ParseDouble(token, &v[k]) || !std::isfinite(v[k])) {
      throw InputError(Located(path, number, "expected " + count + " finite numbers: " + columns));
    }
    ++k;
  }
  if (k != n) {
    throw InputError(Located(path, number, "expected " + count + " numbers: " + columns +
                                               ", got " + std::to_string(k)));
  }
  return true;
}

}  // namespace fowtccd
