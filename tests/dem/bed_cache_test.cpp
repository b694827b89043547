// Prepared beds kept between runs (dem/bed_cache.hpp), and the scenes built into scincus
// (dem/shipped_scenes.hpp).
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "dem/bed_cache.hpp"
#include "dem/shipped_scenes.hpp"
#include "tests/dem/dem_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem {
namespace {

using scincus::testing::read_file;
using scincus::testing::TempDir;
using scincus::testing::write_file;

// 150 glass beads in a 2 × 2 cm box: a bed that settles in a fraction of a second of CPU.
Scene cached_scene() {
  Scene s = testing::glass_scene();
  s.container.size_m = {0.02, 0.02, 0.06};
  s.container.floor = s.container.walls_x = s.container.walls_y = true;
  s.gravity = GravitySettings{};
  s.bed.count = 150;
  s.bed.max_settle_s = 0.3;
  return s;
}

void expect_same_grains(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]) << i;
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.y[i], b.y[i]) << i;
    ASSERT_EQ(a.z[i], b.z[i]) << i;
    ASSERT_EQ(a.radius[i], b.radius[i]) << i;
  }
}

TEST(BedCache, KeyFollowsWhatTheBedDependsOnAndNothingElse) {
  const Scene base = cached_scene();
  const std::string key = bed_cache_key(base);
  EXPECT_EQ(key.size(), 16u);
  EXPECT_EQ(key.find_first_not_of("0123456789abcdef"), std::string::npos) << key;
  // What a run does with the bed does not change it: the swimmer, its wave, the run's length, the
  // threads, the recorders, the file the scene came from.
  Scene run = base;
  run.swimmer = SwimmerSettings{};
  run.swimmer->a_over_lambda = 0.31;
  run.intruders.push_back(IntruderSettings{});
  run.run.duration_s = 7.0;
  run.run.threads = 2;
  run.recorders.interval_s = 1e-2;
  run.file = "elsewhere.toml";
  EXPECT_EQ(bed_cache_key(run), key);
  // What the grains are, where they are put, and how they settle does.
  auto differs = [&](auto edit) {
    Scene s = base;
    edit(s);
    return bed_cache_key(s) != key;
  };
  EXPECT_TRUE(differs([](Scene& s) { s.bed.seed = 2; }));
  EXPECT_TRUE(differs([](Scene& s) { s.bed.count = 151; }));
  EXPECT_TRUE(differs([](Scene& s) { s.species[0].k *= 1.01; }));
  EXPECT_TRUE(differs([](Scene& s) { s.species.push_back(s.species[0]); }));
  EXPECT_TRUE(differs([](Scene& s) { s.container.size_m[0] = 0.021; }));
  EXPECT_TRUE(differs([](Scene& s) { s.contact.rotation = !s.contact.rotation; }));
  EXPECT_TRUE(differs([](Scene& s) { s.gravity.reset(); }));
  EXPECT_TRUE(differs([](Scene& s) { s.run.dt_fraction = 0.025; }));
}

TEST(BedCache, PreparesOnceThenReusesTheSameGrains) {
  TempDir cache;
  const Scene scene = cached_scene();
  const CachedBed first = cached_bed(scene, cache / "beds", 1);
  EXPECT_FALSE(first.reused);
  EXPECT_TRUE(first.note.empty()) << first.note;
  EXPECT_EQ(first.file, cache / "beds" / ("bed-" + bed_cache_key(scene) + ".h5"));
  ASSERT_TRUE(std::filesystem::is_regular_file(first.file));
  EXPECT_EQ(first.grains.size(), 150u);
  // At rest, as a bed file is read: a prepared bed and a reused one start a run alike.
  for (std::size_t i = 0; i < first.grains.size(); ++i) ASSERT_EQ(first.grains.vx[i], 0.0);

  const auto bytes = read_file(first.file);
  const CachedBed second = cached_bed(scene, cache / "beds", 1);
  EXPECT_TRUE(second.reused);
  EXPECT_EQ(second.file, first.file);
  expect_same_grains(first.grains, second.grains);
  EXPECT_EQ(read_file(first.file), bytes);  // read, not rewritten

  // Another seed is another bed, beside the first.
  Scene other = scene;
  other.bed.seed = 5;
  const CachedBed third = cached_bed(other, cache / "beds", 1);
  EXPECT_FALSE(third.reused);
  EXPECT_NE(third.file, first.file);
  EXPECT_EQ(read_file(first.file), bytes);
}

TEST(BedCache, NoCacheFolderPreparesWithoutAFile) {
  const CachedBed bed = cached_bed(cached_scene(), {}, 1);
  EXPECT_FALSE(bed.reused);
  EXPECT_TRUE(bed.file.empty());
  EXPECT_TRUE(bed.note.empty()) << bed.note;
  EXPECT_EQ(bed.grains.size(), 150u);
}

TEST(BedCache, AnUnusableCacheStillGivesABedAndLeavesFilesAlone) {
  TempDir work;
  const Scene scene = cached_scene();
  // The cache folder's path is a user's file: not touched, the bed prepared without a cache.
  write_file(work / "not_a_folder", "a user's notes\n");
  const CachedBed in_file = cached_bed(scene, work / "not_a_folder", 1);
  EXPECT_FALSE(in_file.reused);
  EXPECT_TRUE(in_file.file.empty());
  EXPECT_NE(in_file.note.find("not cached"), std::string::npos) << in_file.note;
  EXPECT_EQ(in_file.grains.size(), 150u);
  EXPECT_EQ(read_file(work / "not_a_folder"), "a user's notes\n");

  // A file under the cache's name that is not a bed: reported, prepared anew, never replaced.
  std::filesystem::create_directories(work / "beds");
  const auto name = work / "beds" / ("bed-" + bed_cache_key(scene) + ".h5");
  write_file(name, "not HDF5");
  const CachedBed broken = cached_bed(scene, work / "beds", 1);
  EXPECT_FALSE(broken.reused);
  EXPECT_NE(broken.note.find(name.string()), std::string::npos) << broken.note;
  EXPECT_EQ(broken.grains.size(), 150u);
  EXPECT_EQ(read_file(name), "not HDF5");
}

TEST(BedCache, ASceneThatNamesItsBedIsRefused) {
  Scene scene = cached_scene();
  scene.bed.source = BedSource::file;
  scene.bed.file = "bed.h5";
  TempDir cache;
  try {
    cached_bed(scene, cache.path(), 1);
    FAIL() << "a scene with its own bed file was cached";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bed.source"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(cache.path()));
}

TEST(ShippedScenes, TheBuiltInTextIsTheSceneFile) {
  // The compiled-in text is generated from dem/scenes/sandfish_reduced.toml; a stale build or a
  // hand edit of the generated file would show here as a difference in some setting.
  const Scene built_in = shipped_scene("sandfish_reduced");
  const Scene file =
      load_scene(std::filesystem::path(SCINCUS_SOURCE_DIR) / "dem/scenes/sandfish_reduced.toml");
  ASSERT_TRUE(built_in.swimmer);
  EXPECT_EQ(built_in.bed.count, 25000);
  EXPECT_EQ(built_in.file.string(), "shipped scene sandfish_reduced");
  EXPECT_EQ(core::settings_to_json(*built_in.swimmer), core::settings_to_json(*file.swimmer));
  EXPECT_EQ(core::settings_to_json(built_in.container), core::settings_to_json(file.container));
  EXPECT_EQ(core::settings_to_json(built_in.run), core::settings_to_json(file.run));
  EXPECT_EQ(bed_cache_key(built_in), bed_cache_key(file));
  EXPECT_TRUE(is_shipped_scene("sandfish_reduced"));
  EXPECT_FALSE(is_shipped_scene("dem/scenes/sandfish_reduced.toml"));
}

TEST(ShippedScenes, AnUnknownNameListsTheShippedOnes) {
  try {
    shipped_scene("sandfish_huge", "analysis.dem_scene");
    FAIL() << "an unknown shipped scene was accepted";
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("analysis.dem_scene"), std::string::npos) << what;
    EXPECT_NE(what.find("sandfish_huge"), std::string::npos) << what;
    EXPECT_NE(what.find("sandfish_reduced"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace scincus::dem
