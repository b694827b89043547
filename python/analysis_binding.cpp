// scincus.analyze: the `scincus analyze` pipeline (analysis/) on one trial file, returning the
// phase-lag table and the summary `--json` prints. The pipeline writes its report folder
// (results.h5, index.html, figures/, tables/) under the output-folder rule of the command line
// (core::AtomicDirectory: a new or empty folder, or an earlier scincus report; a folder holding
// other files is refused and left untouched); without out_dir it goes to a new temporary folder.
//
// Settings: config is the analysis TOML (`--config`); keywords named after its tables override it,
// each a dict of that table's keys (analysis={"sweep": False}, emg={"h": 3.0}), read through the
// sections' visit() lists and checked as load_analysis_config checks the file.
#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "analysis/pipeline.hpp"
#include "python/bindings.hpp"

namespace scincus::python {
namespace {
namespace fs = std::filesystem;

// A path argument: str or os.PathLike (not any object that happens to print).
fs::path path_argument(const py::handle& value, const char* name) {
  if (!py::isinstance<py::str>(value) &&
      !py::isinstance(value, py::module_::import("os").attr("PathLike"))) {
    throw py::type_error(std::string("analyze(): ") + name + " is a path (str or os.PathLike)");
  }
  return py::module_::import("os").attr("fspath")(value).cast<std::string>();
}

// The sections of the analysis TOML that keywords may override, as (table, options) pairs.
template <class Visitor>
void for_each_section(analysis::AnalysisConfig& c, Visitor&& visit) {
  visit("analysis", c.analysis);
  visit("tracking", c.tracking);
  visit("wave_fit", c.wave_fit);
  visit("curvature", c.curvature);
  visit("emg", c.emg);
  visit("phase", c.phase);
  visit("body", c.body);
  visit("rft", c.rft);
  visit("figures", c.figures);
}

// electrodes=[{"channel": "ch1" or 1, "s_svl": 0.3, "side": "left"}, ...]: the [[electrodes]]
// map, with the TOML reader's checks (analysis::check_electrode).
std::vector<analysis::ElectrodeConfig> electrodes_from(const py::handle& value) {
  if (!py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value)) {
    throw py::type_error("electrodes: expected a list of dicts with channel, s_svl, side");
  }
  std::vector<analysis::ElectrodeConfig> out;
  int index = 0;
  for (const auto& item : value) {
    const std::string field = "electrodes[" + std::to_string(index++) + "]";
    if (!py::isinstance<py::dict>(item)) {
      throw py::type_error(field + ": expected a dict with channel, s_svl, side");
    }
    analysis::ElectrodeConfig electrode;
    for (const auto& [key, entry] : item.cast<py::dict>()) {
      const auto name = py::str(key).cast<std::string>();
      if (name == "channel") {
        if (py::isinstance<py::str>(entry)) {
          electrode.channel = entry.cast<std::string>();
        } else if (py::isinstance<py::int_>(entry) && !py::isinstance<py::bool_>(entry)) {
          electrode.channel = std::to_string(entry.cast<long long>());
        } else {
          throw py::type_error(field + ".channel: expected a channel name or 1-based index");
        }
      } else if (name == "s_svl") {
        if (!py::isinstance<py::float_>(entry) && !py::isinstance<py::int_>(entry)) {
          throw py::type_error(field + ".s_svl: expected a number");
        }
        electrode.s_svl = entry.cast<double>();
      } else if (name == "side") {
        if (!py::isinstance<py::str>(entry))
          throw py::type_error(field + ".side: expected a string");
        electrode.side = entry.cast<std::string>();
      } else {
        throw py::type_error("analyze() got an unexpected keyword argument '" + field + "." + name +
                             "' (channel, s_svl, side)");
      }
    }
    analysis::check_electrode(electrode, "", field);
    out.push_back(electrode);
  }
  return out;
}

void apply_overrides(analysis::AnalysisConfig& config, const py::kwargs& kwargs) {
  std::vector<std::string> known{"electrodes"};
  if (kwargs.contains("electrodes")) config.electrodes = electrodes_from(kwargs["electrodes"]);
  for_each_section(config, [&](const char* table, auto& options) {
    known.emplace_back(table);
    if (!kwargs.contains(table)) return;
    const py::object value = kwargs[table];
    if (!py::isinstance<py::dict>(value)) {
      throw py::type_error(
          std::string(table) + ": expected a dict of [" + table + "] settings, got " +
          py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
    }
    KwargsReader reader(value.cast<py::dict>(), std::string(table) + ".");
    options.visit(reader);
    reader.reject_unknown("analyze");
  });
  for (const auto& item : kwargs) {
    const auto key = py::str(item.first).cast<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw py::type_error("analyze() got an unexpected keyword argument '" + key + "'");
    }
  }
}

analysis::AnalysisOutcome analyze(const fs::path& trial, const py::object& config,
                                  const py::object& out_dir, const py::kwargs& kwargs) {
  analysis::AnalysisConfig settings;
  if (!config.is_none()) settings = analysis::load_analysis_config(path_argument(config, "config"));
  if (!kwargs.empty()) {
    apply_overrides(settings, kwargs);
    analysis::check_analysis_config(settings);
  }
  const bool temporary = out_dir.is_none();
  const fs::path out = temporary ? fs::path(py::module_::import("tempfile")
                                                .attr("mkdtemp")(py::arg("prefix") = "scincus-")
                                                .cast<std::string>())
                                 : path_argument(out_dir, "out_dir");
  try {
    py::gil_scoped_release release;
    return analysis::analyze_trial(trial, settings, out);
  } catch (...) {
    if (temporary) {
      std::error_code ec;
      fs::remove(out, ec);  // the folder made above, still empty after a failed run
    }
    throw;
  }
}

}  // namespace

void register_analysis(py::module_& m) {
  py::class_<analysis::AnalysisOutcome>(m, "Analysis", "One trial analyzed by the pipeline.")
      .def_property_readonly("out_dir",
                             [](const analysis::AnalysisOutcome& a) { return a.out_dir.string(); })
      .def_readonly("phase_lag", &analysis::AnalysisOutcome::table,
                    "measured and predicted lags per electrode (cycles), as /neuromech/phase_lag")
      .def_property_readonly(
          "summary",
          [](const analysis::AnalysisOutcome& a) {
            return py::module_::import("json").attr("loads")(a.summary.dump());
          },
          "what `scincus analyze --json` prints (a dict)")
      .def_readonly("skipped", &analysis::AnalysisOutcome::skipped)
      .def_readonly("warnings", &analysis::AnalysisOutcome::warnings)
      .def_property_readonly("timings",
                             [](const analysis::AnalysisOutcome& a) {
                               py::dict timings;
                               for (const auto& t : a.timings) timings[t.step.c_str()] = t.seconds;
                               return timings;
                             })
      .def_readonly("animal", &analysis::AnalysisOutcome::animal)
      .def_readonly("trial", &analysis::AnalysisOutcome::trial)
      .def_readonly("f_hz", &analysis::AnalysisOutcome::f_hz)
      .def_readonly("eta", &analysis::AnalysisOutcome::eta)
      .def_readonly("v_x_m_s", &analysis::AnalysisOutcome::v_x_m_s)
      .def_readonly("lambda_m", &analysis::AnalysisOutcome::lambda_m)
      .def("__repr__", [](const analysis::AnalysisOutcome& a) {
        return "Analysis(out_dir=" + py::repr(py::str(a.out_dir.string())).cast<std::string>() +
               ", " + std::to_string(a.table.size()) + " positions)";
      });

  const std::string doc =
      "analyze(trial, config=None, out_dir=None, **tables)\n\nThe `scincus analyze` pipeline on "
      "a trial file: tracking, wave fit, curvature, EMG bursts, measured and predicted phase "
      "lags, the report. config: an analysis TOML file, as --config (None: the defaults). "
      "out_dir: the report folder, as --out: new, empty, or an earlier scincus report; a folder "
      "holding other files is refused with ValueError and left untouched (None: a new temporary "
      "folder). tables: overrides of the TOML's tables, each a dict of its keys: analysis, "
      "tracking, wave_fit, curvature, emg, phase, body, rft, figures; electrodes=[{'channel': "
      "'ch1' or 1, 's_svl': 0.3, 'side': 'left'}, ...] in place of the TOML's [[electrodes]]: "
      "positions and sides for those channels over the trial's /emg/channels. Returns an Analysis: "
      "phase_lag (the table), summary (the "
      "--json dict), out_dir.\n\n[analysis] keys, defaults:\n" +
      settings_doc<analysis::AnalysisSettings>();
  m.def("analyze", &analyze, py::arg("trial"), py::arg("config") = py::none(),
        py::arg("out_dir") = py::none(), doc.c_str());
  m.def(
      "analysis_settings",
      [] {
        analysis::AnalysisConfig defaults;
        py::dict d;
        for_each_section(
            defaults, [&](const char* table, auto& options) { d[table] = settings_dict(options); });
        return d;
      },
      "The tables analyze() accepts as keywords, with their keys and defaults.");
}

}  // namespace scincus::python
