// The case-file error messages users act on: file:line, the key, and the accepted keys,
// types, ranges, values or alternatives, in one line.
#include "oobleck/io/case_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "case_file_cases.hpp"
#include "test_support.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;
namespace fs = std::filesystem;

TEST(CaseFile, unknown_key_names_file_line_and_accepted_keys) {
  const fs::path dir = oobleck::testing::temp_dir("case_unknown_key");
  const fs::path file = write_file(dir / "case.toml", "[system]\nn = 16\nphi = 0.3\n[flow]\nshear_rat = 0.1\n");
  try {
    load_case(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ":5: unknown key flow.shear_rat; did you mean shear_rate? "
                                         "(accepted in [flow]: shear_rate, stress)");
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), 5);
  }

  const std::string section = parse_error("[sytem]\nn = 16\n");
  EXPECT_EQ(section.rfind("case.toml:1: unknown section [sytem]; did you mean [system]?", 0), 0u) << section;
  EXPECT_NE(section.find("[system], [flow], [hydrodynamics], [contact], [repulsion], [integrator], [run], [output]"),
            std::string::npos)
      << section;

  const std::string top = parse_error("nmae = \"x\"\n[system]\nn = 16\nphi = 0.3\n[flow]\nshear_rate = 1\n");
  EXPECT_EQ(top.rfind("case.toml:1: unknown top-level key nmae; did you mean name?", 0), 0u) << top;

  const std::string integrator = parse_error(minimal_with("integrator", "metod = \"bdf\""));
  EXPECT_EQ(integrator.rfind("case.toml:8: unknown key integrator.metod", 0), 0u) << integrator;
  EXPECT_NE(integrator.find("method, rtol, atol, stretch_atol_scale, events, scheme, stress_jacobian, dt, disp_max, skin, linear_solver, newton_solver, rhs_tolerance, "
                            "newton_tolerance, max_order, max_newton_iterations, slip_passes, max_steps"),
            std::string::npos)
      << integrator;

  const std::string misplaced = parse_error(std::string(kMinimal) + "name = \"late\"\n");
  EXPECT_EQ(misplaced.rfind("case.toml:7: unknown key flow.name; top-level keys such as name go before the first "
                            "[section]",
                            0),
            0u)
      << misplaced;

  // Several unknown keys: the earliest line is reported.
  const std::string first = parse_error("[system]\nzz = 1\naa = 2\nn = 16\nphi = 0.3\n[flow]\nshear_rate = 1\n");
  EXPECT_EQ(first.rfind("case.toml:2: unknown key system.zz", 0), 0u) << first;
}

TEST(CaseFile, wrong_type_names_the_expected_type) {
  EXPECT_EQ(
      parse_error(minimal_with("contact", "kn = \"stiff\"")),
      "case.toml:8: contact.kn = \"stiff\" has the wrong type: expected a float (integers accepted), got a string");
  EXPECT_EQ(parse_error(minimal_with("integrator", "max_order = 2.5")),
            "case.toml:8: integrator.max_order = 2.5 has the wrong type: expected an integer, got a float");
  EXPECT_EQ(parse_error(minimal_with("hydrodynamics", "stokes_drag = 1")),
            "case.toml:8: hydrodynamics.stokes_drag = 1 has the wrong type: expected a boolean (true or false), got "
            "an integer");
  const std::string method = parse_error(minimal_with("integrator", "method = 3"));
  EXPECT_NE(method.find("expected a string, one of bdf, bdf-dae"), std::string::npos) << method;
  const std::string array = parse_error(minimal_with("run", "strain = [1, 2]"));
  EXPECT_EQ(array, "case.toml:8: run.strain has the wrong type: expected a float (integers accepted), got an array");
  const std::string section = parse_error("contact = 3\n" + std::string(kMinimal));
  EXPECT_NE(section.find("expected a section [contact]"), std::string::npos) << section;

  // Integers are accepted where a float is expected.
  const CaseParameters p = parse_case(minimal_with("contact", "kn = 20000"), "case.toml");
  EXPECT_DOUBLE_EQ(p.contact.kn, 2e4);
}

TEST(CaseFile, out_of_range_names_the_accepted_range) {
  const std::string rate = parse_error("[system]\nn = 16\nphi = 0.3\n\n\n[flow]\nshear_rate = -1\n");
  EXPECT_EQ(rate, "case.toml:7: flow.shear_rate = -1 is out of range (accepted: >= 1e-12 and <= 1000000000000)");
  const auto range_of = [](const std::string& section, const std::string& line) {
    return parse_error(minimal_with(section, line));
  };
  EXPECT_EQ(range_of("contact", "kt = -1"), "case.toml:8: contact.kt = -1 is out of range (accepted: >= 0)");
  EXPECT_EQ(range_of("hydrodynamics", "regularization = 0.2"),
            "case.toml:8: hydrodynamics.regularization = 0.2 is out of range (accepted: > 0 and <= 0.1)");
  EXPECT_EQ(range_of("hydrodynamics", "max_gap = 0"),
            "case.toml:8: hydrodynamics.max_gap = 0 is out of range (accepted: > 0 and <= 5)");
  EXPECT_EQ(range_of("integrator", "max_order = 6"),
            "case.toml:8: integrator.max_order = 6 is out of range (accepted: 1 to 5)");
  EXPECT_EQ(range_of("integrator", "rtol = 0.5"),
            "case.toml:8: integrator.rtol = 0.5 is out of range (accepted: > 1e-14 and <= 0.1)");
  EXPECT_EQ(range_of("integrator", "slip_passes = 0"),
            "case.toml:8: integrator.slip_passes = 0 is out of range (accepted: 1 to 100)");
  EXPECT_EQ(range_of("integrator", "max_steps = 0"),
            "case.toml:8: integrator.max_steps = 0 is out of range (accepted: > 0)");
  EXPECT_EQ(range_of("run", "strain = inf"), "case.toml:8: run.strain = inf is out of range (accepted: > 0)");
  EXPECT_EQ(range_of("run", "output_interval = nan"),
            "case.toml:8: run.output_interval = nan is out of range (accepted: >= 1e-06)");
  EXPECT_EQ(parse_error("[system]\nn = 1\nphi = 0.3\n[flow]\nshear_rate = 1\n"),
            "case.toml:2: system.n = 1 is out of range (accepted: 2 to 100000)");
  EXPECT_EQ(parse_error("[system]\nn = 3000000000\nphi = 0.3\n[flow]\nshear_rate = 1\n"),
            "case.toml:2: system.n = 3000000000 is out of range (accepted: 2 to 100000)");
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.7\n[flow]\nshear_rate = 1\n"),
            "case.toml:3: system.phi = 0.7 is out of range (accepted: > 0 and <= 0.64)");
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.3\nseed = -1\n[flow]\nshear_rate = 1\n"),
            "case.toml:4: system.seed = -1 is out of range (accepted: 0 to 4294967295)");
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.3\nsize_ratio = 0.5\n[flow]\nshear_rate = 1\n"),
            "case.toml:4: system.size_ratio = 0.5 is out of range (accepted: >= 1)");
  // The ends of closed intervals are accepted.
  const CaseParameters p = parse_case(
      "[system]\nn = 2\nphi = 0.64\nsize_ratio = 1\n[flow]\nstress = 1e-3\n[contact]\nkt = 0\nmu = 0\n", "case.toml");
  EXPECT_DOUBLE_EQ(p.system.phi, 0.64);
  EXPECT_EQ(*p.contact.kt, 0.0);
}

TEST(CaseFile, enumerations_list_accepted_values) {
  const auto enum_error = [](const std::string& section, const std::string& line) {
    return parse_error(minimal_with(section, line));
  };
  EXPECT_EQ(enum_error("hydrodynamics", "lubrication = \"full\""),
            "case.toml:8: hydrodynamics.lubrication = \"full\" is not accepted (accepted: tangential, normal, none)");
  EXPECT_EQ(enum_error("integrator", "method = \"rk4\""),
            "case.toml:8: integrator.method = \"rk4\" is not accepted (accepted: " + every_method() + ")");
  EXPECT_EQ(enum_error("integrator", "events = \"roughly\""),
            "case.toml:8: integrator.events = \"roughly\" is not accepted (accepted: step-through, contacts, exact)");
  EXPECT_EQ(enum_error("integrator", "linear_solver = \"lu\""),
            "case.toml:8: integrator.linear_solver = \"lu\" is not accepted (accepted: cholmod, klu)");
  EXPECT_EQ(enum_error("integrator", "newton_solver = \"lu\""),
            "case.toml:8: integrator.newton_solver = \"lu\" is not accepted (accepted: umfpack, klu, gmres)");
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.3\nbox = \"sphere\"\n[flow]\nshear_rate = 1\n"),
            "case.toml:4: system.box = \"sphere\" is not accepted (accepted: cubic, slab)");
  // Every accepted value is accepted.
  for (const IntegratorRow& row : integrator_table()) {  // a row that needs dt gets one
    const std::string method = std::string("method = \"") + std::string(row.name) + "\"";
    const std::string lines = row.step_control == StepControl::dt ? method + "\ndt = 1e-4" : method;
    EXPECT_EQ(parse_case(minimal_with("integrator", lines), "c.toml").integrator.method, row.name);
  }
  for (const char* law : {"tangential", "normal", "none"})
    EXPECT_EQ(parse_case(minimal_with("hydrodynamics", std::string("lubrication = \"") + law + "\""), "c.toml")
                  .hydrodynamics.lubrication,
              law);
}

TEST(CaseFile, flow_needs_exactly_one_of_rate_and_stress) {
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.3\n[flow]\nshear_rate = 1\nstress = 2\n"),
            "case.toml:6: [flow] takes exactly one of shear_rate (rate control) and stress (stress control), not both");
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.3\n[flow]\n"),
            "case.toml:4: [flow] needs one of shear_rate (rate control) or stress (stress control)");
  EXPECT_EQ(parse_error("[system]\nn = 16\nphi = 0.3\n"),
            "case.toml: [flow] needs one of shear_rate (rate control) or stress (stress control)");

  const CaseParameters stress = parse_case("[system]\nn = 16\nphi = 0.3\n[flow]\nstress = 2.5\n", "case.toml");
  EXPECT_EQ(stress.flow.control, FlowControl::stress);
  EXPECT_DOUBLE_EQ(stress.flow.reference_rate(), 2.5);
  const CaseParameters rate = parse_case(kMinimal, "case.toml");
  EXPECT_EQ(rate.flow.control, FlowControl::rate);

  // [system]: configuration, or both n and phi.
  EXPECT_EQ(parse_error("[system]\nn = 16\n[flow]\nshear_rate = 1\n"),
            "case.toml:2: [system] needs both n and phi to generate a configuration (or configuration = \"FILE\")");
  EXPECT_EQ(parse_error("[system]\nseed = 2\n[flow]\nshear_rate = 1\n"),
            "case.toml:1: [system] needs either configuration = \"FILE\" or both n and phi");
}

TEST(CaseFile, syntax_error_reports_line) {
  try {
    parse_case("[system]\nn = 16\nphi = = 0.3\n", "case.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("case.toml:3: TOML syntax error at column ", 0), 0u) << message;
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  EXPECT_EQ(parse_error("[flow]\nshear_rate = 1\nshear_rate = 2\n").rfind("case.toml:3: TOML syntax error", 0), 0u);
  EXPECT_EQ(parse_error("[flow\n").rfind("case.toml:1: TOML syntax error", 0), 0u);
}
