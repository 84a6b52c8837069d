// Errors raised on bad user input (configuration, data files, CLI values).
//
// The libraries never exit or print on bad input: they throw InputError with
// a message that names the file, the line and the field, and what was
// expected. Programmer errors (broken invariants) use assert-style checks.
#ifndef FOWTCCD_CORE_UTIL_ERROR_H_
#define FOWTCCD_CORE_UTIL_ERROR_H_

#include <stdexcept>
#include <string>

namespace fowtccd {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

// Bad usage of a command: a flag that is unknown, repeated, malformed, out
// of range or without effect (the CLI exits 2 for these, 1 for other bad
// input).
class UsageError : public InputError {
 public:
  explicit UsageError(const std::string& message) : InputError(message) {}
};

// "file:line: message" (line <= 0 omits the line).
std::string Located(const std::string& file, int line,
                    const std::string& message);

// Formats a double compactly for messages ("%.6g").
std::string Num(double value);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_ERROR_H_
