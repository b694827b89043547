// scincus.emg_bursts: emg::analyze_emg on a numpy array (one channel or channels x samples) or an
// EmgRecording. The settings are emg::BurstOptions' fields, as keyword arguments with the [emg]
// TOML keys; validation is the library's.
#include <string>
#include <utility>

#include "emg/bursts.hpp"
#include "emg/readers.hpp"
#include "python/bindings.hpp"

namespace scincus::python {
namespace {

// The recording to analyse: an EmgRecording as given, or a channels x samples array (a 1-D array
// is one channel) sampled at fs_hz.
core::EmgRecording recording_from(const py::object& signal, const py::object& fs_hz,
                                  double time_offset_s, const py::object& channels) {
  core::EmgRecording recording;
  if (py::isinstance<core::EmgRecording>(signal)) {
    recording = signal.cast<const core::EmgRecording&>();
    if (!fs_hz.is_none()) recording.fs_hz = fs_hz.cast<double>();
  } else {
    if (fs_hz.is_none()) {
      throw py::type_error("emg_bursts(): fs is required when the signal is an array");
    }
    recording.samples = to_matrix(signal, "signal");
    recording.fs_hz = fs_hz.cast<double>();
    recording.time_offset_s = time_offset_s;
    for (Eigen::Index c = 0; c < recording.samples.rows(); ++c) {
      recording.channels.push_back({"ch" + std::to_string(c + 1), std::nullopt, std::nullopt});
    }
  }
  if (!channels.is_none()) {
    const auto names = channels.cast<std::vector<std::string>>();
    if (names.size() != recording.channels.size()) {
      throw core::InputError(
          "", "channels", std::to_string(names.size()) + " names",
          "one name per channel (" + std::to_string(recording.channels.size()) + ")");
    }
    for (std::size_t c = 0; c < names.size(); ++c) recording.channels[c].name = names[c];
  }
  return recording;
}

emg::EmgAnalysis emg_bursts(const py::object& signal, const py::object& fs_hz,
                            const py::object& rest, double time_offset_s,
                            const py::object& channels, const py::kwargs& kwargs) {
  // An EmgRecording that neither fs nor channels changes is read in place (no copy of its
  // samples; `signal` keeps it alive through the call); anything else is built into `built`.
  core::EmgRecording built;
  const core::EmgRecording* recording = &built;
  if (py::isinstance<core::EmgRecording>(signal) && fs_hz.is_none() && channels.is_none()) {
    recording = &signal.cast<const core::EmgRecording&>();
  } else {
    built = recording_from(signal, fs_hz, time_offset_s, channels);
  }
  auto options = options_from_kwargs<emg::BurstOptions>(kwargs, "emg_bursts");
  // rest: "auto" (the quietest window) or (start_s, end_s) on the recording's clock, as --rest.
  if (py::isinstance<py::str>(rest)) {
    const auto text = rest.cast<std::string>();
    if (text != "auto") throw core::InputError("", "rest", text, "auto or (start_s, end_s)");
  } else if (!rest.is_none()) {
    const auto window = rest.cast<std::pair<double, double>>();
    options.rest_auto = false;
    options.rest_start_s = window.first;
    options.rest_end_s = window.second;
  }
  py::gil_scoped_release release;
  // NaN samples are refused, as the command line refuses them without --fill-nan.
  emg::require_finite(*recording, "signal");
  return emg::analyze_emg(*recording, options);
}

}  // namespace

void register_emg(py::module_& m) {
  py::class_<emg::ChannelBursts>(m, "ChannelBursts",
                                 "One channel's bursts and the rest statistics they came from.")
      .def_readonly("name", &emg::ChannelBursts::name)
      .def_readonly("fs_hz", &emg::ChannelBursts::fs_hz)
      .def_readonly("rest_start_s", &emg::ChannelBursts::rest_start_s)
      .def_readonly("rest_end_s", &emg::ChannelBursts::rest_end_s)
      .def_readonly("rest_auto", &emg::ChannelBursts::rest_auto)
      .def_readonly("rest_mean", &emg::ChannelBursts::rest_mean)
      .def_readonly("rest_sd", &emg::ChannelBursts::rest_sd)
      .def_readonly("threshold", &emg::ChannelBursts::threshold)
      .def_readonly("rest_intensity", &emg::ChannelBursts::rest_intensity)
      .def_readonly("rejected_spikes", &emg::ChannelBursts::rejected_spikes)
      .def_readonly("flat", &emg::ChannelBursts::flat)
      .def_readonly("warnings", &emg::ChannelBursts::warnings)
      .def_property_readonly(
          "termination",
          [](const emg::ChannelBursts& c) { return std::string(core::to_string(c.termination)); },
          "converged (detected against a rest window) or poor_fit (a flat channel)")
      .def_readonly("message", &emg::ChannelBursts::message)
      .def_readonly("bursts", &emg::ChannelBursts::bursts)
      .def("__repr__", [](const emg::ChannelBursts& c) {
        return "ChannelBursts(name=" + py::repr(py::str(c.name)).cast<std::string>() +
               ", bursts=" + std::to_string(c.bursts.size()) + ")";
      });

  py::class_<emg::EmgAnalysis>(m, "EmgAnalysis", "The bursts of every channel.")
      .def_readonly("channels", &emg::EmgAnalysis::channels)
      .def_property_readonly("bursts", &emg::EmgAnalysis::bursts,
                             "every channel's bursts in one table (channel index set)")
      .def_property_readonly("warnings", &emg::EmgAnalysis::warnings)
      .def_readonly("filter_s", &emg::EmgAnalysis::filter_s)
      .def_readonly("detect_s", &emg::EmgAnalysis::detect_s)
      .def_readonly("metrics_s", &emg::EmgAnalysis::metrics_s)
      .def("__repr__", [](const emg::EmgAnalysis& a) {
        return "EmgAnalysis(" + std::to_string(a.channels.size()) + " channels, " +
               std::to_string(a.bursts().size()) + " bursts)";
      });

  const std::string doc =
      "emg_bursts(signal, fs=None, rest='auto', time_offset_s=0.0, channels=None, **settings)\n\n"
      "Bursts of each EMG channel (filter, condition, rest statistics, detection, metrics: the "
      "`scincus emg` step). signal: a 1-D array (one channel), a channels x samples array, or an "
      "EmgRecording. fs: sampling rate, Hz (required for an array). rest: 'auto' (the quietest "
      "window) or (start_s, end_s) on the recording's clock. time_offset_s: time of sample 0 on "
      "the trial clock. channels: channel names.\n\nSettings (the [emg] TOML keys, defaults):\n" +
      settings_doc<emg::BurstOptions>();
  m.def("emg_bursts", &emg_bursts, py::arg("signal"), py::arg("fs") = py::none(),
        py::arg("rest") = "auto", py::arg("time_offset_s") = 0.0, py::arg("channels") = py::none(),
        doc.c_str());
  m.def(
      "emg_settings", [] { return settings_dict(emg::BurstOptions{}); },
      "The emg_bursts settings and their defaults.");
}

}  // namespace scincus::python
