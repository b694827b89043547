#include "core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace scincus::core {

spdlog::logger& log() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto created = spdlog::stderr_color_mt("scincus");
    created->set_pattern("[%l] %v");
    created->set_level(spdlog::level::info);
    return created;
  }();
  return *logger;
}

void set_verbosity(int level) {
  log().set_level(level <= 0 ? spdlog::level::warn
                             : level == 1 ? spdlog::level::info : spdlog::level::debug);
}

}  // namespace scincus::core
