#include "oobleck/contacts/contact_laws.hpp"

#include <stdexcept>

namespace oobleck {

const std::vector<ContactLawInfo>& contact_laws() {
  static const std::vector<ContactLawInfo> table = [] {
    std::vector<ContactLawInfo> t;
    [&]<std::size_t... k>(std::index_sequence<k...>) {
      (t.push_back({std::variant_alternative_t<k, ContactLaw>::name,
                    std::variant_alternative_t<k, ContactLaw>::description,
                    std::variant_alternative_t<k, ContactLaw>::history_size,
                    std::variant_alternative_t<k, ContactLaw>::history_vectors,
                    std::variant_alternative_t<k, ContactLaw>::keys()}),
       ...);
    }
    (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
    return t;
  }();
  return table;
}

const ContactLawInfo& contact_law_info(std::string_view name) {
  for (const ContactLawInfo& info : contact_laws())
    if (info.name == name) return info;
  throw std::invalid_argument("unknown contact law '" + std::string(name) + "'");
}

ContactLaw make_contact_law(std::string_view name, const LawValues& values) {
  ContactLaw law;
  bool found = false;
  [&]<std::size_t... k>(std::index_sequence<k...>) {
    (void)((std::variant_alternative_t<k, ContactLaw>::name == name ? (law.emplace<k>(values), found = true) : false) ||
           ...);
  }
  (std::make_index_sequence<std::variant_size_v<ContactLaw>>{});
  if (!found) throw std::invalid_argument("unknown contact law '" + std::string(name) + "'");
  return law;
}

}  // namespace oobleck
