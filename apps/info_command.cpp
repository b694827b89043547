// scincus info TRIAL.h5: which groups a trial holds, their datasets' shapes and units.
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/hdf5_file.hpp"
#include "core/trial_file.hpp"

namespace scincus::apps {
namespace {

struct InfoArguments {
  std::string trial;
  bool json = false;
};

std::string shape_text(const core::DatasetInfo& info) {
  std::string text;
  for (std::size_t i = 0; i < info.dims.size(); ++i) {
    text += (i ? " x " : "") + std::to_string(info.dims[i]);
  }
  return text.empty() ? "scalar" : text;
}

const char* kind_text(core::DatasetInfo::Kind kind) {
  switch (kind) {
    case core::DatasetInfo::Kind::floating: return "float";
    case core::DatasetInfo::Kind::integer: return "integer";
    case core::DatasetInfo::Kind::string: return "string";
    case core::DatasetInfo::Kind::compound: return "table";
    default: return "other";
  }
}

void run_info(const InfoArguments& args) {
  const core::Hdf5File file = core::open_trial(args.trial);
  const auto entries = file.walk();
  core::check_trial_schema(file);  // a malformed schema dataset is an error, not a listing
  if (args.json) {
    nlohmann::json groups = nlohmann::json::array();
    nlohmann::json datasets = nlohmann::json::array();
    for (const auto& entry : entries) {
      if (entry.is_group) {
        groups.push_back(entry.path);
      } else {
        datasets.push_back({{"path", entry.path},
                            {"shape", entry.info.dims},
                            {"type", kind_text(entry.info.kind)},
                            {"units", entry.info.units}});
      }
    }
    print_json({{"file", args.trial},
                {"scincus_version", file.read_string_attribute("/", "scincus_version").value_or("")},
                {"groups", groups},
                {"datasets", datasets}});
    return;
  }
  std::cout << args.trial << "\n";
  if (auto version = file.read_string_attribute("/", "scincus_version")) {
    std::cout << "  written by scincus " << *version << "\n";
  }
  for (const auto& entry : entries) {
    if (entry.is_group) {
      std::cout << fmt::format("  {}/\n", entry.path);
    } else {
      std::cout << fmt::format("    {:<34} {:<8} {:<14} [{}]\n", entry.path,
                               kind_text(entry.info.kind), shape_text(entry.info),
                               entry.info.units.empty() ? "no units" : entry.info.units);
    }
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArguments>();
  auto* command = app.add_subcommand("info", "List the groups of a trial file, with shapes and units");
  command->add_option("trial", args->trial, "Trial file (HDF5)")->required();
  command->add_flag("--json", args->json, "Print the listing as JSON");
  command->callback([args] { run_info(*args); });
}

}  // namespace scincus::apps
