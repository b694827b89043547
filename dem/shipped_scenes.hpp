#pragma once
// Scenes built into scincus, by name: the text of dem/scenes/NAME.toml compiled in
// (dem/shipped_scene_text.cpp.in), so a default needs no file to be found at run time.
#include <string>
#include <vector>

#include "dem/scene.hpp"

namespace scincus::dem {

// "sandfish_reduced": the 12 cm tapered sandfish in a 25 000-grain bed of 3 mm glass
// (dem/scenes/sandfish_reduced.toml), the default scene of `analyze` with [analysis] dem = true.
std::vector<std::string> shipped_scene_names();
bool is_shipped_scene(const std::string& name);
// Parsed and validated as load_scene does a file; its source reads "shipped scene NAME".
// InputError naming `field` and listing the shipped names for an unknown one.
Scene shipped_scene(const std::string& name, const std::string& field = "scene");
// A scene file, or a shipped scene by name where no file of that name exists: what the command
// line, the Python module and analyze accept as a scene.
Scene load_scene_or_shipped(const std::string& file_or_name);

}  // namespace scincus::dem
