// The case-file values users depend on: the documented defaults, the interface.md example,
// kt's default, and the configuration path (must exist; resolves against the case folder).
#include "oobleck/io/case_file.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "case_file_cases.hpp"
#include "test_support.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;
namespace fs = std::filesystem;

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
