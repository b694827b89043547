// scincus.read_trial / write_trial and the trial file's types (core/trial_file.hpp): each group a
// plain object whose arrays are numpy views of the C++ data (no copy on reading them), with the
// units in the names (SI) or, where a group carries them, in a `units` attribute.
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>

#include "core/trial_file.hpp"
#include "python/bindings.hpp"

namespace scincus::python {
namespace {

namespace tp = core::trial_paths;

// A trial file as objects: a group the file lacks is None.
struct Trial {
  py::object meta = py::none(), xray = py::none(), tracks = py::none(), wave = py::none();
  py::object curvature = py::none(), emg = py::none(), bursts = py::none();
  py::object phase_lag = py::none();
};

// The groups a file holds, read through their typed readers, as check_trial_schema lists them.
struct TrialData {
  std::optional<core::TrialMeta> meta;
  std::optional<core::XrayInfo> xray;
  std::optional<core::MarkerTracks> tracks;
  std::optional<core::WaveParameters> wave;
  std::optional<core::Field> curvature;
  std::optional<core::EmgRecording> emg;
  std::optional<core::BurstTable> bursts;
  std::optional<core::PhaseLagTable> phase_lag;
};

TrialData read_data(const std::filesystem::path& path) {
  const core::Hdf5File file = core::open_trial(path);
  TrialData data;
  if (file.exists(tp::kMeta)) data.meta = core::read_meta(file);
  if (file.exists(tp::kXray)) data.xray = core::read_xray(file);
  if (file.exists(tp::kMarkers)) data.tracks = core::read_tracks(file);
  if (file.exists(tp::kKinematics) && file.has_attribute(tp::kKinematics, "f_hz")) {
    data.wave = core::read_wave(file);
  }
  if (file.exists(tp::kCurvature)) {
    data.curvature = core::read_field(file, tp::kKinematics, "curvature");
  }
  if (file.exists(tp::kEmgRaw)) data.emg = core::read_emg(file);
  if (file.exists(tp::kBursts)) data.bursts = core::read_bursts(file);
  if (file.exists("/comparison/phase_lag")) data.phase_lag = core::read_phase_lags(file);
  return data;
}

template <class T>
py::object object_or_none(std::optional<T>& value) {
  return value ? py::cast(std::move(*value)) : py::object(py::none());
}

Trial read_trial(const std::filesystem::path& path) {
  TrialData data;
  {
    py::gil_scoped_release release;
    data = read_data(path);
  }
  Trial trial;
  trial.meta = object_or_none(data.meta);
  trial.xray = object_or_none(data.xray);
  trial.tracks = object_or_none(data.tracks);
  trial.wave = object_or_none(data.wave);
  trial.curvature = object_or_none(data.curvature);
  trial.emg = object_or_none(data.emg);
  trial.bursts = object_or_none(data.bursts);
  trial.phase_lag = object_or_none(data.phase_lag);
  return trial;
}

template <class T>
const T* value_of(const py::object& object) {
  return object.is_none() ? nullptr : &object.cast<const T&>();
}

// Writes every group the trial holds, atomically (nothing reaches `path` unless all succeed).
// keep_existing: groups already in the file and absent from `trial` are kept.
void write_trial(const std::filesystem::path& path, const Trial& trial, bool keep_existing) {
  // The C++ values are referenced with the GIL held and stay alive through `trial` while the
  // file is written without it.
  const auto* meta = value_of<core::TrialMeta>(trial.meta);
  const auto* xray = value_of<core::XrayInfo>(trial.xray);
  const auto* tracks = value_of<core::MarkerTracks>(trial.tracks);
  const auto* wave = value_of<core::WaveParameters>(trial.wave);
  const auto* curvature = value_of<core::Field>(trial.curvature);
  const auto* emg = value_of<core::EmgRecording>(trial.emg);
  const auto* bursts = value_of<core::BurstTable>(trial.bursts);
  const auto* phase_lag = value_of<core::PhaseLagTable>(trial.phase_lag);
  py::gil_scoped_release release;
  core::TrialOutput output(path, keep_existing);
  auto& file = output.file();
  if (meta) core::write_meta(file, *meta);
  if (xray) core::write_xray(file, *xray);
  if (tracks) core::write_tracks(file, *tracks);
  if (wave) core::write_wave(file, *wave);
  if (curvature) core::write_field(file, tp::kKinematics, *curvature);
  if (emg) core::write_emg(file, *emg);
  if (bursts) core::write_bursts(file, *bursts);
  if (phase_lag) core::write_phase_lags(file, *phase_lag);
  output.commit();
}

// repr of a plain object: its type and the listed attributes.
template <class T>
std::string describe(const T& object, const char* type, const std::vector<const char*>& names) {
  const py::object self = py::cast(object, py::return_value_policy::reference);
  std::string text = std::string(type) + "(";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) text += ", ";
    const py::object value = self.attr(names[i]);
    text += std::string(names[i]) + "=";
    if (py::isinstance<py::array>(value)) {
      text += "array" + py::str(value.attr("shape")).cast<std::string>();
    } else {
      text += py::repr(value).cast<std::string>();
    }
  }
  return text + ")";
}

// A settable matrix property: numpy view on get, copy on set (shape checked by the writers).
template <class Class, class Matrix>
void matrix_property(py::class_<Class>& c, const char* name, Matrix Class::*member,
                     const char* doc) {
  c.def_property(
      name, [member](py::object self) { return matrix_view(self.cast<Class&>().*member, self); },
      [member, name](Class& object, const py::object& values) {
        if constexpr (std::is_same_v<typename Matrix::Scalar, float>) {
          object.*member = to_matrix_f(values, name);
        } else {
          object.*member = to_matrix(values, name);
        }
      },
      doc);
}

template <class Class>
void vector_property(py::class_<Class>& c, const char* name, std::vector<double> Class::*member,
                     const char* doc) {
  c.def_property(
      name, [member](py::object self) { return vector_view(self.cast<Class&>().*member, self); },
      [member, name](Class& object, const py::object& values) {
        object.*member = to_vector(values, name);
      },
      doc);
}

}  // namespace

py::object side_object(const std::optional<core::Side>& side) {
  return side ? py::object(py::str(std::string(core::to_string(*side)))) : py::object(py::none());
}

std::optional<core::Side> side_from(const py::handle& value, const char* name) {
  if (value.is_none()) return std::nullopt;
  if (!py::isinstance<py::str>(value))
    throw py::type_error(std::string(name) + ": expected a string");
  const auto text = value.cast<std::string>();
  const auto side = core::parse_side(text);
  if (!side) throw core::InputError("", name, text, "left or right");
  return side;
}

// Python attributes for every field a record lists (core/record_fields.hpp).
template <class Record>
void def_fields(py::class_<Record>& c) {
  Record::visit_fields([&](const core::FieldInfo& f, auto member) {
    c.def_readwrite(f.python_name(), member, f.doc);
  });
}

// One read-only column per field of a table's rows: a numpy view for numbers and flags, a copy
// with NaN or None where a value is optional, a list of "left"/"right" for sides.
template <class Row>
void def_columns(py::class_<std::vector<Row>>& c) {
  Row::visit_fields([&](const core::FieldInfo& f, auto member) {
    using M = std::decay_t<decltype(std::declval<Row>().*member)>;
    c.def_property_readonly(
        f.python_name(),
        [member](py::object self) {
          const auto& rows = self.cast<const std::vector<Row>&>();
          py::object column;
          if constexpr (std::is_arithmetic_v<M>) {
            column = column_view(rows, member, self);
          } else if constexpr (std::is_same_v<M, std::optional<double>>) {
            py::array_t<double> values(py::ssize_t(rows.size()));
            auto v = values.mutable_unchecked<1>();
            for (std::size_t i = 0; i < rows.size(); ++i)
              v(py::ssize_t(i)) = (rows[i].*member).value_or(std::nan(""));
            column = values;
          } else {
            py::list values;
            for (const auto& row : rows) {
              if constexpr (std::is_same_v<M, core::Side>) {
                values.append(side_object(row.*member));
              } else {
                values.append(py::cast(row.*member));
              }
            }
            column = values;
          }
          return column;
        },
        f.doc);
  });
}

void register_trial(py::module_& m) {
  py::class_<core::TrialMeta> meta(m, "TrialMeta", "/meta: the animal and the trial.");
  def_fields(meta);
  meta.def(py::init<>()).def("__repr__", [](const core::TrialMeta& o) {
    return describe(o, "TrialMeta", {"animal", "trial", "svl_m", "body_length_m", "medium"});
  });

  py::class_<core::XrayInfo> xray(m, "XrayInfo", "/xray: the x-ray recording.");
  def_fields(xray);
  xray.def(py::init<>()).def("__repr__", [](const core::XrayInfo& o) {
    return describe(o, "XrayInfo", {"source_path", "fps", "px_per_m", "frame_count"});
  });

  py::class_<core::MarkerTracks> tracks(
      m, "MarkerTracks",
      "/tracking/markers: lab-frame positions (m; x forward, y to the animal's left), frames x "
      "markers, marker 0 the most snout-ward, NaN where missing.");
  tracks.def(py::init<>())
      .def(py::init([](const py::object& x_m, const py::object& y_m, double fps,
                       const py::object& quality, double time_offset_s, std::string method) {
             core::MarkerTracks t;
             t.x_m = to_matrix(x_m, "x_m");
             t.y_m = to_matrix(y_m, "y_m");
             t.quality = quality.is_none()
                             ? core::RowMatrixF(core::RowMatrixF::Ones(t.x_m.rows(), t.x_m.cols()))
                             : to_matrix_f(quality, "quality");
             t.fps = fps;
             t.time_offset_s = time_offset_s;
             t.method = std::move(method);
             return t;
           }),
           py::arg("x_m"), py::arg("y_m"), py::arg("fps"), py::arg("quality") = py::none(),
           py::arg("time_offset_s") = 0.0, py::arg("method") = "python",
           "Tracks from frames x markers arrays (quality defaults to 1 everywhere).")
      .def_readwrite("fps", &core::MarkerTracks::fps)
      .def_readwrite("time_offset_s", &core::MarkerTracks::time_offset_s)
      .def_readwrite("method", &core::MarkerTracks::method)
      .def_property_readonly("frames", &core::MarkerTracks::frames)
      .def_property_readonly("markers", &core::MarkerTracks::markers)
      .def("__repr__", [](const core::MarkerTracks& o) {
        return describe(o, "MarkerTracks", {"frames", "markers", "fps", "time_offset_s", "method"});
      });
  matrix_property(tracks, "x_m", &core::MarkerTracks::x_m, "frames x markers, m");
  matrix_property(tracks, "y_m", &core::MarkerTracks::y_m, "frames x markers, m");
  matrix_property(tracks, "quality", &core::MarkerTracks::quality,
                  "frames x markers, detection score in [0, 1]");

  py::class_<core::Estimate>(m, "Estimate", "A value and its standard error (NaN: not estimated).")
      .def(py::init<>())
      .def(py::init([](double value, double se) {
             return core::Estimate{value, se};
           }),
           py::arg("value"), py::arg("se") = std::nan(""))
      .def_readwrite("value", &core::Estimate::value)
      .def_readwrite("se", &core::Estimate::se)
      .def("__repr__", [](const core::Estimate& e) {
        return "Estimate(value=" + py::repr(py::float_(e.value)).cast<std::string>() +
               ", se=" + py::repr(py::float_(e.se)).cast<std::string>() + ")";
      });

  py::class_<core::WaveParameters> wave(
      m, "WaveParameters",
      "/kinematics: the travelling wave y = A sin(2 pi/lambda (x + v_w t)), SI, with standard "
      "errors.");
  def_fields(wave);
  wave.def(py::init<>()).def("__repr__", [](const core::WaveParameters& o) {
    return describe(o, "WaveParameters",
                    {"amplitude_m", "lambda_m", "f_hz", "v_x_m_s", "eta", "r2"});
  });

  py::class_<core::Field> field(
      m, "Field", "A field over time (rows) and body position (columns), e.g. curvature.");
  field.def(py::init<>())
      .def_readwrite("name", &core::Field::name)
      .def_readwrite("units", &core::Field::units)
      .def_readwrite("sign_convention", &core::Field::sign_convention)
      .def("__repr__", [](const core::Field& o) {
        return describe(o, "Field", {"name", "units", "times_s", "positions_s_m", "values"});
      });
  vector_property(field, "times_s", &core::Field::times_s, "time of each row, s");
  vector_property(field, "positions_s_m", &core::Field::positions_s_m,
                  "arc length of each column from the snout, m");
  matrix_property(field, "values", &core::Field::values, "times x positions, in `units`");

  py::class_<core::EmgChannel>(m, "EmgChannel", "An electrode: name, side, position (SVL).")
      .def(py::init([](std::string name, const py::object& side, std::optional<double> s_svl) {
             return core::EmgChannel{std::move(name), side_from(side, "side"), s_svl};
           }),
           py::arg("name"), py::arg("side") = py::none(), py::arg("s_svl") = py::none())
      .def_readwrite("name", &core::EmgChannel::name)
      .def_property(
          "side", [](const core::EmgChannel& c) { return side_object(c.side); },
          [](core::EmgChannel& c, const py::object& side) { c.side = side_from(side, "side"); })
      .def_readwrite("s_svl", &core::EmgChannel::s_svl)
      .def("__repr__", [](const core::EmgChannel& o) {
        return describe(o, "EmgChannel", {"name", "side", "s_svl"});
      });

  py::class_<core::EmgRecording> emg(m, "EmgRecording",
                                     "/emg/raw: channels x samples, in `units`, at fs_hz.");
  emg.def(py::init<>())
      .def(py::init([](const py::object& samples, double fs_hz,
                       std::vector<core::EmgChannel> channels, std::string units,
                       double time_offset_s) {
             core::EmgRecording r;
             r.samples = to_matrix(samples, "samples");
             r.fs_hz = fs_hz;
             r.channels = std::move(channels);
             for (auto i = r.channels.size(); i < std::size_t(r.samples.rows()); ++i) {
               r.channels.push_back({"ch" + std::to_string(i + 1), std::nullopt, std::nullopt});
             }
             r.units = std::move(units);
             r.time_offset_s = time_offset_s;
             return r;
           }),
           py::arg("samples"), py::arg("fs_hz"),
           py::arg("channels") = std::vector<core::EmgChannel>{}, py::arg("units") = "V",
           py::arg("time_offset_s") = 0.0,
           "A recording from a channels x samples array (channels unnamed are ch1, ch2, ...).")
      .def_readwrite("channels", &core::EmgRecording::channels)
      .def_readwrite("units", &core::EmgRecording::units)
      .def_readwrite("fs_hz", &core::EmgRecording::fs_hz)
      .def_readwrite("time_offset_s", &core::EmgRecording::time_offset_s)
      .def("__repr__", [](const core::EmgRecording& o) {
        return describe(o, "EmgRecording", {"samples", "fs_hz", "units", "time_offset_s"});
      });
  matrix_property(emg, "samples", &core::EmgRecording::samples, "channels x samples");

  py::class_<core::Burst> burst(m, "Burst", "One muscle burst (times on the trial clock, s).");
  def_fields(burst);
  burst.def(py::init<>()).def("__repr__", [](const core::Burst& o) {
    return describe(o, "Burst", {"channel", "onset_s", "offset_s", "intensity", "open"});
  });

  py::class_<core::BurstTable> bursts(
      m, "BurstTable",
      "Bursts as a table: each column a numpy view (no copy) over the rows; len() and [i] give "
      "the rows.");
  bursts.def(py::init<>())
      .def(py::init([](const std::vector<core::Burst>& rows) { return core::BurstTable(rows); }))
      .def("__len__", [](const core::BurstTable& t) { return t.size(); })
      .def("__getitem__",
           [](const core::BurstTable& t, py::ssize_t i) {
             if (i < 0) i += py::ssize_t(t.size());
             if (i < 0 || i >= py::ssize_t(t.size())) throw py::index_error("burst index");
             return t[std::size_t(i)];
           })
      .def("__repr__", [](const core::BurstTable& t) {
        return "BurstTable(" + std::to_string(t.size()) + " bursts)";
      });
  def_columns(bursts);

  py::class_<core::PhaseLagTable> lags(
      m, "PhaseLagTable",
      "/comparison/phase_lag: per electrode position, the measured lag (cycles, mean and SD) and "
      "the predicted ones (NaN where absent).");
  lags.def(py::init<>())
      .def("__len__", [](const core::PhaseLagTable& t) { return t.size(); })
      .def("__repr__", [](const core::PhaseLagTable& t) {
        return "PhaseLagTable(" + std::to_string(t.size()) + " positions)";
      });
  def_columns(lags);

  py::class_<Trial>(m, "Trial", "A trial file's groups as objects; a group the file lacks is None.")
      .def(py::init<>())
      .def_readwrite("meta", &Trial::meta)
      .def_readwrite("xray", &Trial::xray)
      .def_readwrite("tracks", &Trial::tracks)
      .def_readwrite("wave", &Trial::wave)
      .def_readwrite("curvature", &Trial::curvature)
      .def_readwrite("emg", &Trial::emg)
      .def_readwrite("bursts", &Trial::bursts)
      .def_readwrite("phase_lag", &Trial::phase_lag)
      .def("__repr__", [](const Trial& t) {
        std::string text = "Trial(";
        const std::pair<const char*, const py::object*> groups[] = {
            {"meta", &t.meta},     {"xray", &t.xray},           {"tracks", &t.tracks},
            {"wave", &t.wave},     {"curvature", &t.curvature}, {"emg", &t.emg},
            {"bursts", &t.bursts}, {"phase_lag", &t.phase_lag}};
        bool first = true;
        for (const auto& [name, object] : groups) {
          if (object->is_none()) continue;
          text += std::string(first ? "" : ", ") + name;
          first = false;
        }
        return text + ")";
      });

  m.def("read_trial", &read_trial, py::arg("path"),
        "Reads a trial file (HDF5): /meta, /xray, /tracking/markers, /kinematics (wave and "
        "curvature), /emg/raw, /emg/bursts, /comparison/phase_lag, each None when absent. "
        "FileNotFoundError for a missing file, ValueError for a dataset of the wrong type or "
        "shape.");
  m.def(
      "read_bursts",
      [](const std::filesystem::path& path, const std::string& group) {
        py::gil_scoped_release release;
        return core::read_bursts(core::open_trial(path), group);
      },
      py::arg("path"), py::arg("group") = std::string(tp::kBursts),
      "A burst table from a trial file (e.g. group='/truth/emg_bursts').");
  m.def(
      "read_phase_lags",
      [](const std::filesystem::path& path, const std::string& group) {
        py::gil_scoped_release release;
        return core::read_phase_lags(core::open_trial(path), group);
      },
      py::arg("path"), py::arg("group") = "/comparison/phase_lag",
      "A phase-lag table from a trial file (e.g. group='/truth/phase_lag').");
  m.def("write_trial", &write_trial, py::arg("path"), py::arg("trial"),
        py::arg("keep_existing") = true,
        "Writes the trial's groups (those not None) to an HDF5 trial file, atomically; with "
        "keep_existing the file's other groups are kept.");
}

}  // namespace scincus::python
