// The two kinds of failure the command line distinguishes: bad input (exit code 2) and
// solver failure (exit code 3). Not logging: messages are composed where raised.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace oobleck {

// Bad input: a case file, configuration or command-line value. The message names the
// file and line (when known), the key and the accepted range, in one line:
//   "case.toml:7: flow.shear_rate = -1 is out of range (accepted: > 0)"
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(const std::filesystem::path& file, long line, const std::string& message)
      : std::runtime_error(locate(file, line) + message), file_(file), line_(line) {}
  const std::filesystem::path& file() const { return file_; }
  long line() const { return line_; }  // 0 when unknown

  static std::string locate(const std::filesystem::path& file, long line) {
    if (file.empty()) return "";
    std::string s = file.string();  // built with += : GCC 12 warns falsely on the + chain (PR 105329)
    if (line > 0) {
      s += ':';
      s += std::to_string(line);
    }
    s += ": ";
    return s;
  }

 private:
  std::filesystem::path file_;
  long line_ = 0;
};

// The integrator or a linear solve failed (CVODE/IDA/KINSOL error, NaN, runaway overlap).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace oobleck
