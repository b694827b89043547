// scincus bench accuracy [--quick] --out DIR [--json]: runs each module's accuracy-versus-time
// sweep and writes DIR/ACCURACY.md with one log–log figure per module (run with --out docs to
// regenerate the project's docs/ACCURACY.md). Wiring only: each sweep lives in its module.
#include <chrono>
#include <ctime>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/accuracy.hpp"
#include "core/atomic_directory.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/version.hpp"
#include "dem/accuracy_sweep.hpp"
#include "emg/accuracy_sweep.hpp"
#include "report/accuracy_page.hpp"
#include "rft_model/accuracy_sweep.hpp"
#include "tracking/accuracy_sweep.hpp"

namespace scincus::apps {
namespace {

struct BenchAccuracyArguments {
  bool quick = false;
  std::string out;
  bool json = false;
};

std::string utc_date() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d", &utc);
  return text;
}

void run_bench_accuracy(const BenchAccuracyArguments& args) {
  // The output-folder rule is checked before any sweep runs (a folder of the user's is refused).
  core::AtomicDirectory folder(args.out);
  using Sweep = std::function<core::AccuracySweep(bool)>;
  const std::vector<std::pair<std::string, Sweep>> sweeps = {
      {"tracking: marker localization", tracking::localization_accuracy_sweep},
      {"tracking: marker localization, textured", tracking::textured_localization_accuracy_sweep},
      {"tracking: wave fit", tracking::wave_fit_accuracy_sweep},
      {"emg: burst onsets", emg::detector_accuracy_sweep},
      {"rft_model: quadrature", rft::quadrature_accuracy_sweep},
      {"dem: time step", dem::time_step_accuracy_sweep},
  };
  report::AccuracyPageInput page;
  page.quick = args.quick;
  page.command =
      std::string("scincus bench accuracy") + (args.quick ? " --quick" : "") + " --out " + args.out;
  page.machine = fmt::format("scincus {}, {}, a machine with {} hardware threads", core::kVersion,
                             utc_date(), std::thread::hardware_concurrency());
  page.elsewhere = {
      "core: harmonics of the arc-length Fourier series, chosen from the analytic decay rate; the "
      "midline's arc length equals L within 1e-9 for A/λ 0.01–1 (tests/core/body_wave_test.cpp).",
      "tracking: localization against the Cramér–Rao bound and the wave fit's standard-error "
      "coverage over 50 seeded trials: [tracking.md](tracking.md).",
      "tracking: accuracy against time for each method on textured frames from a second, "
      "independent renderer, with a difference-of-Gaussians + weighted-centroid reference beside "
      "it, and the four real pig x-ray videos against XMALab, unseeded: "
      "[tracking.md](tracking.md), "
      "\"Textured frames\" and \"Real-video results\".",
      "emg: every detector and SNR with missed and false bursts, and two generators built "
      "independently of emg/synth: [emg.md](emg.md).",
      "rft_model: elements × Gauss points × phases, error of η and of the phase lag: "
      "[rft_model.md](rft_model.md).",
      "dem: rod drag and swimmer η against dt, skin and bed size, energy drift against dt: "
      "[dem.md](dem.md).",
      "neuromech: phase-lag error per electrode on constructed trials, and on three midline "
      "families that are not the project's wave model, through analyze with EMG at 12 and 3 dB: "
      "[neuromech.md](neuromech.md)."};
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& [name, sweep] : sweeps) {
    const auto start = std::chrono::steady_clock::now();
    page.sweeps.push_back(sweep(args.quick));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    core::log().info("bench accuracy: {} ({} settings, {:.1f} s)", name,
                     page.sweeps.back().points.size(), seconds);
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : page.sweeps.back().points) {
      points.push_back({{"setting", p.setting},
                        {"error", number_or_null(p.error)},
                        {"cost", number_or_null(p.cost)},
                        {"default", p.is_default}});
    }
    summary.push_back({{"module", page.sweeps.back().module},
                       {"title", page.sweeps.back().title},
                       {"error_label", page.sweeps.back().error_label},
                       {"cost_label", page.sweeps.back().cost_label},
                       {"points", points}});
  }
  report::write_accuracy_page(folder, page);
  if (args.json)
    print_json({{"page", (std::filesystem::path(args.out) / "ACCURACY.md").string()},
                {"sweeps", summary}});
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Measurements of scincus itself");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchAccuracyArguments>();
  auto* accuracy = bench->add_subcommand(
      "accuracy", "Each module's accuracy-versus-time sweep → DIR/ACCURACY.md with figures");
  accuracy->add_flag("--quick", args->quick, "fewer settings and smaller problems (seconds)");
  accuracy->add_option("--out", args->out, "output folder (docs to regenerate docs/ACCURACY.md)")
      ->required();
  accuracy->add_flag("--json", args->json, "print the sweeps as JSON");
  accuracy->callback([args] { run_bench_accuracy(*args); });
}

}  // namespace scincus::apps
