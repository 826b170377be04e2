// One word for a POSIX shell: as it is when it holds only safe characters, else in single
// quotes. Not a command builder (the sweep's log lines and sbatch scripts use it).
#pragma once

#include <string>

namespace oobleck {

inline std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                        std::string::npos)
    return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace oobleck
