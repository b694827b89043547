// The scincus command line: parsing and wiring only. Each subcommand lives in its own file.
#include <algorithm>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/commands.hpp"
#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/hdf5_file.hpp"
#include "core/interrupt_cleanup.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/output_error.hpp"
#include "core/version.hpp"

namespace {

// Every flag given on this command line, so that an error about a setting names the flag when the
// user typed it and the configuration file (with its line) when that set it (core/error.hpp).
void record_given_flags(const CLI::App& app) {
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() == 0) continue;
    for (const std::string& name : option->get_lnames()) scincus::core::record_flag("--" + name);
  }
  for (const CLI::App* sub : app.get_subcommands()) record_given_flags(*sub);
}

// Edit distance, for "did you mean" (subcommand names are short).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// CLI11 answers a word that is no subcommand with "A subcommand is required" (or, where the
// subcommand is optional, "The following argument was not expected"), naming neither the word nor
// the choices. This names both: the first word left unparsed at the deepest subcommand chosen,
// that subcommand's valid subcommands, and the closest one. Empty when the error is another.
std::string subcommand_message(CLI::App& app, const CLI::ParseError& error) {
  const bool required =
      std::string(error.what()).find("subcommand is required") != std::string::npos;
  const bool extra = dynamic_cast<const CLI::ExtrasError*>(&error) != nullptr;
  if (!required && !extra) return {};
  CLI::App* level = &app;
  std::string path = "scincus";
  for (auto chosen = level->get_subcommands(); !chosen.empty(); chosen = level->get_subcommands()) {
    level = chosen.front();
    path += " " + level->get_name();
  }
  std::vector<std::string> names;
  for (const CLI::App* sub : level->get_subcommands([](CLI::App*) { return true; })) {
    if (!sub->get_group().empty()) names.push_back(sub->get_name());
  }
  if (names.empty()) return {};
  std::string word;
  for (const CLI::App* at = level; at != nullptr && word.empty(); at = at->get_parent()) {
    for (const std::string& argument : at->remaining()) {
      if (!argument.empty() && argument[0] != '-') {
        word = argument;
        break;
      }
    }
  }
  std::string list;
  for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
  if (word.empty()) {
    if (!required) return {};
    return "command line: " + path + " needs a subcommand, one of: " + list;
  }
  std::string closest;
  std::size_t best = 3;  // suggest only a near miss
  for (const auto& name : names) {
    const std::size_t d = edit_distance(word, name);
    if (d < best) best = d, closest = name;
  }
  return "command line: '" + word + "' is not a subcommand of " + path +
         "; expected one of: " + list +
         (closest.empty() ? std::string() : " (did you mean " + closest + "?)");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace scincus;
  core::set_command_line(argc, argv);
  core::install_interrupt_cleanup();

  CLI::App app{
      "scincus: neuromechanics of sand-swimming. Turns x-ray video and EMG of an undulating "
      "animal\n"
      "into kinematics, muscle bursts and mechanical predictions, and compares their timing."};
  app.set_version_flag("--version", std::string("scincus ") + core::kVersion);
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success; 2 bad input (the message names the file, setting or flag);\n"
      "1 runtime failure (a write that failed, an internal error).");
  // Global options are accepted after the subcommand too (scincus dem run s.toml --max-memory 2G).
  app.fallthrough();
  int verbosity = 1;
  app.add_option("-v,--verbosity", verbosity, "0 warnings only, 1 info (default), 2 debug")
      ->check(CLI::Range(0, 2));
  std::string max_memory;
  app.add_option("--max-memory", max_memory,
                 "largest memory a run may plan to use, e.g. 512M or 8G (default: the memory the "
                 "system reports available); a run estimated above it is refused before it starts");
  app.parse_complete_callback([&] {
    core::set_verbosity(verbosity);
    core::set_memory_limit(max_memory);
    record_given_flags(app);
  });

  apps::add_info_command(app);
  apps::add_synth_xray_command(app);
  apps::add_track_command(app);
  apps::add_wave_command(app);
  apps::add_synth_emg_command(app);
  apps::add_emg_command(app);
  apps::add_rft_command(app);
  apps::add_dem_command(app);
  apps::add_dem_lammps_command(app);  // adds export-lammps/import-lammps under dem
  apps::add_synth_trial_command(app);
  apps::add_analyze_command(app);
  apps::add_batch_command(app);
  apps::add_bench_command(app);

  // Exit status (documented in --help and the README): 0 success, 2 bad input, 1 runtime failure.
  // CLI11 reports its own parse errors with codes 104-109; they are bad input like any other.
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& error) {
    return error.get_exit_code();  // a command's own status (batch: some trials failed)
  } catch (const CLI::ParseError& error) {
    if (const std::string message = subcommand_message(app, error); !message.empty()) {
      std::cerr << "scincus: error: " << message << "\n";
      return 2;
    }
    const int code = app.exit(error);
    return code == 0 ? 0 : 2;
  } catch (const core::InputError& error) {
    std::cerr << "scincus: error: " << error.what() << "\n";
    return 2;
  } catch (const core::OutputError& error) {
    std::cerr << "scincus: error: " << error.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    const core::MemoryLimit limit = core::memory_limit();
    std::cerr << "scincus: error: out of memory (limit "
              << (limit.bytes ? core::format_bytes(*limit.bytes) : std::string("unknown")) << ", "
              << limit.source << "); a size the validation could not foresee grew too large\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "scincus: internal error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
