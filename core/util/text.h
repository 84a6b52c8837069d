// Small text helpers shared by the file readers.
#ifndef FOWTCCD_CORE_UTIL_TEXT_H_
#define FOWTCCD_CORE_UTIL_TEXT_H_

#include <string>
#include <string_view>

namespace fowtccd {

// s without leading and trailing blanks (space, tab, carriage return).
std::string_view TrimBlanks(std::string_view s);

// True when s holds only blanks.
bool IsBlank(std::string_view s);

// The whole token as a decimal double (strtod syntax, inf and nan included,
// hexadecimal "0x..." not); false for anything else (empty, blanks, trailing
// characters), leaving *value untouched.
bool ParseDouble(std::string_view token, double* value);

// FNV-1a 64 of the bytes of s as 16 lower-case hex digits:
//   h_0 = 0xcbf29ce484222325,  h_{i+1} = (h_i XOR byte_i) * 0x100000001b3
// (mod 2^64). A fingerprint, not a cryptographic hash.
std::string Fnv1a64Hex(std::string_view s);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_TEXT_H_
