// Reading the analysis TOML (analysis/pipeline.hpp: load_analysis_config) and echoing it as
// the "settings used" of the report.
#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/pipeline.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"
#include "dem/shipped_scenes.hpp"

namespace scincus::analysis {
namespace fs = std::filesystem;

namespace {

// analysis.dem needs a shipped scene or a scene file that exists (empty: the shipped default),
// and a bed file, when one is named, that exists; relative paths are read from `folder` (the
// configuration's, as a user writing it expects).
void check_dem_scene(AnalysisSettings& analysis, const std::string& file, const fs::path& folder) {
  if (!analysis.dem) return;
  auto existing = [&](std::string& path, const std::string& field, const std::string& what) {
    if (fs::path(path).is_relative()) path = (folder / path).string();
    if (!fs::is_regular_file(path)) throw core::InputError(file, field, path, what);
  };
  auto& scene = analysis.dem_scene;
  if (!scene.empty() && !dem::is_shipped_scene(scene)) {
    existing(scene, "analysis.dem_scene",
             "an existing scene file or a shipped scene (" +
                 fmt::format("{}", fmt::join(dem::shipped_scene_names(), ", ")) + ")");
  }
  if (!analysis.dem_bed.empty())
    existing(analysis.dem_bed, "analysis.dem_bed", "an existing bed file");
}

// The sections' own validation, once every section is read.
void check_sections(const AnalysisConfig& config, const std::string& file) {
  tracking::validate(config.tracking);
  config.wave_fit.validate();
  rft::validate(config.rft);
  rft::validate(config.body);
  if (config.analysis.curvature_positions < 3) {
    throw core::InputError(file, "analysis.curvature_positions",
                           std::to_string(config.analysis.curvature_positions), "at least 3");
  }
  tracking::validate(config.curvature);
  if (config.analysis.sweep_steps < 2) {
    throw core::InputError(file, "analysis.sweep_steps",
                           std::to_string(config.analysis.sweep_steps), "at least 2");
  }
}

}  // namespace

nlohmann::json AnalysisConfig::to_json() const {
  nlohmann::json json;
  json["config_file"] = source.empty() ? std::string("(defaults)") : source;
  json["analysis"] = core::settings_to_json(analysis);
  nlohmann::json electrode_list = nlohmann::json::array();
  for (const auto& e : electrodes) {
    electrode_list.push_back({{"channel", e.channel}, {"s_svl", e.s_svl}, {"side", e.side}});
  }
  json["electrodes"] = electrode_list.empty() ? nlohmann::json("from the trial file")
                                              : nlohmann::json(electrode_list.dump());
  json["tracking"] = core::settings_to_json(tracking);
  json["wave_fit"] = core::settings_to_json(wave_fit);
  json["curvature"] = core::settings_to_json(curvature);
  json["emg"] = core::settings_to_json(emg);
  json["phase"] = core::settings_to_json(phase);
  json["body"] = core::settings_to_json(body);
  json["rft"] = core::settings_to_json(rft);
  json["figures"] = core::settings_to_json(figures);
  return json;
}

AnalysisConfig load_analysis_config(const fs::path& path) {
  AnalysisConfig config;
  config.source = path.string();
  const toml::table root = core::load_toml(path);
  const std::string file = path.string();
  static const char* kSections[] = {"analysis", "electrodes", "tracking", "wave_fit", "curvature",
                                    "emg",      "phase",      "body",     "rft",      "figures"};
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(std::begin(kSections), std::end(kSections), name) == std::end(kSections)) {
      throw core::InputError(file, name + " (" + core::where(node) + ")", "",
                             "a known section: analysis, electrodes, tracking, wave_fit, "
                             "curvature, emg, phase, body, rft, figures");
    }
  }
  auto section = [&](const char* name, auto& options) {
    const toml::node* node = root.get(name);
    if (!node) return;
    const toml::table* table = node->as_table();
    if (!table)
      throw core::InputError(file, std::string(name) + " (" + core::where(*node) + ")", "",
                             "a table");
    core::load_settings(*table, file, name, options);
  };
  section("analysis", config.analysis);
  check_dem_scene(config.analysis, file, path.parent_path());
  section("tracking", config.tracking);
  section("wave_fit", config.wave_fit);
  section("curvature", config.curvature);
  section("emg", config.emg);
  section("phase", config.phase);
  section("body", config.body);
  section("rft", config.rft);
  section("figures", config.figures);
  if (const toml::node* node = root.get("electrodes")) {
    const toml::array* array = node->as_array();
    if (!array) {
      throw core::InputError(file, "electrodes (" + core::where(*node) + ")", "",
                             "an array of tables [[electrodes]]");
    }
    int index = 0;
    for (const auto& element : *array) {
      const std::string field = fmt::format("electrodes[{}] ({})", index++, core::where(element));
      const toml::table* table = element.as_table();
      if (!table) throw core::InputError(file, field, "", "a table with channel, s_svl, side");
      ElectrodeConfig electrode;
      for (const auto& [key, value] : *table) {
        const std::string k(key.str());
        if (k == "channel") {
          if (value.is_string())
            electrode.channel = *value.value<std::string>();
          else if (value.is_integer())
            electrode.channel = std::to_string(*value.value<std::int64_t>());
          else
            throw core::InputError(file, field + ".channel", "", "a channel name or 1-based index");
        } else if (k == "s_svl") {
          if (!value.is_number()) throw core::InputError(file, field + ".s_svl", "", "a number");
          electrode.s_svl = *value.value<double>();
        } else if (k == "side") {
          if (!value.is_string())
            throw core::InputError(file, field + ".side", "", "left or right");
          electrode.side = *value.value<std::string>();
          if (!core::parse_side(electrode.side)) {
            throw core::InputError(file, field + ".side", electrode.side, "left or right");
          }
        } else {
          throw core::InputError(file, field + "." + k, "", "unknown key (channel, s_svl, side)");
        }
      }
      check_electrode(electrode, file, field);
      config.electrodes.push_back(electrode);
    }
  }
  check_sections(config, file);
  return config;
}

void check_electrode(const ElectrodeConfig& electrode, const std::string& file,
                     const std::string& field) {
  if (electrode.channel.empty())
    throw core::InputError(file, field + ".channel", "missing", "a channel");
  if (!std::isfinite(electrode.s_svl) || electrode.s_svl < 0) {
    throw core::InputError(file, field + ".s_svl", core::format_value(electrode.s_svl),
                           "a position in SVL >= 0");
  }
  if (electrode.side.empty())
    throw core::InputError(file, field + ".side", "missing", "left or right");
  if (!core::parse_side(electrode.side))
    throw core::InputError(file, field + ".side", electrode.side, "left or right");
}

void check_analysis_config(AnalysisConfig& config, const fs::path& scene_folder) {
  check_dem_scene(config.analysis, "", scene_folder);
  check_sections(config, "");
}

}  // namespace scincus::analysis
