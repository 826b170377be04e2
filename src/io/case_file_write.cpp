// The case as text: is_case_key, flatten()'s key list and to_toml()'s complete, commented case file, both
// read from the KeySpec table of case_schema.cpp. Not the reader (case_file.cpp).
#include "oobleck/io/case_file.hpp"

#include <fmt/format.h>

#include "case_schema.hpp"
#include "oobleck/util/utf8.hpp"

namespace oobleck {

using namespace case_schema;

bool is_case_key(std::string_view dotted) {
  const auto dot = dotted.find('.');
  if (dot == std::string_view::npos) return find_spec("", dotted) != nullptr;
  return find_spec(dotted.substr(0, dot), dotted.substr(dot + 1)) != nullptr;
}

std::vector<std::pair<std::string, ParameterValue>> flatten(const CaseParameters& parameters) {
  std::vector<std::pair<std::string, ParameterValue>> out;
  for (const KeySpec& s : specs())
    if (auto v = s.fetch(parameters)) out.emplace_back(s.dotted(), std::move(*v));
  return out;
}

std::string to_toml(const CaseParameters& parameters) {
  std::string out = "# A resolved oobleck case: every key with its value; commented keys are absent.\n";
  // Quoted and escaped: a newline in the path would end the comment and put the rest into the case.
  if (!parameters.case_file.empty())
    out += fmt::format("# Resolved from {}\n", toml_string(utf8_escaped(parameters.case_file.string())));
  std::string_view section = "";
  for (const KeySpec& s : specs()) {
    if (s.section != section) {
      section = s.section;
      out += fmt::format("\n[{}]\n", section);
    }
    std::string comment(s.note);
    const std::string accepted = s.kind == Kind::choice ? join(s.choices, " | ")
                                 : (s.kind == Kind::real || s.kind == Kind::integer)
                                     ? s.bounds.describe(s.kind == Kind::integer)
                                     : "";
    if (!accepted.empty()) comment = comment.empty() ? accepted : comment + "; " + accepted;
    const std::optional<ParameterValue> value = s.fetch(parameters);
    // An absent key becomes a comment, showing its resolved value when it has one (kt).
    const bool shows_value =
        value && !(std::holds_alternative<std::string>(*value) && std::get<std::string>(*value).empty());
    std::string line = shows_value ? fmt::format("{} = {}", s.name, toml_value(*value)) : fmt::format("{} =", s.name);
    if (!s.given(parameters) || !value) line = "# " + line;
    if (!comment.empty()) line = fmt::format("{:<40} # {}", line, comment);
    out += line + "\n";
  }
  return out;
}

}  // namespace oobleck
