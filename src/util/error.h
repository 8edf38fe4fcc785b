#pragma once
// Errors that reach the user. Input problems are values, never asserts (STYLE.md habit 5):
// each carries the file and the place so the CLI can print one line and exit with its code.
#include <stdexcept>
#include <string>

namespace fdtess {

// Exit codes, documented in the README and man/fdtess.1.
enum class ExitCode : int {
  kOk = 0,
  kInputError = 1,   // the input file is unreadable, malformed or not a surface we can tessellate
  kUsageError = 2,   // bad command line
  kOutputError = 3,  // the output could not be written (disk full, permission, closed pipe)
  kInterrupted = 130,
};

// A problem with an input file. what() is the whole one-line message: "FILE:PLACE: text".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& place, const std::string& message)
      : std::runtime_error(format(file, place, message)) {}

 private:
  static std::string format(const std::string& file, const std::string& place,
                            const std::string& message) {
    std::string s = file.empty() ? std::string("<stdin>") : file;
    if (!place.empty()) s += ":" + place;
    return s + ": " + message;
  }
};

// A problem writing output.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad option value that the argument parser could not catch by itself.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fdtess
