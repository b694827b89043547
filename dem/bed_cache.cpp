#include "dem/bed_cache.hpp"

#include <cstdint>
#include <cstdio>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "dem/bed.hpp"

namespace scincus::dem {
namespace fs = std::filesystem;

namespace {

// Raised when what prepare_bed does changes, so beds cached by an earlier version are not reused.
constexpr const char* kCacheFormat = "scincus bed cache 1";

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a 64-bit offset basis and prime
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace

Scene bed_scene(const Scene& scene) {
  Scene bare = scene;
  bare.file.clear();
  bare.intruders.clear();
  bare.swimmer.reset();
  bare.recorders = RecorderSettings{};
  bare.run.duration_s = 0.0;
  bare.run.threads = 0;
  return bare;
}

std::string bed_cache_key(const Scene& scene) {
  const Scene bare = bed_scene(scene);
  nlohmann::json settings;
  settings["format"] = kCacheFormat;
  settings["container"] = core::settings_to_json(bare.container);
  for (const auto& species : bare.species) {
    settings["species"].push_back(core::settings_to_json(species));
  }
  settings["contact"] = core::settings_to_json(bare.contact);
  if (bare.gravity) settings["gravity"] = core::settings_to_json(*bare.gravity);
  settings["bed"] = core::settings_to_json(bare.bed);
  settings["run"] = core::settings_to_json(bare.run);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a(settings.dump())));
  return hex;
}

CachedBed cached_bed(const Scene& scene, const fs::path& cache_dir, int threads) {
  if (scene.bed.source != BedSource::generate) {
    throw core::InputError(scene.file.string(), "bed.source", "file",
                           "generate (a bed named by the scene is read, not cached)");
  }
  CachedBed out;
  const fs::path file =
      cache_dir.empty() ? fs::path() : cache_dir / ("bed-" + bed_cache_key(scene) + ".h5");
  std::error_code ec;
  // 1. A bed prepared earlier.
  if (!file.empty() && fs::exists(file, ec)) {
    try {
      out.grains = read_bed(file, scene);
      out.file = file;
      out.reused = true;
      return out;
    } catch (const std::exception& e) {
      out.note = "cached bed " + file.string() + " not read (" + e.what() + "); prepared anew";
    }
  }
  // 2. Prepare it.
  const Scene bare = bed_scene(scene);
  PrepareResult prepared = prepare_bed(bare, generate_grains(bare), threads);
  if (file.empty() || !out.note.empty()) {
    out.grains = std::move(prepared.grains);
    return out;  // no cache, or the unreadable file stays as it is
  }
  // 3. Keep it, and start from what a later run will read.
  try {
    fs::create_directories(cache_dir);
    write_bed(file, prepared.grains, scene, prepared.packing_fraction);
    out.grains = read_bed(file, scene);
    out.file = file;
  } catch (const std::exception& e) {
    out.note = "bed not cached in " + cache_dir.string() + " (" + e.what() + ")";
    out.grains = std::move(prepared.grains);
  }
  return out;
}

}  // namespace scincus::dem
