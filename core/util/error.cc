#include "core/util/error.h"

#include <cstdio>

namespace fowtccd {

std::string Located(const std::string& file, int line,
                    const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + message;
}

std::string Num(double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", value);
  return buf;
}

}  // namespace fowtccd
