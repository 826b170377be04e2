#include "oobleck/sweep/shell_quote.hpp"

#include <fmt/format.h>

#include "oobleck/io/output_directory.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

std::optional<std::string> script_text_problem(std::string_view what, std::string_view value) {
  for (std::size_t k = 0; k < value.size(); ++k) {
    const auto c = static_cast<unsigned char>(value[k]);
    if (c < 0x20 || c == 0x7F || c1_control_at(value, k))
      return fmt::format("{} \"{}\" has a control character, which a generated script cannot hold (accepted: {})", what,
                         visible_text(value), kScriptTextRule);
  }
  return std::nullopt;
}

std::string script_word(std::string_view what, std::string_view value) {
  if (const auto problem = script_text_problem(what, value)) throw InputError(*problem);
  if (!value.empty() && value.find_first_not_of(kShellPlainCharacters) == std::string_view::npos)
    return std::string(value);
  std::string out = "\"";
  for (const char c : value) {
    if (c == '\\' || c == '"' || c == '$' || c == '`') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace oobleck
