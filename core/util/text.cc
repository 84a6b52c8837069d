#include "core/util/text.h"

#include <cstdint>
#include <cstdio>

#include <cstdlib>
#include <string>

namespace fowtccd {

namespace {
constexpr char kBlanks[] = " \t\r";
}  // namespace

std::string_view TrimBlanks(std::string_view s) {
  const size_t b = s.find_first_not_of(kBlanks);
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(kBlanks);
  return s.substr(b, e - b + 1);
}

bool IsBlank(std::string_view s) {
  return s.find_first_not_of(kBlanks) == std::string_view::npos;
}

bool ParseDouble(std::string_view token, double* value) {
  if (token.empty() ||
      token.find_first_of(" \t\r\n\f\v") != std::string_view::npos)
    return false;
  // Decimal only: strtod would also read hex ("0x6" = 6, "0x1p3" = 8).
  if (token.find_first_of("xX") != std::string_view::npos) return false;
  const std::string t(token);  // strtod needs a terminated string
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return false;
  *value = v;
  return true;
}

std::string Fnv1a64Hex(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace fowtccd
