// How the two readers of a generated sbatch script take it apart, for tests and the fuzz
// harness: sbatch's reader of #SBATCH lines, and POSIX shell words of one command line.
// Not a shell: only the quoting the script writer may emit is read; anything else is refused.
#pragma once

#include <cctype>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace oobleck::testing {

// The arguments of the #SBATCH lines of `script`, as sbatch reads them (src/sbatch/opt.c,
// _opt_batch_script and _get_argument): lines before the first command; in each, words split at
// blanks, '...' and "..." group, a backslash escapes the next character (inside quotes too), an
// unescaped # outside quotes ends the line. nullopt where sbatch stops with an unmatched quote.
inline std::optional<std::vector<std::string>> sbatch_directives(std::string_view script) {
  std::vector<std::string> args;
  std::size_t at = 0;
  while (at < script.size()) {
    const std::size_t end = std::min(script.find('\n', at), script.size());
    const std::string_view line = script.substr(at, end - at);
    at = end + 1;
    if (line.substr(0, 7) != "#SBATCH") {
      const std::size_t first = line.find_first_not_of(" \t\r\f\v");
      if (first != std::string_view::npos && line[first] != '#') break;  // a command: directives end
      continue;
    }
    std::size_t p = 7;
    while (true) {
      while (p < line.size() && std::isspace(static_cast<unsigned char>(line[p]))) ++p;
      if (p >= line.size()) break;
      std::string word;
      bool any = false, escaped = false;
      char quote = 0;
      for (; p < line.size() && (quote || !std::isspace(static_cast<unsigned char>(line[p]))); ++p) {
        const char c = line[p];
        if (escaped)
          escaped = false;
        else if (c == '\\') {
          escaped = true;
          continue;
        } else if (quote) {
          if (c == quote) {
            quote = 0;
            continue;
          }
        } else if (c == '"' || c == '\'') {
          quote = c;
          continue;
        } else if (c == '#')
          break;
        word += c;
        any = true;
      }
      if (quote) return std::nullopt;  // sbatch: "Unmatched `"` in [...]"
      if (!any) break;                 // a comment: the rest of the line
      args.push_back(word);
      if (p < line.size() && line[p] == '#') break;
    }
  }
  return args;
}

// The words of one shell command line as the writer's quoting makes them: bare words of
// A-Z a-z 0-9 _ - + = . / : , @ %, "..." with \ before \ " $ ` only, and '...'. nullopt for any
// other character outside quotes (an operator, an expansion: something else would run), and
// for "$..." or `...` inside double quotes. A "$SLURM_ARRAY_TASK_ID" word is kept as written.
inline std::optional<std::vector<std::string>> command_words(std::string_view line) {
  const std::string_view bare = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%";
  std::vector<std::string> words;
  std::size_t p = 0;
  while (p < line.size()) {
    if (line[p] == ' ') {
      ++p;
      continue;
    }
    if (line.substr(p, 22) == "\"$SLURM_ARRAY_TASK_ID\"") {
      words.emplace_back("$SLURM_ARRAY_TASK_ID");
      p += 22;
      continue;
    }
    std::string word;
    while (p < line.size() && line[p] != ' ') {
      const char c = line[p++];
      if (bare.find(c) != std::string_view::npos) {
        word += c;
      } else if (c == '\'') {
        const std::size_t close = line.find('\'', p);
        if (close == std::string_view::npos) return std::nullopt;
        word += line.substr(p, close - p);
        p = close + 1;
      } else if (c == '"') {
        for (;; ++p) {
          if (p >= line.size()) return std::nullopt;
          if (line[p] == '"') break;
          if (line[p] == '$' || line[p] == '`') return std::nullopt;  // an expansion
          if (line[p] == '\\' && p + 1 < line.size() &&
              std::string_view("\\\"$`").find(line[p + 1]) != std::string_view::npos)
            ++p;
          word += line[p];
        }
        ++p;
      } else {
        return std::nullopt;
      }
    }
    words.push_back(word);
  }
  return words;
}

}  // namespace oobleck::testing
