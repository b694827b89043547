// scincus rft: granular resistive force theory — swimming speed, internal torque, predicted muscle
// timing; `rft sweep` over a parameter; `rft fit-forcelaw` to turn a drag table into a medium.
#include <charconv>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "core/units.hpp"
#include "rft_model/forcelaw_fit.hpp"
#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"

namespace scincus::apps {
namespace {

// Numbers are read as text and converted here, so that "nan", "inf" or "12mm" get one message
// naming the flag.
struct RftArguments {
  std::string a_over_lambda = "0.2", xi = "1", length_mm = "100", width_mm = "16";
  std::string head_drag = "0.3", medium, law, frequency_hz = "2";
  std::string tail_width_fraction = "1", taper_start = "0";
  bool recoil = false;
  std::string elements = "32", phases = "64", gauss_points = "2";
  std::string positions_svl = "0.3,0.5,0.7,0.9,1.1", svl_over_length = "0.6";
  std::string out;
  bool json = false;
  // sweep
  std::string param = "a-over-lambda", from, to, steps, csv;
  bool sweep_json = false;
  // fit-forcelaw
  std::string drag_table, fit_law = "seed", fit_out;
  bool fit_json = false;
};

double number(const std::string& text, const char* flag) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(value)) {
    throw core::InputError("", flag, text, "expected a finite number");
  }
  return value;
}

int integer(const std::string& text, const char* flag) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) {
    throw core::InputError("", flag, text, "expected an integer");
  }
  return value;
}

struct Inputs {
  rft::Medium medium;
  rft::Body body;
  rft::WaveSpec wave;
  rft::PropulsionOptions options;
};

Inputs make_inputs(const RftArguments& a) {
  Inputs in;
  in.medium = rft::named_medium(a.medium);
  if (!a.law.empty()) {
    rft::ForceLaw law;
    if (!(a.law == "seed" || a.law == "friction") || !rft::parse(a.law, law)) {
      throw core::InputError("", "--law", a.law, "expected seed or friction");
    }
    if (!in.medium.granular()) {
      throw core::InputError(
          a.medium, "--law", a.law,
          "the medium uses the low_reynolds law; --law applies to granular media");
    }
    in.medium.law = law;
  }
  in.wave.a_over_lambda = number(a.a_over_lambda, "--a-over-lambda");
  in.wave.xi = number(a.xi, "--xi");
  in.wave.f_hz = number(a.frequency_hz, "--frequency-hz");
  in.body.length_m = core::mm_to_m(number(a.length_mm, "--length-mm"));
  in.body.width_m = core::mm_to_m(number(a.width_mm, "--width-mm"));
  if (a.length_mm.size() && in.body.length_m <= 0.0) {
    throw core::InputError("", "--length-mm", a.length_mm, "must be > 0");
  }
  if (in.body.width_m <= 0.0) throw core::InputError("", "--width-mm", a.width_mm, "must be > 0");
  in.body.tail_width_fraction = number(a.tail_width_fraction, "--tail-width-fraction");
  // A taper starts at --taper-start (fraction of L) only when the tail is narrower.
  if (in.body.tail_width_fraction != 1.0) {
    in.body.taper_start = number(a.taper_start, "--taper-start");
  }
  if (a.head_drag == "none")
    in.body.head_drag = 0.0;
  else if (a.head_drag == "plate")
    in.body.head_drag = 1.0;
  else {
    in.body.head_drag = number(a.head_drag, "--head-drag");
    if (in.body.head_drag < 0.0) {
      throw core::InputError("", "--head-drag", a.head_drag,
                             "expected none, plate or a fraction >= 0 of a flat plate");
    }
  }
  in.options.recoil = a.recoil;
  in.options.elements = integer(a.elements, "--elements");
  in.options.phases = integer(a.phases, "--phases");
  in.options.gauss_points = integer(a.gauss_points, "--gauss-points");
  in.options.svl_over_length = number(a.svl_over_length, "--svl-over-length");
  in.options.positions_svl.clear();
  std::string item;
  for (std::size_t begin = 0; begin <= a.positions_svl.size();) {
    const std::size_t comma = std::min(a.positions_svl.find(',', begin), a.positions_svl.size());
    item = a.positions_svl.substr(begin, comma - begin);
    in.options.positions_svl.push_back(number(item, "--positions-svl"));
    begin = comma + 1;
  }
  rft::validate(in.medium, a.medium);
  rft::validate(in.body);
  rft::validate(in.wave);
  rft::validate(in.options);
  return in;
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? number_or_null(*value) : nlohmann::json(nullptr);
}

void write_trial(const std::string& path, const Inputs& in, const rft::Propulsion& p) {
  core::TrialOutput output(path, /*keep_existing=*/true);
  core::Hdf5File& file = output.file();
  const std::string group = "/model/rft";
  file.ensure_group(group);
  core::write_settings(file, group, in.options);
  core::write_settings(file, group, in.body);
  core::write_settings(file, group, in.wave);
  rft::Medium medium = in.medium;
  core::write_settings(file, group, medium);
  file.write_attribute(group, "termination", std::string(rft::to_string(p.termination)));
  file.write_attribute(group, "message", p.message);
  file.write_attribute(group, "eta", p.eta);
  file.write_attribute(group, "speed_bl_per_cycle", p.speed_bl_per_cycle);
  file.write_attribute(group, "lambda_over_L", p.lambda_over_length);
  file.write_attribute(group, "power_w", p.power_w);
  file.write_attribute(group, "cot", p.cost_of_transport);
  file.write_attribute(group, "v_torque_over_v_curvature", p.v_torque_over_v_curvature);
  file.write_attribute(group, "side_mismatch", p.side_mismatch);
  core::write_field(file, group, p.torque);
  std::vector<double> s_svl, s_m, on_l, off_l, lag_l, on_r, off_r, lag_r;
  const double nan = std::nan("");
  for (const auto& q : p.positions) {
    s_svl.push_back(q.s_svl);
    s_m.push_back(q.s_m);
    on_l.push_back(q.left.onset_phase.value_or(nan));
    off_l.push_back(q.left.offset_phase.value_or(nan));
    lag_l.push_back(q.left.phase_lag.value_or(nan));
    on_r.push_back(q.right.onset_phase.value_or(nan));
    off_r.push_back(q.right.offset_phase.value_or(nan));
    lag_r.push_back(q.right.phase_lag.value_or(nan));
  }
  core::write_vector(file, group + "/predicted_positions_svl", s_svl, "SVL");
  core::write_vector(file, group + "/predicted_positions_s", s_m, "m");
  core::write_vector(file, group + "/onset_phase_left", on_l, "cycles");
  core::write_vector(file, group + "/offset_phase_left", off_l, "cycles");
  core::write_vector(file, group + "/phase_lag_left", lag_l, "cycles");
  core::write_vector(file, group + "/onset_phase_right", on_r, "cycles");
  core::write_vector(file, group + "/offset_phase_right", off_r, "cycles");
  core::write_vector(file, group + "/phase_lag_right", lag_r, "cycles");
  output.commit();
}

void run_rft(const RftArguments& a) {
  const Inputs in = make_inputs(a);
  const rft::Propulsion p = rft::solve_propulsion(in.medium, in.body, in.wave, in.options);
  if (p.termination != rft::Termination::converged) {
    throw core::SolveError("", "forward speed", "", p.message);
  }
  if (!a.out.empty()) write_trial(a.out, in, p);
  if (a.json) {
    nlohmann::json positions = nlohmann::json::array();
    for (const auto& q : p.positions) {
      positions.push_back({{"s_svl", q.s_svl},
                           {"s_m", q.s_m},
                           {"onset_phase", optional_number(q.left.onset_phase)},
                           {"offset_phase", optional_number(q.left.offset_phase)},
                           {"phase_lag", optional_number(q.left.phase_lag)}});
    }
    print_json({{"eta", number_or_null(p.eta)},
                {"speed_bl_per_cycle", number_or_null(p.speed_bl_per_cycle)},
                {"lambda_over_L", number_or_null(p.lambda_over_length)},
                {"power_w", number_or_null(p.power_w)},
                {"cot", number_or_null(p.cost_of_transport)},
                {"v_torque_over_v_curvature", number_or_null(p.v_torque_over_v_curvature)},
                {"side", "left"},
                {"positions", positions},
                {"termination", rft::to_string(p.termination)},
                {"message", p.message},
                {"torque_side_mismatch", number_or_null(p.side_mismatch)},
                {"recoil_fallback_phases", p.recoil_fallback_phases},
                {"recoil_multistart_phases", p.recoil_multistart_phases},
                {"medium",
                 {{"name", in.medium.name},
                  {"source", in.medium.source},
                  {"law", rft::to_string(in.medium.law)}}},
                {"settings", core::settings_to_json(in.options)}});
    return;
  }
  std::cout << fmt::format("medium: {} ({} law) — {}\n", in.medium.name,
                           rft::to_string(in.medium.law), in.medium.source);
  std::cout << fmt::format("eta = {:.4f}   speed = {:.4f} body lengths/cycle   lambda/L = {:.4f}\n",
                           p.eta, p.speed_bl_per_cycle, p.lambda_over_length);
  std::cout << fmt::format(
      "power = {:.4g} W   cost of transport = {:.4g}   v_torque/v_curvature = "
      "{:.3f}\n",
      p.power_w, p.cost_of_transport, p.v_torque_over_v_curvature);
  std::cout << "predicted activation, left side (onset/offset in cycles from t = 0; lag in cycles, "
               "onset relative to maximal convexity of the left side):\n";
  for (const auto& q : p.positions) {
    auto show = [](const std::optional<double>& v) {
      return v ? fmt::format("{:8.4f}", *v) : std::string("     n/a");
    };
    std::cout << fmt::format("  s = {:.2f} SVL   onset {}   offset {}   lag {}\n", q.s_svl,
                             show(q.left.onset_phase), show(q.left.offset_phase),
                             show(q.left.phase_lag));
  }
  std::cout << p.message << "\n";
}

std::string param_key(rft::SweepParameter parameter) {
  switch (parameter) {
    case rft::SweepParameter::a_over_lambda:
      return "a_over_lambda";
    case rft::SweepParameter::xi:
      return "xi";
    case rft::SweepParameter::head_drag:
      return "head_drag";
  }
  return "value";
}

void run_sweep(const RftArguments& a) {
  const Inputs in = make_inputs(a);
  rft::SweepParameter parameter;
  if (!rft::parse(a.param, parameter)) {
    throw core::InputError("", "--param", a.param, "expected a-over-lambda, xi or head-drag");
  }
  const double from = number(a.from, "--from"), to = number(a.to, "--to");
  const int steps = integer(a.steps, "--steps");
  const rft::Sweep sweep =
      rft::run_sweep(in.medium, in.body, in.wave, in.options, parameter, from, to, steps);
  const std::string key = param_key(parameter);
  if (!a.csv.empty()) {
    std::string text = key + ",eta,speed_bl_per_cycle,termination\n";
    for (const auto& row : sweep.rows) {
      text += fmt::format(
          "{},{},{},{}\n", row.value, row.eta ? fmt::format("{}", *row.eta) : std::string(),
          row.speed_bl_per_cycle ? fmt::format("{}", *row.speed_bl_per_cycle) : std::string(),
          rft::to_string(row.termination));
    }
    core::write_text_file(a.csv, text);
  }
  if (a.sweep_json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& row : sweep.rows) {
      rows.push_back({{key, row.value},
                      {"eta", optional_number(row.eta)},
                      {"speed_bl_per_cycle", optional_number(row.speed_bl_per_cycle)},
                      {"termination", rft::to_string(row.termination)}});
    }
    nlohmann::json no_root = nlohmann::json::array();
    for (const auto& [lo, hi] : sweep.no_root_ranges) no_root.push_back({lo, hi});
    print_json({{"parameter", a.param},
                {"rows", rows},
                {"peak_" + key, optional_number(sweep.peak_value)},
                {"peak_speed_bl_per_cycle", optional_number(sweep.peak_speed_bl_per_cycle)},
                {"peak_at_edge", sweep.peak_at_edge},
                {"peak_message", sweep.peak_message},
                {"no_root_ranges", no_root},
                {"medium", in.medium.name},
                {"elapsed_s", sweep.elapsed_s}});
    return;
  }
  std::cout << fmt::format("{:>14} {:>10} {:>20}\n", key, "eta", "speed_bl_per_cycle");
  for (const auto& row : sweep.rows) {
    if (row.eta) {
      std::cout << fmt::format("{:14.5g} {:10.5f} {:20.5f}\n", row.value, *row.eta,
                               *row.speed_bl_per_cycle);
    } else {
      std::cout << fmt::format("{:14.5g} {:>10} {:>20}   {}\n", row.value, "-", "-",
                               rft::to_string(row.termination));
    }
  }
  for (const auto& [lo, hi] : sweep.no_root_ranges) {
    std::cout << fmt::format("no root (no forward speed balances the thrust) for {} in [{}, {}]\n",
                             key, lo, hi);
  }
  if (sweep.peak_value) {
    std::cout << fmt::format("peak speed {:.5f} body lengths/cycle at {} = {:.5f} ({})\n",
                             *sweep.peak_speed_bl_per_cycle, key, *sweep.peak_value,
                             sweep.peak_message);
  } else {
    std::cout << sweep.peak_message << "\n";
  }
}

void run_fit(const RftArguments& a) {
  rft::ForceLaw law;
  if (!(a.fit_law == "seed" || a.fit_law == "friction") || !rft::parse(a.fit_law, law)) {
    throw core::InputError("", "--law", a.fit_law, "expected seed or friction");
  }
  const rft::DragTable table = rft::read_drag_table(a.drag_table);
  const rft::ForceLawFit fit = rft::fit_force_law(table, law);
  if (!a.fit_out.empty()) core::write_text_file(a.fit_out, rft::medium_to_toml(fit.medium));
  auto estimate = [](const core::Estimate& e) {
    return nlohmann::json{{"value", number_or_null(e.value)}, {"se", number_or_null(e.se)}};
  };
  if (a.fit_json) {
    print_json({{"law", rft::to_string(law)},
                {"coefficients",
                 {{"c_s", estimate(fit.c_s)},
                  {"c_f", estimate(fit.c_f)},
                  {"c_l", estimate(fit.c_l)},
                  {"gamma", estimate(fit.gamma)}}},
                {"units", {{"c_s", "Pa"}, {"c_f", "Pa"}, {"c_l", "Pa"}, {"gamma", "1"}}},
                {"rms_residual_pa", number_or_null(fit.rms_residual_pa)},
                {"rows", fit.rows},
                {"reference_depth_m", fit.medium.reference_depth_m},
                {"termination", rft::to_string(fit.termination)},
                {"message", fit.message},
                {"medium_toml", rft::medium_to_toml(fit.medium)}});
    return;
  }
  std::cout << fmt::format("{} law fitted to {} rows of {}\n", rft::to_string(law), fit.rows,
                           table.source);
  for (auto [name, e] : {std::pair{"c_s", fit.c_s}, std::pair{"c_f", fit.c_f},
                         std::pair{"c_l", fit.c_l}, std::pair{"gamma", fit.gamma}}) {
    std::cout << fmt::format("  {:<6} = {:.6g} ± {:.3g}\n", name, e.value, e.se);
  }
  std::cout << fmt::format("  rms residual {:.4g} Pa; reference depth {} m\n", fit.rms_residual_pa,
                           fit.medium.reference_depth_m);
  std::cout << fit.message << "\n";
}

void add_model_options(CLI::App* c, RftArguments& a) {
  c->add_option("--a-over-lambda", a.a_over_lambda, "Wave amplitude over wavelength A/λ (0.2)");
  c->add_option("--xi", a.xi, "Number of waves on the body (1)");
  c->add_option("--length-mm", a.length_mm, "Body length L in mm (100)");
  c->add_option("--width-mm", a.width_mm, "Width b of the square cross-section in mm (16)");
  c->add_option("--tail-width-fraction", a.tail_width_fraction,
                "Tail width over head width for a linearly tapered body (1: uniform)");
  c->add_option("--taper-start", a.taper_start,
                "Fraction of L where the taper begins (0: the whole body tapers)");
  c->add_option("--head-drag", a.head_drag,
                "Head drag: none, plate, or a fraction of a flat plate (0.3, tapered head)");
  c->add_option("--medium", a.medium,
                "Medium: a TOML file, or a built-in name: glass_3mm_dem (default; 3 mm glass "
                "calibrated by scincus's DEM, rft_model/media/glass_3mm_dem.toml) or placeholder "
                "(assumed ratios, rft_model/media/placeholder_glass_3mm.toml)");
  c->add_option("--law", a.law, "Force-law form for a granular medium: seed or friction");
  c->add_flag("--recoil", a.recoil, "Solve surge, sway and yaw per phase (net force, torque = 0)");
  c->add_option("--elements", a.elements, "Elements along the body (32)");
  c->add_option("--gauss-points", a.gauss_points, "Gauss-Legendre nodes per element (2)");
  c->add_option("--phases", a.phases, "Samples over one cycle (64)");
  c->add_option("--positions-svl", a.positions_svl,
                "Comma-separated positions for predicted onsets, in SVL (0.3,0.5,0.7,0.9,1.1)");
  c->add_option("--svl-over-length", a.svl_over_length, "SVL over body length (0.6)");
  c->add_option("--frequency-hz", a.frequency_hz, "Undulation frequency in Hz (2; power only)");
}

}  // namespace

void add_rft_command(CLI::App& app) {
  auto a = std::make_shared<RftArguments>();
  auto* rft = app.add_subcommand(
      "rft",
      "Granular resistive force theory: wave efficiency, speed, internal torque and predicted "
      "muscle timing for a medium, body and wave");
  rft->fallthrough();
  rft->require_subcommand(0, 1);
  add_model_options(rft, *a);
  rft->add_option("--out", a->out, "Trial file (HDF5) to add /model/rft to");
  rft->add_flag("--json", a->json, "Print the result as JSON");

  auto* sweep = rft->add_subcommand("sweep", "Sweep one parameter; locate the speed's optimum");
  sweep->add_option("--param", a->param, "a-over-lambda (default), xi or head-drag");
  sweep->add_option("--from", a->from, "First value")->required();
  sweep->add_option("--to", a->to, "Last value")->required();
  sweep->add_option("--steps", a->steps, "Number of values (>= 2)")->required();
  sweep->add_option("--csv", a->csv, "Write the rows as CSV");
  sweep->add_flag("--json", a->sweep_json, "Print the rows and the peak as JSON");
  sweep->callback([a] { run_sweep(*a); });

  auto* fit = rft->add_subcommand("fit-forcelaw", "Fit a granular force law to a drag table");
  fit->add_option("drag_table", a->drag_table, "DRAG.csv: psi_deg,f_perp,f_par[,depth_m]")
      ->required();
  fit->add_option("--law", a->fit_law, "seed (default) or friction");
  fit->add_flag("--json", a->fit_json, "Print coefficients and standard errors as JSON");
  fit->add_option("--out", a->fit_out, "Write the fitted medium as TOML");
  fit->callback([a] { run_fit(*a); });

  rft->callback([a, rft] {
    if (rft->get_subcommands().empty()) run_rft(*a);
  });
}

}  // namespace scincus::apps
