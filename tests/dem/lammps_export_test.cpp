// The LAMMPS deck generator alone (no LAMMPS needed): the coefficient mapping and the deck's text.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "dem/contact.hpp"
#include "dem/lammps_export.hpp"
#include "dem/lammps_import.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem {
namespace {

Scene two_species_scene() {
  return parse_scene(R"(
[container]
size_m = [0.04, 0.03, 0.04]
[[species]]
name = "small"
diameter_m = 0.003
number_fraction = 0.5
[[species]]
name = "large"
diameter_m = 0.0034
number_fraction = 0.5
k = 3.0e6
g_n = 20.0
[gravity]
[[intruder]]
name = "rod"
size_m = [0.010, 0.004, 0.004]
depth_m = 0.006
psi_deg = 30.0
speed_m_s = 0.1
start_x_m = 0.012
[run]
duration_s = 0.01
)",
                     "two_species.toml");
}

// Reference: LAMMPS's pair_granular.cpp (hertz + viscoelastic), written out here independently:
// Fne = k_n a δ, a = √(R_eff δ); Fdamp = −η_n0 a m_eff v_n (v_n > 0 separating). Summed, it must
// equal scincus's F = k δ^{3/2} − G_n v_n δ^{1/2} to rounding, for any δ and v_n.
TEST(LammpsExport, HertzCoefficientsReproduceTheScincusLaw) {
  const Scene scene = two_species_scene();
  const double r1 = 1.5e-3, r2 = 1.7e-3, m1 = 3.49e-5, m2 = 5.08e-5;
  const double r_eff = r1 * r2 / (r1 + r2), m_eff = m1 * m2 / (m1 + m2);
  const PairCoefficients pc{2.5e6, 17.5, 0.1};
  const LammpsContact c = lammps_contact(pc, r_eff, m_eff, 1 / m1 + 1 / m2, scene, 1e-6, 0.01);
  EXPECT_DOUBLE_EQ(c.k_n, pc.k / std::sqrt(r_eff));
  EXPECT_DOUBLE_EQ(c.eta_n0, pc.g_n / (m_eff * std::sqrt(r_eff)));
  for (double delta : {1e-8, 1e-6, 3e-5}) {
    for (double v_n : {-0.5, -0.01, 0.0, 0.02}) {
      const double a = std::sqrt(r_eff * delta);
      const double lammps = std::max(0.0, c.k_n * a * delta - c.eta_n0 * a * m_eff * v_n);
      const double scincus = hertz_normal(delta, v_n, pc.k, pc.g_n);
      EXPECT_NEAR(lammps, scincus, 1e-12 * std::abs(scincus) + 1e-300) << delta << " " << v_n;
    }
  }
}

// Constructed: at δ = reference · R_eff, LAMMPS's viscous tangential cap x_γt η_n0 a m_eff equals
// scincus's stop gain m_t / (2 dt) with 1/m_t = 7/2 Σ 1/m (rotation declared).
TEST(LammpsExport, CoulombCapMatchesTheStopGainAtTheReferenceOverlap) {
  const Scene scene = two_species_scene();
  const double r = 1.5e-3, m = 3.49e-5, dt = 2e-6, ref = 0.01;
  const PairCoefficients pc{2e6, 15.0, 0.1};
  const LammpsContact c = lammps_contact(pc, r / 2, m / 2, 2 / m, scene, dt, ref);
  const double a = std::sqrt((r / 2) * (ref * r / 2));
  const double gamma_t = c.x_gamma_t * c.eta_n0 * a * (m / 2);
  EXPECT_NEAR(gamma_t, 0.5 / (3.5 * (2 / m) * dt), 1e-12 * gamma_t);
  EXPECT_DOUBLE_EQ(c.mu, 0.1);
}

TEST(LammpsExport, DeckHasEveryTypePairWallRodAndOutput) {
  const Scene scene = two_species_scene();
  Particles grains;
  // A row of both species above the rod (the bed surface sets the rod's depth).
  for (int i = 0; i < 6; ++i) {
    const int s = i % 2;
    grains.add(0.004 + 0.005 * i, 0.015, 0.0125, 0.5 * scene.species[std::size_t(s)].diameter_m, s,
               2470.0);
  }
  const LammpsDeck deck = make_lammps_deck(scene, grains);
  EXPECT_EQ(deck.grains, 6);
  for (const char* needle :
       {"pair_style granular", "pair_coeff 1 1 hertz", "pair_coeff 1 2 hertz",
        "pair_coeff 2 2 hertz", "damping viscoelastic", "tangential linear_nohistory",
        "limit_damping", "fix wall_x_t1_small t1_small wall/gran granular",
        "fix wall_z_t2_large t2_large wall/gran granular", "zplane 0 NULL",
        "fix gravity all gravity ", "region rod_rod block", "wall/gran/region granular",
        "fix rod_rod_out all ave/time", "fix integrate all nve/sphere", "processors * * 1",
        "read_data data.bed"}) {
    EXPECT_NE(deck.input.find(needle), std::string::npos) << needle;
  }
  EXPECT_NE(deck.data.find("6 atoms"), std::string::npos);
  EXPECT_NE(deck.data.find("2 atom types"), std::string::npos);
  EXPECT_EQ(deck.data.find("Velocities"), std::string::npos);  // all at rest
  ASSERT_EQ(deck.rods.size(), 1u);
  EXPECT_NEAR(deck.rods[0].axis.x, std::cos(30.0 * 3.141592653589793 / 180.0), 1e-15);
  EXPECT_EQ(deck.dt_s, scene_time_step(scene));
  EXPECT_EQ(deck.record_every, std::llround(scene.recorders.interval_s / deck.dt_s));
}

// LAMMPS stops at an ID with any character but letters, digits and '_' ("Fix ID must be
// alphanumeric"); the papers' species names have dots ("glass_3.0"). Every ID and group name in
// the deck must be clean, whatever the names.
TEST(LammpsExport, IdsAreAlphanumericWhateverTheNames) {
  Scene scene = two_species_scene();
  scene.species[0].name = "glass_3.0";
  scene.species[1].name = "glass-3.4";
  scene.intruders[0].name = "rod.A";
  Particles grains;
  for (int i = 0; i < 6; ++i) {
    const int s = i % 2;
    grains.add(0.004 + 0.005 * i, 0.015, 0.0125, 0.5 * scene.species[std::size_t(s)].diameter_m, s,
               2470.0);
  }
  const LammpsDeck deck = make_lammps_deck(scene, grains);
  std::istringstream lines(deck.input);
  std::string line;
  int checked = 0;
  auto clean = [](const std::string& id) {
    return !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
  };
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string command, id, group;
    words >> command >> id >> group;
    if (command == "group" || command == "region" || command == "variable") {
      EXPECT_TRUE(clean(id)) << line;
      ++checked;
    } else if (command == "fix" || command == "compute") {
      EXPECT_TRUE(clean(id)) << line;
      EXPECT_TRUE(clean(group)) << line;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
  EXPECT_NE(deck.input.find("group t1_glass_3_0 type 1"), std::string::npos);
}

TEST(LammpsExport, RefusesASwimmer) {
  Scene scene = two_species_scene();
  scene.swimmer = SwimmerSettings{};
  EXPECT_THROW(make_lammps_deck(scene, Particles{}), core::InputError);
}

// Constructed series: block means of a known sequence.
TEST(LammpsImport, BlockMeanOfAConstantHasNoError) {
  std::vector<double> t, v;
  for (int i = 0; i < 100; ++i) {
    t.push_back(i * 0.1);
    v.push_back(i < 50 ? 100.0 : 2.0);
  }
  const SeriesMean m = block_mean(t, v, 5.0);
  EXPECT_EQ(m.samples, 50);
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
  EXPECT_DOUBLE_EQ(m.standard_error, 0.0);
}

// Constructed: two series sharing a steep linear trend, offset by 0.01, sampled on different time
// grids. Each alone has a large block error (the trend); the paired difference has the offset as
// its mean and an error set only by the sampling grids (well below the offset).
TEST(LammpsImport, PairedDifferenceCancelsASharedTrend) {
  std::vector<double> ta, a, tb, b;
  for (int i = 0; i <= 1000; ++i) {
    ta.push_back(1e-3 * i);
    a.push_back(5.0 * ta.back() + 0.01);
  }
  for (int i = 0; i <= 1111; ++i) {
    tb.push_back(0.9e-3 * i);
    b.push_back(5.0 * tb.back());
  }
  const SeriesMean alone = block_mean(ta, a, 0.2, 10);
  const SeriesMean paired = paired_block_difference(ta, a, tb, b, 0.2, 10);
  EXPECT_GT(alone.standard_error, 0.3);  // 4 / √12 / √10 ≈ 0.38 from the trend alone
  EXPECT_EQ(paired.blocks, 10);
  EXPECT_NEAR(paired.mean, 0.01, 3e-3);
  EXPECT_LT(paired.standard_error, 1e-3);
}

TEST(LammpsImport, ReadsAveTimeFilesAndNamesBadRows) {
  testing::TempDir dir;
  const auto good = dir / "good.txt";
  core::write_text_file(
      good, "# Time-averaged data for fix x\n# TimeStep v_a v_b v_c\n0 1 2 3\n10 4 5 6\n");
  std::vector<double> t;
  std::vector<Vec3> f;
  read_ave_time_file(good, 0.5, t, f);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[1], 5.0);
  EXPECT_DOUBLE_EQ(f[1].z, 6.0);
  const auto bad = dir / "bad.txt";
  core::write_text_file(bad, "# header\n0 1 2 3\n10 4 nan 6\n");
  try {
    read_ave_time_file(bad, 0.5, t, f);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

// Bad input through the executable: a folder that export-lammps did not write is named in a
// one-line error, exit 2, and no output is left behind.
TEST(LammpsImport, CommandRefusesAFolderWithoutADeck) {
  testing::TempDir dir;
  const auto out = dir / "drag.csv";
  const auto r = testing::run_scincus("dem import-lammps '" + dir.path().string() + "' --out '" +
                                      out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(testing::line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("scincus_lammps.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace scincus::dem
