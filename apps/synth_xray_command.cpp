// scincus synth xray --out DIR: a synthetic x-ray trial with known marker positions and wave.
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/error.hpp"
#include "tracking/xray_renderer.hpp"

namespace scincus::apps {
namespace {

struct SynthXrayArguments {
  std::string out;
  std::string size = "512x512";
  bool json = false;
  tracking::XraySynthOptions options;
};

void parse_size(const std::string& text, int& width, int& height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
    throw core::InputError("", "--size", text, "WxH in pixels, e.g. 512x512");
  }
  width = w;
  height = h;
}

void run_synth_xray(SynthXrayArguments& args) {
  parse_size(args.size, args.options.width, args.options.height);
  const auto plan = tracking::write_synthetic_xray(args.out, args.options);
  const auto& wave = plan.wave;
  if (args.json) {
    print_json({{"out", args.out},
                {"frames", args.options.frames},
                {"markers", args.options.markers},
                {"fps", args.options.fps},
                {"px_per_mm", plan.px_per_mm},
                {"A_mm", wave.amplitude_m() * 1e3},
                {"lambda_mm", wave.lambda_m() * 1e3},
                {"f_hz", wave.f_hz()},
                {"v_w_mm_s", wave.wave_speed_m_s() * 1e3},
                {"v_x_mm_s", plan.v_x_m_s * 1e3},
                {"eta", args.options.eta}});
    return;
  }
  fmt::print(
      "{}: {} frames of {}x{} at {} fps, {} markers, {:.4g} px/mm (xray.avi, trial.h5, "
      "truth.json)\n",
      args.out, args.options.frames, args.options.width, args.options.height, args.options.fps,
      args.options.markers, plan.px_per_mm);
}

// `synth` groups the generators of several modules; whichever registers first creates it.
CLI::App* synth_group(CLI::App& app) {
  const auto existing =
      app.get_subcommands([](CLI::App* sub) { return sub->get_name() == "synth"; });
  if (!existing.empty()) return existing.front();
  auto* synth =
      app.add_subcommand("synth", "Generate synthetic recordings with known ground truth");
  synth->require_subcommand(1);
  return synth;
}

}  // namespace

void add_synth_xray_command(CLI::App& app) {
  auto args = std::make_shared<SynthXrayArguments>();
  auto& o = args->options;
  auto* command = synth_group(app)->add_subcommand(
      "xray", "Render a synthetic x-ray video of a swimming body with lead markers, and its truth");
  command->add_option("--out", args->out, "Output folder: xray.avi, trial.h5, truth.json")
      ->required();
  command->add_option("--seed", o.seed, "Random seed (same seed, same video)")
      ->capture_default_str();
  command->add_option("--frames", o.frames, "Number of frames")->capture_default_str();
  command->add_option("--fps", o.fps, "Frame rate, frames/s")->capture_default_str();
  command->add_option("--size", args->size, "Image size WxH, px")->capture_default_str();
  command->add_option("--markers", o.markers, "Lead markers on the midline")->capture_default_str();
  command->add_option("--marker-diameter-px", o.marker_diameter_px, "Marker diameter, px")
      ->capture_default_str();
  command->add_option("--a-over-lambda", o.a_over_lambda, "Amplitude over wavelength")
      ->capture_default_str();
  command->add_option("--xi", o.xi, "Number of waves on the body")->capture_default_str();
  command->add_option("--frequency", o.f_hz, "Undulation frequency, Hz")->capture_default_str();
  command->add_option("--eta", o.eta, "Wave efficiency v_x / v_w")->capture_default_str();
  command->add_option("--cnr", o.cnr, "Marker contrast-to-noise ratio")->capture_default_str();
  command->add_option("--distortion", o.distortion, "Barrel distortion at the image corner")
      ->capture_default_str();
  command->add_option("--body-length-mm", o.body_length_mm, "Body length, mm")
      ->capture_default_str();
  command->add_option("--px-per-mm", o.px_per_mm, "Image scale, px/mm (0 = fit the path)")
      ->capture_default_str();
  command->add_flag("--json", args->json, "Print the truth summary as JSON");
  command->callback([args] { run_synth_xray(*args); });
}

}  // namespace scincus::apps
