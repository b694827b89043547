#include "dem/shipped_scenes.hpp"

#include <filesystem>
#include <system_error>

#include "core/error.hpp"

namespace scincus::dem {
namespace detail {
extern const char* const kSandfishReducedToml;  // shipped_scene_text.cpp, generated
}

std::vector<std::string> shipped_scene_names() {
  return {"sandfish_reduced"};
}

bool is_shipped_scene(const std::string& name) {
  return name == "sandfish_reduced";
}

Scene shipped_scene(const std::string& name, const std::string& field) {
  if (!is_shipped_scene(name)) {
    std::string names;
    for (const auto& known : shipped_scene_names()) names += (names.empty() ? "" : ", ") + known;
    throw core::InputError("", field, name, "a scene file or a shipped scene (" + names + ")");
  }
  return parse_scene(detail::kSandfishReducedToml, "shipped scene " + name);
}

Scene load_scene_or_shipped(const std::string& file_or_name) {
  std::error_code ec;
  if (is_shipped_scene(file_or_name) && !std::filesystem::exists(file_or_name, ec)) {
    return shipped_scene(file_or_name);
  }
  return load_scene(file_or_name);
}

}  // namespace scincus::dem
