// scincus.rft: solve (self-propulsion), sweep, fit_forcelaw and the medium. The body, wave and
// solver settings are rft::Body, rft::WaveSpec and rft::PropulsionOptions' visit() fields (SI
// names: length_m, not the command line's --length-mm), all as keywords of one call.
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "python/bindings.hpp"
#include "rft_model/forcelaw_fit.hpp"
#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"

namespace scincus::python {
namespace {

// The model's inputs from a medium argument and keywords, validated as `scincus rft` does.
struct ModelInputs {
  rft::Medium medium;
  std::string medium_file;
  rft::Body body;
  rft::WaveSpec wave;
  rft::PropulsionOptions options;
};

// medium: None (the CLI's default, rft::named_medium("")), a Medium, or a shipped medium's name or
// the path of a medium TOML file (as `scincus rft --medium`).
ModelInputs model_inputs(const py::object& medium, const py::kwargs& kwargs, const char* function) {
  ModelInputs in;
  if (medium.is_none()) {
    in.medium = rft::named_medium("");
  } else if (py::isinstance<rft::Medium>(medium)) {
    in.medium = medium.cast<const rft::Medium&>();
  } else {
    in.medium_file = py::str(medium).cast<std::string>();
    in.medium = rft::named_medium(in.medium_file);
  }
  KwargsReader reader(kwargs);
  in.body.visit(reader);
  in.wave.visit(reader);
  in.options.visit(reader);
  reader.reject_unknown(function);
  rft::validate(in.medium, in.medium_file);
  rft::validate(in.body);
  rft::validate(in.wave);
  rft::validate(in.options);
  return in;
}

rft::Propulsion solve(const py::object& medium, bool check, const py::kwargs& kwargs) {
  const ModelInputs in = model_inputs(medium, kwargs, "solve");
  py::gil_scoped_release release;
  rft::Propulsion p = rft::solve_propulsion(in.medium, in.body, in.wave, in.options);
  if (check && p.termination != rft::Termination::converged) {
    throw core::SolveError("", "forward speed", "", p.message);  // as `scincus rft`
  }
  return p;
}

rft::Sweep sweep(double start, double stop, int steps, const std::string& parameter,
                 const py::object& medium, const py::kwargs& kwargs) {
  const ModelInputs in = model_inputs(medium, kwargs, "sweep");
  rft::SweepParameter which;
  if (!rft::parse(parameter, which)) {
    throw core::InputError("", "--param", parameter, "expected a-over-lambda, xi or head-drag");
  }
  py::gil_scoped_release release;
  return rft::run_sweep(in.medium, in.body, in.wave, in.options, which, start, stop, steps);
}

// table: the path of a DRAG.csv, or rows (psi_deg, f_perp_pa, f_par_pa[, depth_m]).
rft::ForceLawFit fit_forcelaw(const py::object& table, const std::string& law_name) {
  rft::ForceLaw law;
  if (!(law_name == "seed" || law_name == "friction") || !rft::parse(law_name, law)) {
    throw core::InputError("", "--law", law_name, "expected seed or friction");
  }
  rft::DragTable drag;
  const bool is_path = py::isinstance<py::str>(table) ||
                       py::isinstance(table, py::module_::import("pathlib").attr("PurePath"));
  if (is_path) {
    const std::filesystem::path path = py::str(table).cast<std::string>();
    py::gil_scoped_release release;
    drag = rft::read_drag_table(path);
  } else {
    const core::RowMatrix rows = to_matrix(table, "table");
    if (rows.cols() != 3 && rows.cols() != 4) {
      throw core::InputError("", "table", std::to_string(rows.cols()) + " columns",
                             "psi_deg, f_perp, f_par[, depth_m]");
    }
    drag.source = "array";
    drag.has_depth = rows.cols() == 4;
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
      drag.rows.push_back({rows(i, 0), rows(i, 1), rows(i, 2), drag.has_depth ? rows(i, 3) : 0.0});
    }
  }
  py::gil_scoped_release release;
  return rft::fit_force_law(drag, law);
}

py::object optional_float(const std::optional<double>& value) {
  return value ? py::object(py::float_(*value)) : py::object(py::none());
}

}  // namespace

void register_rft(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "rft", "Granular resistive force theory: swimming speed, torque, predicted muscle timing.");

  py::class_<rft::Medium> medium(m, "Medium", "A medium's force law and coefficients (SI).");
  medium
      .def(py::init([](const py::kwargs& kwargs) {
             return options_from_kwargs<rft::Medium>(kwargs, "Medium", rft::placeholder_medium());
           }),
           "A medium from keywords (the medium TOML keys); unset ones are the placeholder's.")
      .def_readwrite("name", &rft::Medium::name)
      .def_readwrite("source", &rft::Medium::source)
      .def_property(
          "law", [](const rft::Medium& md) { return std::string(rft::to_string(md.law)); },
          [](rft::Medium& md, const std::string& text) {
            if (!rft::parse(text, md.law))
              throw core::InputError("", "law", text, "not a known choice");
          })
      .def_readwrite("c_s", &rft::Medium::c_s)
      .def_readwrite("c_f", &rft::Medium::c_f)
      .def_readwrite("c_l", &rft::Medium::c_l)
      .def_readwrite("gamma", &rft::Medium::gamma)
      .def_readwrite("c_perp", &rft::Medium::c_perp)
      .def_readwrite("c_par", &rft::Medium::c_par)
      .def_readwrite("reference_depth_m", &rft::Medium::reference_depth_m)
      .def_readwrite("depth_m", &rft::Medium::depth_m)
      .def("to_toml", &rft::medium_to_toml)
      .def("settings", [](const rft::Medium& md) { return settings_dict(md); })
      .def("__repr__", [](const rft::Medium& md) {
        return "Medium(name=" + py::repr(py::str(md.name)).cast<std::string>() + ", law='" +
               std::string(rft::to_string(md.law)) + "')";
      });
  m.def("load_medium", &rft::load_medium, py::arg("path"), "Reads a medium TOML file.");
  m.def("placeholder_medium", &rft::placeholder_medium,
        "The shipped placeholder medium (its coefficient ratios are an assumption).");

  py::class_<rft::SideTiming>(m, "SideTiming", "Predicted activation of one side (cycles).")
      .def_readonly("onset_phase", &rft::SideTiming::onset_phase)
      .def_readonly("offset_phase", &rft::SideTiming::offset_phase)
      .def_readonly("phase_lag", &rft::SideTiming::phase_lag)
      .def_readonly("max_convex_phase", &rft::SideTiming::max_convex_phase);
  py::class_<rft::PositionPrediction>(m, "PositionPrediction")
      .def_readonly("s_svl", &rft::PositionPrediction::s_svl)
      .def_readonly("s_m", &rft::PositionPrediction::s_m)
      .def_readonly("left", &rft::PositionPrediction::left)
      .def_readonly("right", &rft::PositionPrediction::right);

  auto vector_of = [](std::vector<double> rft::Propulsion::*member) {
    return [member](py::object self) {
      return vector_view(self.cast<const rft::Propulsion&>().*member, self);
    };
  };
  py::class_<rft::Propulsion>(m, "Propulsion", "The self-propulsion solve and its outputs.")
      .def_property_readonly(
          "termination",
          [](const rft::Propulsion& p) { return std::string(rft::to_string(p.termination)); })
      .def_readonly("message", &rft::Propulsion::message)
      .def_readonly("eta", &rft::Propulsion::eta)
      .def_readonly("speed_bl_per_cycle", &rft::Propulsion::speed_bl_per_cycle)
      .def_readonly("lambda_over_length", &rft::Propulsion::lambda_over_length)
      .def_readonly("lambda_m", &rft::Propulsion::lambda_m)
      .def_readonly("v_x_m_s", &rft::Propulsion::v_x_m_s)
      .def_readonly("v_w_m_s", &rft::Propulsion::v_w_m_s)
      .def_readonly("power_w", &rft::Propulsion::power_w)
      .def_readonly("cost_of_transport", &rft::Propulsion::cost_of_transport)
      .def_readonly("mass_kg", &rft::Propulsion::mass_kg)
      .def_readonly("v_torque_over_v_curvature", &rft::Propulsion::v_torque_over_v_curvature)
      .def_readonly("torque", &rft::Propulsion::torque)
      .def_readonly("torque_head", &rft::Propulsion::torque_head)
      .def_readonly("side_mismatch", &rft::Propulsion::side_mismatch)
      .def_readonly("positions", &rft::Propulsion::positions)
      .def_property_readonly("surge_m_s", vector_of(&rft::Propulsion::surge_m_s))
      .def_property_readonly("sway_m_s", vector_of(&rft::Propulsion::sway_m_s))
      .def_property_readonly("yaw_rate_rad_s", vector_of(&rft::Propulsion::yaw_rate_rad_s))
      .def_readonly("max_force_residual", &rft::Propulsion::max_force_residual)
      .def_readonly("max_torque_residual", &rft::Propulsion::max_torque_residual)
      .def_readonly("recoil_fallback_phases", &rft::Propulsion::recoil_fallback_phases)
      .def_readonly("recoil_multistart_phases", &rft::Propulsion::recoil_multistart_phases)
      .def_readonly("iterations", &rft::Propulsion::iterations)
      .def_readonly("force_evaluations", &rft::Propulsion::force_evaluations)
      .def("__repr__", [](const rft::Propulsion& p) {
        return "Propulsion(termination='" + std::string(rft::to_string(p.termination)) +
               "', eta=" + py::repr(py::float_(p.eta)).cast<std::string>() + ")";
      });

  py::class_<rft::SweepRow>(m, "SweepRow")
      .def_readonly("value", &rft::SweepRow::value)
      .def_property_readonly(
          "termination",
          [](const rft::SweepRow& r) { return std::string(rft::to_string(r.termination)); })
      .def_readonly("eta", &rft::SweepRow::eta)
      .def_readonly("speed_bl_per_cycle", &rft::SweepRow::speed_bl_per_cycle)
      .def_readonly("message", &rft::SweepRow::message);
  py::class_<rft::Sweep>(m, "Sweep", "A sweep of the solve over one parameter.")
      .def_property_readonly(
          "parameter", [](const rft::Sweep& s) { return std::string(rft::to_string(s.parameter)); })
      .def_readonly("rows", &rft::Sweep::rows)
      .def_property_readonly("values",
                             [](py::object self) {
                               return column_view(self.cast<const rft::Sweep&>().rows,
                                                  &rft::SweepRow::value, self);
                             })
      .def_property_readonly("peak_value",
                             [](const rft::Sweep& s) { return optional_float(s.peak_value); })
      .def_property_readonly(
          "peak_speed_bl_per_cycle",
          [](const rft::Sweep& s) { return optional_float(s.peak_speed_bl_per_cycle); })
      .def_readonly("peak_at_edge", &rft::Sweep::peak_at_edge)
      .def_readonly("peak_message", &rft::Sweep::peak_message)
      .def_readonly("no_root_ranges", &rft::Sweep::no_root_ranges)
      .def_readonly("elapsed_s", &rft::Sweep::elapsed_s);

  py::class_<rft::ForceLawFit>(m, "ForceLawFit", "A force law fitted to a drag table.")
      .def_readonly("medium", &rft::ForceLawFit::medium)
      .def_readonly("c_s", &rft::ForceLawFit::c_s)
      .def_readonly("c_f", &rft::ForceLawFit::c_f)
      .def_readonly("c_l", &rft::ForceLawFit::c_l)
      .def_readonly("gamma", &rft::ForceLawFit::gamma)
      .def_readonly("rms_residual_pa", &rft::ForceLawFit::rms_residual_pa)
      .def_property_readonly(
          "termination",
          [](const rft::ForceLawFit& f) { return std::string(rft::to_string(f.termination)); })
      .def_readonly("rows", &rft::ForceLawFit::rows)
      .def_readonly("iterations", &rft::ForceLawFit::iterations)
      .def_readonly("message", &rft::ForceLawFit::message);

  rft::Body body;
  rft::WaveSpec wave;
  rft::PropulsionOptions options;
  const std::string settings = "Body ([body] TOML keys, defaults):\n" + settings_doc(body) +
                               "Wave:\n" + settings_doc(wave) + "Solver ([rft] TOML keys):\n" +
                               settings_doc(options);
  const std::string solve_doc =
      "solve(medium=None, check=True, **settings)\n\nSelf-propelled swimming by RFT: the forward "
      "speed at which the medium's forces balance, the internal torque and the predicted muscle "
      "timing (`scincus rft`). medium: None (the placeholder), a Medium or a medium TOML path. "
      "check: raise ValueError when no forward speed was found.\n\n" +
      settings;
  m.def("solve", &solve, py::arg("medium") = py::none(), py::arg("check") = true,
        solve_doc.c_str());
  const std::string sweep_doc =
      "sweep(start, stop, steps, parameter='a-over-lambda', medium=None, **settings)\n\nThe "
      "solve over steps values of one parameter (a-over-lambda, xi or head-drag) from start to "
      "stop inclusive, with the speed's peak (`scincus rft sweep`).\n\n" +
      settings;
  m.def("sweep", &sweep, py::arg("start"), py::arg("stop"), py::arg("steps"),
        py::arg("parameter") = "a-over-lambda", py::arg("medium") = py::none(), sweep_doc.c_str());
  m.def("fit_forcelaw", &fit_forcelaw, py::arg("table"), py::arg("law") = "seed",
        "A granular force law (seed or friction) fitted to a drag table: the path of a DRAG.csv "
        "or rows (psi_deg, f_perp_pa, f_par_pa[, depth_m]) (`scincus rft fit-forcelaw`).");
}

}  // namespace scincus::python
