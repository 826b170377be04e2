// The case-file contract users depend on: defaults, the interface.md example, error
// messages that name file:line (or the --set) with the accepted keys/types/ranges, --set
// overrides, path resolution, kt's default, and the flatten()/to_toml() views.
#include "oobleck/io/case_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

const char* kMinimal = R"(# minimal generated case
[system]
n = 16
phi = 0.3
[flow]
shear_rate = 0.1
)";

fs::path write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError `f` throws ("" and a test failure if it throws none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    return message;
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

std::string parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse_case(text, "case.toml", overrides); });
}

// kMinimal with `line` appended in section `section` (appended as the last lines).
std::string minimal_with(const std::string& section, const std::string& line) {
  return std::string(kMinimal) + "[" + section + "]\n" + line + "\n";
}
constexpr int kAppendedLine = 8;  // the line number of `line` in minimal_with

// The rows of the integrator table, as the accepted values of integrator.method list them.
std::string every_method() {
  return integrator_names_where([](const IntegratorRow&) { return true; });
}

const ParameterValue* find(const std::vector<std::pair<std::string, ParameterValue>>& flat, const std::string& k) {
  for (const auto& [name, value] : flat)
    if (name == k) return &value;
  return nullptr;
}

// The example of interface.md; `configuration` and n/phi are alternatives there, so the
// test picks one with `system_lines`.
std::string interface_example(const std::string& system_lines) {
  return R"(name = "phi056_rate0.1"            # optional; names the output folder
[system]
)" + system_lines +
         R"(size_ratio = 1.4                    # a2/a1; equal volume fractions
seed = 1
box = "cubic"                       # cubic | slab (PRL n=2048: shear plane square, depth half)
[flow]
shear_rate = 0.1                    # rate control
# stress = 1.0                      # stress control, instead
[hydrodynamics]
lubrication = "tangential"          # tangential | normal | none
regularization = 1e-3               # delta
max_gap = 0.5                       # lubrication range in reduced gap
stokes_drag = true
[contact]
kn = 1e5                            # hydrodynamic units, PRL scaling
kt = 5e4                            # default 0.5 kn
mu = 1.0                            # Coulomb friction coefficient
relaxation_time = 1e-3              # normal dashpot relaxation time, strain units
[repulsion]
length = 0.05                       # Debye length / a1
[integrator]
method = "bdf"                      # bdf | euler | predictor-corrector | backward-euler
rtol = 1e-5                         # bdf
atol = 1e-8                         # bdf (positions; stretches scale with it)
events = "exact"                    # exact | step-through   (bdf)
dt = 1e-4                           # fixed-step methods: fixed strain step, or
disp_max = 1e-3                     # LF_DEM-style adaptive rule when dt is absent
skin = 0.5                          # pair-list skin, a1 units
[run]
strain = 5.0
output_interval = 0.01              # strain between time-series rows
snapshot_interval = 0.5             # strain between configuration snapshots
checkpoint_interval = 0.1
)";
}

}  // namespace

// The defaults a user reads in docs/user-guide.md's key table (and interface.md's example),
// written here as literals: a changed default in parameters.hpp must change the docs too.
TEST(CaseFile, defaults_are_the_documented_values) {
  const CaseParameters p = parse_case(kMinimal, "minimal.toml");
  EXPECT_EQ(p.name, "minimal");  // the file stem
  EXPECT_TRUE(p.system.configuration.empty());
  EXPECT_EQ(p.system.n, 16);
  EXPECT_DOUBLE_EQ(p.system.phi, 0.3);
  EXPECT_EQ(p.system.size_ratio, 1.4);
  EXPECT_EQ(p.system.seed, 1u);
  EXPECT_EQ(p.system.box, "cubic");
  EXPECT_EQ(p.flow.control, FlowControl::rate);
  EXPECT_DOUBLE_EQ(p.flow.reference_rate(), 0.1);
  EXPECT_EQ(p.hydrodynamics.lubrication, "tangential");
  EXPECT_EQ(p.hydrodynamics.regularization, 1e-3);
  EXPECT_EQ(p.hydrodynamics.max_gap, 0.5);
  EXPECT_EQ(p.hydrodynamics.cutoff_width, 0.05);
  EXPECT_TRUE(p.hydrodynamics.stokes_drag);
  EXPECT_EQ(p.contact.kn, 1e5);
  EXPECT_FALSE(p.contact.kt.has_value());
  EXPECT_EQ(p.contact.tangential_stiffness(), 5e4);  // kn/2
  EXPECT_EQ(p.contact.mu, 1.0);
  EXPECT_EQ(p.contact.relaxation_time, 1e-3);
  EXPECT_EQ(p.repulsion.length, 0.05);
  EXPECT_EQ(p.integrator.method, "bdf");
  EXPECT_EQ(p.integrator.rtol, 1e-5);
  EXPECT_EQ(p.integrator.atol, 1e-8);
  EXPECT_EQ(p.integrator.stretch_atol_scale, 1.0);
  EXPECT_EQ(p.integrator.events, "step-through");
  EXPECT_FALSE(p.integrator.dt.has_value());
  EXPECT_EQ(p.integrator.disp_max, 1e-3);
  EXPECT_EQ(p.integrator.skin, 0.5);
  EXPECT_EQ(p.integrator.linear_solver, "cholmod");
  EXPECT_EQ(p.integrator.newton_solver, "gmres");
  EXPECT_EQ(p.integrator.rhs_tolerance, 1e-8);
  EXPECT_EQ(p.integrator.newton_tolerance, 1e-9);
  EXPECT_EQ(p.integrator.max_order, 5);
  EXPECT_EQ(p.integrator.max_newton_iterations, 4);
  EXPECT_EQ(p.integrator.max_steps, 100000000);
  EXPECT_EQ(p.run.strain, 5.0);
  EXPECT_EQ(p.run.output_interval, 0.01);
  EXPECT_EQ(p.run.snapshot_interval, 0.5);
  EXPECT_EQ(p.run.checkpoint_interval, 0.1);
  EXPECT_TRUE(p.output.dir.empty());  // out/<name>
  EXPECT_EQ(p.case_file, fs::absolute("minimal.toml"));

  // flatten() lists the defaults with kt resolved.
  const auto flat = flatten(p);
  ASSERT_NE(find(flat, "contact.kt"), nullptr);
  EXPECT_EQ(std::get<double>(*find(flat, "contact.kt")), 5e4);
  EXPECT_EQ(std::get<std::string>(*find(flat, "integrator.method")), "bdf");
  EXPECT_EQ(std::get<long>(*find(flat, "integrator.max_steps")), 100000000);
  EXPECT_EQ(std::get<std::string>(*find(flat, "output.dir")), "");
}

TEST(CaseFile, full_interface_example_parses) {
  const fs::path dir = oobleck::testing::temp_dir("case_interface_example");
  write_file(dir / "conf.dat", "# placeholder configuration\n");
  const fs::path file =
      write_file(dir / "example.toml", interface_example(R"(configuration = "conf.dat"          # HDF5 or LF_DEM text
# n = 512
# phi = 0.56
)"));
  const CaseParameters p = load_case(file);
  EXPECT_EQ(p.name, "phi056_rate0.1");
  EXPECT_EQ(p.system.configuration, (dir / "conf.dat").lexically_normal());
  EXPECT_EQ(p.system.box, "cubic");
  EXPECT_EQ(p.flow.control, FlowControl::rate);
  EXPECT_DOUBLE_EQ(p.flow.shear_rate, 0.1);
  EXPECT_EQ(p.hydrodynamics.lubrication, "tangential");
  EXPECT_DOUBLE_EQ(p.hydrodynamics.regularization, 1e-3);
  EXPECT_DOUBLE_EQ(p.contact.kn, 1e5);
  ASSERT_TRUE(p.contact.kt.has_value());
  EXPECT_DOUBLE_EQ(*p.contact.kt, 5e4);
  EXPECT_DOUBLE_EQ(p.contact.mu, 1.0);
  EXPECT_DOUBLE_EQ(p.repulsion.length, 0.05);
  EXPECT_EQ(p.integrator.events, "exact");
  ASSERT_TRUE(p.integrator.dt.has_value());
  EXPECT_DOUBLE_EQ(*p.integrator.dt, 1e-4);
  EXPECT_DOUBLE_EQ(p.run.strain, 5.0);
  EXPECT_DOUBLE_EQ(p.run.checkpoint_interval, 0.1);

  // The generating alternative of the same example.
  const CaseParameters g = parse_case(interface_example("n = 512\nphi = 0.56\n"), dir / "generated.toml");
  EXPECT_EQ(g.system.n, 512);
  EXPECT_DOUBLE_EQ(g.system.phi, 0.56);
  EXPECT_TRUE(g.system.configuration.empty());

  // Both alternatives at once, as interface.md's block literally shows them, is refused.
  const std::string both = error_of(
      [&] { parse_case(interface_example("configuration = \"conf.dat\"\nn = 512\nphi = 0.56\n"), dir / "both.toml"); });
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
}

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
  EXPECT_NE(integrator.find("method, rtol, atol, stretch_atol_scale, events, dt, disp_max, skin, linear_solver, newton_solver, rhs_tolerance, "
                            "newton_tolerance, max_order, max_newton_iterations, max_steps"),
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
  EXPECT_EQ(rate, "case.toml:7: flow.shear_rate = -1 is out of range (accepted: > 0)");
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
  EXPECT_EQ(range_of("integrator", "max_steps = 0"),
            "case.toml:8: integrator.max_steps = 0 is out of range (accepted: > 0)");
  EXPECT_EQ(range_of("run", "strain = inf"), "case.toml:8: run.strain = inf is out of range (accepted: > 0)");
  EXPECT_EQ(range_of("run", "output_interval = nan"),
            "case.toml:8: run.output_interval = nan is out of range (accepted: > 0)");
  EXPECT_EQ(parse_error("[system]\nn = 1\nphi = 0.3\n[flow]\nshear_rate = 1\n"),
            "case.toml:2: system.n = 1 is out of range (accepted: >= 2)");
  EXPECT_EQ(parse_error("[system]\nn = 3000000000\nphi = 0.3\n[flow]\nshear_rate = 1\n"),
            "case.toml:2: system.n = 3000000000 is out of range (accepted: >= 2, at most 2147483647)");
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
            "case.toml:8: integrator.events = \"roughly\" is not accepted (accepted: step-through, exact)");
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

TEST(CaseFile, set_override_changes_and_is_validated) {
  const CaseParameters p =
      parse_case(kMinimal, "case.toml",
                 {"flow.shear_rate=0.5", "integrator.method=euler", "name=foo", "integrator.dt = 2e-4",
                  "hydrodynamics.stokes_drag=false", "contact.kn=20000", "system.n=32", "integrator.linear_solver=\"klu\"",
                  "hydrodynamics.lubrication='normal'"});
  EXPECT_DOUBLE_EQ(p.flow.shear_rate, 0.5);
  EXPECT_EQ(p.integrator.method, "euler");
  EXPECT_EQ(p.name, "foo");
  EXPECT_DOUBLE_EQ(*p.integrator.dt, 2e-4);
  EXPECT_FALSE(p.hydrodynamics.stokes_drag);
  EXPECT_DOUBLE_EQ(p.contact.kn, 2e4);  // [contact] absent from the file: created
  EXPECT_EQ(p.system.n, 32);
  EXPECT_EQ(p.integrator.linear_solver, "klu");
  EXPECT_EQ(p.hydrodynamics.lubrication, "normal");

  // Quoted and bare strings agree; a string key keeps a numeric-looking value as text.
  EXPECT_EQ(parse_case(kMinimal, "case.toml", {"integrator.method=\"predictor-corrector\""}).integrator.method,
            "predictor-corrector");
  EXPECT_EQ(parse_case(kMinimal, "case.toml", {"integrator.method=bdf-dae"}).integrator.method, "bdf-dae");
  EXPECT_EQ(parse_case(kMinimal, "case.toml", {"name=2024"}).name, "2024");
  // The later of two overrides of one key wins.
  EXPECT_DOUBLE_EQ(parse_case(kMinimal, "case.toml", {"flow.shear_rate=2", "flow.shear_rate=3"}).flow.shear_rate, 3);

  // Validated like the file's values, located at the --set.
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate=-1"}),
            "--set flow.shear_rate=-1: flow.shear_rate = -1 is out of range (accepted: > 0)");
  EXPECT_EQ(parse_error(kMinimal, {"integrator.method=rk4"}),
            "--set integrator.method=rk4: integrator.method = \"rk4\" is not accepted (accepted: " + every_method() +
                ")");
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate=fast"}),
            "--set flow.shear_rate=fast: flow.shear_rate = \"fast\" has the wrong type: expected a float (integers "
            "accepted), got a string");

  // An override of one alternative replaces the file's other one.
  const CaseParameters stress = parse_case(kMinimal, "case.toml", {"flow.stress=2"});
  EXPECT_EQ(stress.flow.control, FlowControl::stress);
  EXPECT_DOUBLE_EQ(stress.flow.reference_rate(), 2.0);
  EXPECT_NE(parse_error(kMinimal, {"flow.stress=2", "flow.shear_rate=1"}).find("not both"), std::string::npos);
}

// Found by tests/fuzz/case_file_fuzz: a bare --set value with invalid UTF-8 was accepted, and
// the to_toml text stored in run.h5 then did not parse back (restart would have failed).
TEST(CaseFile, set_value_that_is_not_utf8_is_an_error_and_valid_text_round_trips) {
  EXPECT_EQ(parse_error(kMinimal, {"name=\xff\x50"}), "--set name=\xff\x50: the value is not valid UTF-8 text");
  EXPECT_EQ(parse_error(kMinimal, {"name=a\xc0\xaf"}), "--set name=a\xc0\xaf: the value is not valid UTF-8 text");  // overlong
  const CaseParameters p = parse_case(kMinimal, "minimal.toml", {"name=phi_0.56_\xce\xb3"});  // "γ" is fine
  EXPECT_EQ(parse_case(to_toml(p), "again.toml").name, p.name);
}

TEST(CaseFile, set_override_of_unknown_key_is_an_error) {
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rat=0.1"}),
            "--set flow.shear_rat=0.1: unknown key flow.shear_rat; did you mean shear_rate? (accepted in [flow]: "
            "shear_rate, stress)");
  EXPECT_EQ(parse_error(kMinimal, {"flow.shear_rate"}),
            "--set flow.shear_rate: expected KEY=VALUE with a dotted case-file key, e.g. --set flow.shear_rate=0.1");
  EXPECT_EQ(parse_error(kMinimal, {"=0.1"}).rfind("--set =0.1: expected KEY=VALUE", 0), 0u);
  const std::string section = parse_error(kMinimal, {"flw.shear_rate=0.1"});
  EXPECT_EQ(section.rfind("--set flw.shear_rate=0.1: unknown section [flw]; did you mean [flow]?", 0), 0u) << section;
  EXPECT_EQ(parse_error(kMinimal, {"flow=0.1"}),
            "--set flow=0.1: [flow] is a section; --set takes one of its keys (flow.shear_rate, flow.stress)");
  const std::string top = parse_error(kMinimal, {"shear_rate=0.1"});
  EXPECT_EQ(top.rfind("--set shear_rate=0.1: unknown top-level key shear_rate", 0), 0u) << top;
  const std::string deep = parse_error(kMinimal, {"flow.shear_rate.x=0.1"});
  EXPECT_EQ(deep.rfind("--set flow.shear_rate.x=0.1: unknown key flow.shear_rate.x", 0), 0u) << deep;
}

TEST(CaseFile, missing_configuration_file_is_an_error) {
  const fs::path dir = oobleck::testing::temp_dir("case_missing_configuration");
  const fs::path file =
      write_file(dir / "case.toml", "[system]\nconfiguration = \"absent.dat\"\n[flow]\nshear_rate = 0.1\n");
  try {
    load_case(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":2: system.configuration = \"absent.dat\": no such file " +
                                         (dir / "absent.dat").lexically_normal().string());
    EXPECT_EQ(e.line(), 2);
  }
  // A folder is not a configuration either; nor is an empty name.
  fs::create_directories(dir / "folder.dat");
  EXPECT_NE(error_of([&] {
              load_case(file, {"system.configuration=" + (dir / "folder.dat").string()});
            }).find("is a folder, not a file"),
            std::string::npos);
  EXPECT_NE(parse_error("[system]\nconfiguration = \"\"\n[flow]\nshear_rate = 1\n").find("is empty"),
            std::string::npos);
  // So is a case file that does not exist.
  const std::string absent = error_of([&] { load_case(dir / "nothere.toml"); });
  EXPECT_EQ(absent.rfind((dir / "nothere.toml").string() + ": cannot open the case file", 0), 0u) << absent;
}

TEST(CaseFile, relative_configuration_resolves_against_case_folder) {
  const fs::path dir = oobleck::testing::temp_dir("case_relative");
  write_file(dir / "configurations" / "c.dat", "\n");
  const fs::path file = write_file(dir / "cases" / "case.toml",
                                   "[system]\nconfiguration = \"../configurations/c.dat\"\n[flow]\nshear_rate = 0.1\n"
                                   "[output]\ndir = \"results/run1\"\n");
  ASSERT_NE(fs::current_path(), dir / "cases");
  const CaseParameters p = load_case(file);
  EXPECT_EQ(p.system.configuration, (dir / "configurations" / "c.dat").lexically_normal());
  EXPECT_TRUE(p.system.configuration.is_absolute());
  EXPECT_EQ(p.output.dir, (dir / "cases" / "results" / "run1").lexically_normal());
  EXPECT_EQ(p.name, "case");

  // A relative path given by --set is the shell's: it resolves against the working directory.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const CaseParameters q = load_case(file, {"system.configuration=configurations/c.dat", "output.dir=elsewhere"});
  fs::current_path(cwd);
  EXPECT_EQ(q.system.configuration, (dir / "configurations" / "c.dat").lexically_normal());
  EXPECT_EQ(q.output.dir, (dir / "elsewhere").lexically_normal());
}

TEST(CaseFile, kt_defaults_to_half_kn) {
  const CaseParameters p = parse_case(minimal_with("contact", "kn = 2e5"), "case.toml");
  EXPECT_FALSE(p.contact.kt.has_value());
  EXPECT_DOUBLE_EQ(p.contact.tangential_stiffness(), 1e5);
  EXPECT_DOUBLE_EQ(std::get<double>(*find(flatten(p), "contact.kt")), 1e5);
  // kt follows an overridden kn when absent, and stays when given.
  EXPECT_DOUBLE_EQ(parse_case(kMinimal, "case.toml", {"contact.kn=4e4"}).contact.tangential_stiffness(), 2e4);
  const CaseParameters given = parse_case(minimal_with("contact", "kn = 2e5\nkt = 7"), "case.toml", {"contact.kn=4e4"});
  EXPECT_DOUBLE_EQ(given.contact.tangential_stiffness(), 7.0);
}

TEST(CaseFile, to_toml_round_trips) {
  const fs::path dir = oobleck::testing::temp_dir("case_round_trip");
  write_file(dir / "conf.dat", "\n");
  const auto same = [&](const CaseParameters& a, const CaseParameters& b) {
    EXPECT_EQ(flatten(a), flatten(b));
    EXPECT_EQ(a.flow.control, b.flow.control);
    EXPECT_EQ(a.contact.kt, b.contact.kt);
    EXPECT_EQ(a.integrator.dt, b.integrator.dt);
    EXPECT_EQ(a.system.configuration, b.system.configuration);
    EXPECT_EQ(a.output.dir, b.output.dir);
  };
  // Rate control from a file, dt given, overrides with odd floats and a folder path needing escapes.
  const CaseParameters a =
      load_case(write_file(dir / "a.toml", interface_example("configuration = \"conf.dat\"\n")),
                {"contact.kt=0.1", "name=weird.name_ok", "hydrodynamics.regularization=0.01234567890123456789",
                 "run.strain=1e300", "integrator.max_steps=7", "output.dir=weird \"dir\"\\ok"});
  const std::string text_a = to_toml(a);
  same(a, parse_case(text_a, dir / "elsewhere" / "stored.toml"));
  const auto body = [](const std::string& t) { return t.substr(t.find("\nname")); };  // after the header
  EXPECT_EQ(body(to_toml(parse_case(text_a, dir / "x.toml"))), body(text_a));

  // Stress control, generated, kt and dt absent.
  const CaseParameters b = parse_case("[system]\nn = 64\nphi = 0.5\nbox = \"slab\"\n[flow]\nstress = 3\n", "b.toml");
  const std::string text_b = to_toml(b);
  const CaseParameters b2 = parse_case(text_b, "other.toml");
  same(b, b2);
  EXPECT_FALSE(b2.contact.kt.has_value());
  EXPECT_FALSE(b2.integrator.dt.has_value());
  EXPECT_EQ(b2.name, "b");
  EXPECT_NE(text_b.find("# kt = 50000.0"), std::string::npos) << text_b;
  EXPECT_NE(text_b.find("# shear_rate ="), std::string::npos) << text_b;
}

TEST(CaseFile, flatten_lists_every_key_in_stable_order) {
  const std::vector<std::string> every_key = {
      "name",
      "system.configuration",
      "system.n",
      "system.phi",
      "system.size_ratio",
      "system.seed",
      "system.box",
      "flow.shear_rate",
      "flow.stress",
      "hydrodynamics.lubrication",
      "hydrodynamics.regularization",
      "hydrodynamics.max_gap",
      "hydrodynamics.cutoff_width",
      "hydrodynamics.stokes_drag",
      "contact.law",
      "contact.kn",
      "contact.kt",
      "contact.mu",
      "contact.relaxation_time",
      "contact.dashpot_onset",
      "repulsion.length",
      "integrator.method",
      "integrator.rtol",
      "integrator.atol",
      "integrator.stretch_atol_scale",
      "integrator.events",
      "integrator.dt",
      "integrator.disp_max",
      "integrator.skin",
      "integrator.linear_solver",
      "integrator.newton_solver",
      "integrator.rhs_tolerance",
      "integrator.newton_tolerance",
      "integrator.max_order",
      "integrator.max_newton_iterations",
      "integrator.max_steps",
      "integrator.min_step",
      "run.strain",
      "run.output_interval",
      "run.snapshot_interval",
      "run.checkpoint_interval",
      "output.dir",
  };
  const auto names = [](const CaseParameters& p) {
    std::vector<std::string> out;
    for (const auto& [name, value] : flatten(p)) out.push_back(name);
    return out;
  };
  const auto without = [&](std::vector<std::string> absent) {
    std::vector<std::string> out;
    for (const auto& k : every_key)
      if (std::find(absent.begin(), absent.end(), k) == absent.end()) out.push_back(k);
    return out;
  };
  // Generated, rate control, dt absent: no flow.stress, no integrator.dt.
  const CaseParameters p = parse_case(kMinimal, "case.toml");
  EXPECT_EQ(names(p), without({"flow.stress", "integrator.dt"}));
  // Same order on another case; the values have the field's type.
  const CaseParameters q =
      parse_case("[system]\nn = 8\nphi = 0.2\n[flow]\nstress = 1\n[integrator]\ndt = 1e-3\n", "q.toml");
  EXPECT_EQ(names(q), without({"flow.shear_rate"}));
  const auto flat = flatten(q);
  EXPECT_EQ(std::get<long>(*find(flat, "system.n")), 8);
  EXPECT_EQ(std::get<double>(*find(flat, "system.phi")), 0.2);
  EXPECT_EQ(std::get<long>(*find(flat, "system.seed")), 1);
  EXPECT_EQ(std::get<bool>(*find(flat, "hydrodynamics.stokes_drag")), true);
  EXPECT_EQ(std::get<double>(*find(flat, "integrator.dt")), 1e-3);
  EXPECT_EQ(std::get<std::string>(*find(flat, "system.configuration")), "");
  // A configuration file: n and phi are not listed (they come from the file).
  const fs::path dir = oobleck::testing::temp_dir("case_flatten");
  write_file(dir / "c.dat", "\n");
  const CaseParameters r = parse_case("[system]\nconfiguration = \"c.dat\"\n[flow]\nshear_rate = 1\n", dir / "r.toml");
  EXPECT_EQ(names(r), without({"system.n", "system.phi", "flow.stress", "integrator.dt"}));
  EXPECT_EQ(std::get<std::string>(*find(flatten(r), "system.configuration")), (dir / "c.dat").string());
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
