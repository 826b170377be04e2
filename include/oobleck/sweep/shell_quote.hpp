// Words for a POSIX shell: shell_quoted for the sweep's log lines, script_word for everything a
// generated script (sbatch) holds. Not a command builder.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace oobleck {

// The characters a word may hold to stand unquoted, for both forms below.
inline constexpr std::string_view kShellPlainCharacters =
    "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%";

// One word for a POSIX shell: as it is when it holds only safe characters, else in single
// quotes. For text shown to a user; a script takes script_word.
inline std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of(kShellPlainCharacters) == std::string::npos) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// What a path, name or value that goes into a generated script may hold.
inline constexpr std::string_view kScriptTextRule =
    "any characters but the control characters U+0000-U+001F, U+007F and U+0080-U+009F";

// Why `value` (of `what`: a key, option or path) cannot go into a generated script, as one message
// naming both and kScriptTextRule; nullopt when it can.
std::optional<std::string> script_text_problem(std::string_view what, std::string_view value);

// `value` as one word that both readers of an sbatch script read back as `value`: bash (or sh)
// and sbatch's own reader of #SBATCH lines. As it is when it holds only safe characters, else in
// double quotes with \ " $ ` escaped (sbatch takes a backslash as an escape even inside single
// quotes, so shell_quoted's form would not do). A control character is refused (a newline ends
// the line, and the text after it would run as a command): InputError naming `what`, the value
// and kScriptTextRule (script_text_problem's message).
std::string script_word(std::string_view what, std::string_view value);

}  // namespace oobleck
