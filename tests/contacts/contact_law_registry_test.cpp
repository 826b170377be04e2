// The contact-law registry and the case keys it drives: contact.law names a law, a law's
// own keys are validated against their ranges and refused under another law, and the
// history size a law declares reaches the state layout.
#include <gtest/gtest.h>

#include "oobleck/contacts/contact_laws.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/problem/suspension.hpp"
#include "oobleck/run/case_settings.hpp"
#include "oobleck/util/errors.hpp"

using namespace oobleck;

namespace {
constexpr const char* kCase = "[system]\nn = 8\nphi = 0.3\n[flow]\nshear_rate = 1\n";
std::string message(const std::vector<std::string>& overrides) {
  try {
    (void)parse_case(kCase, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ContactLawRegistry, names_the_default_first_and_each_law_declares_its_history) {
  ASSERT_GE(contact_laws().size(), 2u);
  EXPECT_EQ(contact_laws()[0].name, "coulomb");
  EXPECT_EQ(contact_law_info("coulomb").history_size, 3);
  EXPECT_EQ(contact_law_info("coulomb_rolling").history_size, 6);
  EXPECT_EQ(history_size(make_contact_law("coulomb_rolling")), 6);
  EXPECT_EQ(law_name(ContactLaw{}), "coulomb");
  EXPECT_THROW(make_contact_law("hertz"), std::invalid_argument);
  const auto law = std::get<CoulombRollingLaw>(make_contact_law("coulomb_rolling", {{"kr", 3.0}, {"mu_r", 0.2}}));
  EXPECT_EQ(law.kr, 3.0);
  EXPECT_EQ(law.mu_r, 0.2);
}

TEST(ContactLawRegistry, case_keys_select_the_law_and_its_keys_reach_the_model) {
  const CaseParameters p =
      parse_case(kCase, "case.toml", {"contact.law=coulomb_rolling", "contact.kr=1e3", "contact.mu_r=0.05"});
  EXPECT_EQ(p.contact.law, "coulomb_rolling");
  const SuspensionSettings s = settings_from_case(p);
  const auto& law = std::get<CoulombRollingLaw>(s.model.law);
  EXPECT_EQ(law.kr, 1e3);
  EXPECT_EQ(law.mu_r, 0.05);
  // The default: today's law, and its keys flatten without the rolling ones.
  const CaseParameters d = parse_case(kCase, "case.toml", {});
  EXPECT_EQ(d.contact.law, "coulomb");
  EXPECT_TRUE(std::holds_alternative<CoulombLaw>(settings_from_case(d).model.law));
  for (const auto& [key, value] : flatten(d)) EXPECT_NE(key, "contact.kr");
  bool listed = false;
  for (const auto& [key, value] : flatten(p)) listed |= key == "contact.mu_r" && std::get<double>(value) == 0.05;
  EXPECT_TRUE(listed);
}

TEST(ContactLawRegistry, law_keys_are_range_checked_and_refused_under_another_law) {
  EXPECT_NE(
      message({"contact.law=coulomb_rolling", "contact.kr=0"}).find("contact.kr = 0 is out of range (accepted: > 0)"),
      std::string::npos);
  EXPECT_NE(message({"contact.law=coulomb_rolling", "contact.mu_r=-1"}).find("accepted: >= 0"), std::string::npos);
  EXPECT_NE(message({"contact.mu_r=0.1"}).find("contact.mu_r belongs to contact.law = coulomb_rolling, not coulomb"),
            std::string::npos);
  EXPECT_NE(message({"contact.law=hertz"}).find("coulomb, coulomb_rolling"), std::string::npos);
}

TEST(ContactLawRegistry, the_state_layout_takes_the_laws_history_size) {
  CaseParameters p = parse_case(kCase, "case.toml", {"contact.law=coulomb_rolling"});
  Configuration c;
  c.box = Box(6, 6, 6);
  c.radii = {1.0, 1.0};
  c.positions = {Vec3(1, 3, 3), Vec3(2.9, 3, 3)};  // touching: one slot
  Suspension rolling(c, settings_from_case(p));
  ASSERT_EQ(rolling.layout().slots(), 1u);
  EXPECT_EQ(rolling.layout().history_size(), 6u);
  EXPECT_EQ(rolling.size(), 6u + 6u);
  std::vector<double> y = rolling.state(), ydot(y.size());
  rolling.rhs(0, y.data(), ydot.data());
  EXPECT_EQ(rolling.component_name(8), "stretch 0z of pair 0-1 (touching)");
  EXPECT_EQ(rolling.component_name(9), "rolling displacement 0x of pair 0-1 (touching)");
  const Suspension coulomb(c, settings_from_case(parse_case(kCase, "case.toml", {})));
  EXPECT_EQ(coulomb.size(), 6u + 3u);
  // A checkpoint's history of another size is refused, with both sizes named.
  ContactHistory three;
  const double h[3] = {1e-4, 0, 0};
  three.add(pair_id(0, 1, 2), h);
  try {
    Suspension s(c, settings_from_case(p), three);
    FAIL() << "accepted a 3-value history for a 6-value law";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 values per pair; contact.law = coulomb_rolling needs 6"), std::string::npos)
        << e.what();
  }
}
