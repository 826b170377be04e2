// The registry of contact laws: the one list a case's `contact.law` chooses from, and
// the dispatch from a chosen law to code instantiated for it (one visit per slot loop,
// no virtual call per pair). Not a law: each lives in its own file beside this one.
//
// Adding a law: write its file (the interface is in contact_law.hpp), include it here
// and add it to ContactLaw below. Nothing else names a law.
#pragma once

#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "oobleck/contacts/coulomb.hpp"
#include "oobleck/contacts/coulomb_rolling.hpp"

namespace oobleck {

// Every law, the default first: the registry table.
using ContactLaw = std::variant<CoulombLaw, CoulombRollingLaw>;

// The largest history size of any law (fixed-capacity per-slot buffers).
inline constexpr int kMaxContactHistory = [] {
  int h = 0;
  [&]<std::size_t... k>(std::index_sequence<k...>) {
    ((h = std::max(h, std::variant_alternative_t<k, ContactLaw>::history_size)), ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
  return h;
}();

// What the case schema, --help and the docs read about a law.
struct ContactLawInfo {
  std::string_view name, description;
  int history_size;
  std::span<const std::string_view> history_vectors;
  std::span<const LawKey> keys;
};
const std::vector<ContactLawInfo>& contact_laws();
const ContactLawInfo& contact_law_info(std::string_view name);  // throws std::invalid_argument
// The law named `name`, parameterized by the values of its own keys.
ContactLaw make_contact_law(std::string_view name, const LawValues& values = {});

inline std::string_view law_name(const ContactLaw& law) {
  return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::name; }, law);
}
inline int history_size(const ContactLaw& law) {
  return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::history_size; }, law);
}

// f(std::integral_constant<int, H>{}) for the history size H of some law (the Newton
// system's blocks depend on H only).
template <class F>
void visit_history_size(int h, F&& f) {
  bool done = false;
  [&]<std::size_t... k>(std::index_sequence<k...>) {
    (void)((!done && std::variant_alternative_t<k, ContactLaw>::history_size == h
                ? (f(std::integral_constant<int, std::variant_alternative_t<k, ContactLaw>::history_size>{}),
                   done = true)
                : false) ||
           ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
  if (!done) throw std::invalid_argument("no contact law has history size " + std::to_string(h));
}

}  // namespace oobleck
