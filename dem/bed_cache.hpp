#pragma once
// Prepared beds kept between runs. A bed depends only on the scene's box, grains, contact law,
// gravity, [bed] settings and step (prepare_bed on bed_scene: no body in the box), so a cache file
// is named by a hash of exactly those settings: an edited scene never finds a stale bed, and a
// swimmer driven with another wave (another trial) reuses the same one.
#include <filesystem>
#include <string>

#include "dem/engine.hpp"  // Particles
#include "dem/scene.hpp"

namespace scincus::dem {

// The scene as bed preparation sees it: no intruders, no swimmer (so the settling step is the
// grain–grain one, not shortened by a body's surface speed), no recorders, no run length.
Scene bed_scene(const Scene& scene);

// 16 hex digits: 64-bit FNV-1a of bed_scene's settings (each section's visit() as JSON) and the
// cache format. Two scenes with the same key prepare the same bed, bit for bit.
std::string bed_cache_key(const Scene& scene);

struct CachedBed {
  Particles grains;            // at rest, in grain id order (as read from a bed file)
  std::filesystem::path file;  // the cache file read or written; empty when none was
  bool reused = false;         // read from the cache rather than prepared now
  std::string note;            // why the cache was not used, when it was not
};

// Steps:
//   1. cache_dir/bed-KEY.h5 exists: read it (read_bed) and return it.
//   2. Otherwise prepare the bed (generate_grains, prepare_bed on bed_scene).
//   3. Write it under that name (write_bed: a temporary name, then a rename) and return the grains
//      as read back, so a prepared bed and a reused one start a run from the same state.
// An empty cache_dir means no cache: step 2 only (file empty, no note). A cache folder that cannot
// be made or written, or a cache file that cannot be read, still gives a prepared bed, with the
// reason in `note`; a file already in the cache is never replaced.
// The scene must generate its bed (bed.source = generate): InputError otherwise.
CachedBed cached_bed(const Scene& scene, const std::filesystem::path& cache_dir, int threads = 0);

}  // namespace scincus::dem
