// Well-formed UTF-8, as TOML, JSON and run.h5's UTF-8 strings require: the length of one
// character and the test of a whole text. Not a Unicode library (no normalization, no widths).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

namespace oobleck {

// Bytes of the well-formed character starting at s[k] (1 to 4), 0 if none starts there (a stray
// continuation byte, a truncated sequence, an overlong form, a surrogate, above U+10FFFF).
inline std::size_t utf8_character_length(std::string_view s, std::size_t k) {
  const auto c = static_cast<unsigned char>(s[k]);
  const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
  if (extra < 0 || k + static_cast<std::size_t>(extra) >= s.size()) return 0;
  unsigned long code = extra == 0 ? c : c & (0x3Fu >> extra);
  for (int e = 1; e <= extra; ++e) {
    const auto t = static_cast<unsigned char>(s[k + static_cast<std::size_t>(e)]);
    if ((t >> 6) != 0x2) return 0;
    code = (code << 6) | (t & 0x3F);
  }
  static constexpr unsigned long smallest[] = {0, 0x80, 0x800, 0x10000};
  if (code < smallest[extra] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return static_cast<std::size_t>(extra) + 1;
}

inline bool valid_utf8(std::string_view s) {
  for (std::size_t k = 0; k < s.size();) {
    const std::size_t length = utf8_character_length(s, k);
    if (length == 0) return false;
    k += length;
  }
  return true;
}

// `s` with every byte that starts no well-formed character written \xNN: UTF-8 text to show.
inline std::string utf8_escaped(std::string_view s) {
  std::string out;
  for (std::size_t k = 0; k < s.size();) {
    const std::size_t length = utf8_character_length(s, k);
    if (length > 0) {
      out.append(s.substr(k, length));
      k += length;
      continue;
    }
    char hex[5];
    std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(static_cast<unsigned char>(s[k++])));
    out += hex;
  }
  return out;
}

}  // namespace oobleck
