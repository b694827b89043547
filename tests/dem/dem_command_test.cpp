// `scincus dem` through the real executable: JSON keys, outputs, and bad input.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/hdf5_file.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::testing {
namespace {

const char* kSpecies = R"(
[[species]]
name = "glass"
diameter_m = 3.0e-3
density_kg_m3 = 2470.0
k = 2.0e6
g_n = 15.0
mu = 0.1
)";

// A 6 x 3 cm box; a bed of 8 x 4 x 4 grains on a loose lattice (no overlaps), a rod, and gravity.
std::string write_micro(const TempDir& dir, const std::string& extra_rod = "",
                        const std::string& extra_run = "") {
  {
    std::ofstream bed(dir / "bed.csv");
    bed << "x,y,z,r\n";
    for (int i = 0; i < 16; ++i) {
      for (int j = 0; j < 8; ++j) {
        for (int k = 0; k < 5; ++k) {
          bed << 0.002 + 0.0035 * i << "," << 0.002 + 0.0035 * j << "," << 0.0016 + 0.0031 * k
              << ",0.0015\n";
        }
      }
    }
  }
  std::ofstream scene(dir / "scene.toml");
  scene << "[container]\nsize_m = [0.06, 0.03, 0.05]\n"
        << kSpecies << "\n[gravity]\n\n[bed]\nsource = \"file\"\nfile = \"bed.csv\"\n"
        << "\n[[intruder]]\nname = \"rod\"\nsize_m = [0.012, 0.004, 0.004]\ndepth_m = 0.006\n"
        << "psi_deg = 90.0\nspeed_m_s = 0.1\nstart_x_m = 0.02\n"
        << extra_rod << "\n[run]\nduration_s = 0.001\n"
        << extra_run;
  return (dir / "scene.toml").string();
}

TEST(DemCommand, RunPrintsTheDocumentedJsonKeys) {
  TempDir dir;
  const std::string scene = write_micro(dir);
  const auto out = dir / "run.h5";
  const auto r = run_scincus("dem run '" + scene + "' --out '" + out.string() +
                             "' --steps 40 --threads 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  for (const char* key :
       {"particles", "steps", "dt_s", "collision_time_s", "wall_s", "particle_steps_per_s",
        "effects", "max_overlap_over_radius", "intruders"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_FALSE(doc.contains("swimmer"));  // only when the scene has one
  EXPECT_EQ(doc["steps"], 40);
  EXPECT_EQ(doc["intruders"][0]["name"], "rod");
  EXPECT_EQ(doc["intruders"][0]["mean_force_n"].size(), 3u);
  EXPECT_TRUE(std::filesystem::exists(out));
  // dt is 1/20 of the collision time by default.
  EXPECT_NEAR(doc["dt_s"].get<double>() / doc["collision_time_s"].get<double>(), 0.05, 1e-12);
}

TEST(DemCommand, CalibrateWritesTheDragTableRftReads) {
  TempDir dir;
  const std::string scene = write_micro(dir);
  const auto out = dir / "drag.csv";
  const auto r = run_scincus("dem calibrate '" + scene +
                             "' --angles-deg 0,90 --depths-m 0.006 "
                             "--out '" +
                             out.string() + "' --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = read_file(out);
  EXPECT_EQ(text.rfind("# units:", 0), 0u) << text;
  EXPECT_NE(text.find("\npsi_deg,f_perp,f_par,depth_m\n"), std::string::npos) << text;
  EXPECT_EQ(line_count(text), 4);
}

void expect_input_error(const std::string& args, const std::vector<std::string>& parts,
                        const std::filesystem::path& out) {
  const auto r = run_scincus(args + " --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "partial output left behind";
}

TEST(DemCommand, UnknownKeyIsNamedWithItsLine) {
  TempDir dir;
  const std::string scene = write_micro(dir, "", "timestep = 1e-6\n");
  expect_input_error("dem run '" + scene + "'", {"run.timestep", "line", "unknown key"},
                     dir / "run.h5");
}

TEST(DemCommand, AShippedSceneIsTakenByName) {
  // The shipped scene, run for no steps on a bed of one column of 12 grains 3.6 cm high (its own
  // 25 000 grains would take minutes to settle), and an unknown name, which is a missing file.
  TempDir dir;
  {
    std::ofstream bed(dir / "small.csv");
    bed << "x,y,z,r\n";
    for (int k = 0; k < 12; ++k) bed << "0.01,0.01," << 0.0015 + 0.00301 * k << ",0.0015\n";
  }
  const auto r = run_scincus("dem run sandfish_reduced --steps 0 --bed '" +
                             (dir / "small.csv").string() + "' --out '" +
                             (dir / "run.h5").string() + "' --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["particles"], 12) << r.out;
  // The run file records the shipped scene's settings: its 50-segment, 12 cm body.
  const core::Hdf5File file(dir / "run.h5", core::Hdf5File::Mode::read);
  EXPECT_EQ(file.read_double_attribute("/dem/settings/swimmer", "segments"), 50.0);
  EXPECT_EQ(file.read_double_attribute("/dem/settings/swimmer", "length_m"), 0.12);
  expect_input_error("dem run sandfish_huge", {"sandfish_huge"}, dir / "run2.h5");
}

TEST(DemCommand, MissingSpeciesIsRefused) {
  TempDir dir;
  {
    std::ofstream scene(dir / "scene.toml");
    scene << "[container]\nsize_m = [0.06, 0.03, 0.05]\n[gravity]\n";
  }
  expect_input_error("dem prepare '" + (dir / "scene.toml").string() + "'", {"species"},
                     dir / "bed.h5");
}

TEST(DemCommand, BedWithNegativeRadiusIsRefused) {
  TempDir dir;
  const std::string scene = write_micro(dir);
  {
    std::ofstream bed(dir / "bad.csv");
    bed << "x,y,z,r\n0.01,0.01,0.01,0.0015\n0.02,0.01,0.01,-0.0015\n";
  }
  expect_input_error("dem run '" + scene + "' --bed '" + (dir / "bad.csv").string() + "'",
                     {"bad.csv", "row 2", "-0.0015"}, dir / "run.h5");
}

TEST(DemCommand, RodOutsideTheBoxIsRefused) {
  TempDir dir;
  // The scene's drag would carry the rod through the far wall.
  const std::string scene = write_micro(dir, "", "");
  { std::ofstream s(dir / "scene.toml", std::ios::app); }
  std::string text = read_file(scene);
  text.replace(text.find("duration_s = 0.001"), 18, "duration_s = 0.5");
  { std::ofstream(scene) << text; }
  expect_input_error("dem run '" + scene + "'", {"intruder.rod.start_x_m", "inside the box"},
                     dir / "run.h5");
}

TEST(DemCommand, UnsafeTimeStepIsRefusedUnlessForced) {
  TempDir dir;
  const std::string scene = write_micro(dir, "", "dt_fraction = 0.3\n");
  expect_input_error("dem run '" + scene + "'", {"run.dt_fraction", "0.3", "force_dt"},
                     dir / "run.h5");
}

}  // namespace
}  // namespace scincus::testing
