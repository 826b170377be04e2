// The case schema, private to src/io: one KeySpec per case-file key (name, type, range, note,
// field) that the reader, flatten() and to_toml() share. Not the reader itself (case_file.cpp).
#pragma once

#include <climits>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "oobleck/io/case_file.hpp"

namespace oobleck::case_schema {

enum class Kind { boolean, integer, real, text, path, choice };

// An interval of accepted numbers; unset ends are unbounded.
struct Bounds {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;

  bool contains(double v) const;
  std::string describe(bool integer) const;  // "> 0", ">= 1 and <= 5", "1 to 5" (integers), "any"
};

using Store = std::function<void(CaseParameters&, const ParameterValue&)>;
using Fetch = std::function<std::optional<ParameterValue>(const CaseParameters&)>;
using Given = std::function<bool(const CaseParameters&)>;

struct KeySpec {
  std::string_view section;  // "" for top-level keys
  std::string_view name;
  Kind kind = Kind::real;
  Bounds bounds;
  std::vector<std::string_view> choices;
  std::string_view note;        // the comment to_toml writes beside the key
  long integer_max = LONG_MAX;  // what the C++ field can hold
  Store store;
  Fetch fetch;  // nullopt: the key has no value (flatten skips it)
  Given given;  // false: absent from the case (to_toml writes it as a comment)

  std::string dotted() const;  // "section.name", or "name" at top level
};

// Every case-file key in the order of interface.md.
const std::vector<KeySpec>& specs();
const KeySpec* find_spec(std::string_view section, std::string_view name);  // nullptr: no such key
std::vector<std::string_view> sections();                                   // in table order
bool is_section(std::string_view name);
std::vector<std::string_view> keys_of(std::string_view section);

std::string join(const std::vector<std::string_view>& items, std::string_view separator, std::string_view before = "",
                 std::string_view after = "");

// Values as TOML text: messages quote them so, and to_toml writes them so.
std::string number_text(double v);
std::string toml_string(std::string_view s);
std::string toml_value(const ParameterValue& v);

}  // namespace oobleck::case_schema
