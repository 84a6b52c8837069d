// Small text helpers shared by the file readers.
#ifndef FOWTCCD_CORE_UTIL_TEXT_H_
#define FOWTCCD_CORE_UTIL_TEXT_H_

#include <string_view>

namespace fowtccd {

// s without leading and trailing blanks (space, tab, carriage return).
std::string_view TrimBlanks(std::string_view s);

// True when s holds only blanks.
bool IsBlank(std::string_view s);

// The whole token as a double (strtod syntax, inf and nan included); false
// for anything else (empty, blanks, trailing characters), leaving *value
// untouched.
bool ParseDouble(std::string_view token, double* value);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_TEXT_H_
