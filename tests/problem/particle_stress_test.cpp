// Per-particle stress shares and velocities recorded in snapshots: the shares add up to the
// particle part of η_r of the row at the same strain, and are symmetric like every stresslet.
#include <gtest/gtest.h>

#include <cmath>

#include "io/run_file_corruption.hpp"  // write_tiny_run: a real run of the binary with contacts
#include "oobleck/io/run_record.hpp"

TEST(ParticleStress, shares_add_up_to_the_particle_viscosity_of_the_same_row) {
  const auto file = oobleck::testing::write_tiny_run(oobleck::testing::temp_dir("particle_stress"));
  const oobleck::RunRecord r = oobleck::read_run_file(file);
  const auto& strain = r.series.column("strain");
  const auto& viscosity = r.series.column("viscosity");
  const auto& solvent = r.series.column("viscosity_solvent");
  int compared = 0;
  for (const oobleck::Snapshot& s : r.snapshots) {
    ASSERT_EQ(s.particle_stress.size(), r.initial.size());
    ASSERT_EQ(s.velocities.size(), r.initial.size());
    double xz = 0, asymmetry = 0, speed = 0;
    for (const oobleck::Mat3& m : s.particle_stress)
      xz += 0.5 * (m(0, 2) + m(2, 0)), asymmetry += (m - m.transpose()).norm();
    for (const oobleck::Vec3& v : s.velocities) speed += v.norm();
    EXPECT_LT(asymmetry, 1e-9 * r.initial.size());
    EXPECT_GT(speed, 0) << "particles move relative to the imposed flow";
    for (std::size_t k = 0; k < strain.size(); ++k)
      if (std::abs(strain[k] - s.strain) < 1e-12) {
        EXPECT_NEAR(xz, viscosity[k] - solvent[k], 1e-9 * viscosity[k]) << "at strain " << s.strain;
        ++compared;
      }
  }
  EXPECT_GE(compared, 2) << "snapshots fall on output rows";
}
