#pragma once
// Logging to stderr through spdlog, so stdout stays clean for --json and CSV output.
#include <spdlog/spdlog.h>

namespace scincus::core {

// The project's logger ("scincus"), created on first use, writing to stderr.
spdlog::logger& log();
// 0 = warnings and errors only, 1 = info (default), 2 = debug.
void set_verbosity(int level);

}  // namespace scincus::core
