#pragma once
// One function per subcommand, each in its own file; main.cpp lists them in order.
#include <CLI/CLI.hpp>

namespace scincus::apps {

void add_info_command(CLI::App& app);

}  // namespace scincus::apps
