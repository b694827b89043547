// The `scincus` Python module: the engines of the executable, called on numpy arrays.
//
// Errors: core::InputError (and SolveError) become ValueError with the message the command line
// prints after "scincus: error: ", except a missing input file, which is FileNotFoundError with
// that same message. A keyword that no setting claims, or a value of the wrong type, is TypeError.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/hdf5_file.hpp"
#include "core/progress.hpp"
#include "core/version.hpp"
#include "python/bindings.hpp"

namespace scincus::python {
namespace {

// The library's ways of saying that an input path does not exist (core/hdf5_file.cpp,
// core/atomic_output.cpp, tracking/video_input.cpp; rft_model/force_law.cpp for a medium file).
bool names_missing_file(const core::InputError& error) {
  return error.expected() == "file not found" || error.value() == "not found" ||
         error.expected() == "no such medium file";
}

}  // namespace

core::RowMatrix to_matrix(const py::handle& values, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> array;
  try {
    array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!array) throw py::type_error(std::string(name) + ": expected an array of numbers");
  if (array.ndim() == 1) {
    return Eigen::Map<const core::RowMatrix>(array.data(), 1, Eigen::Index(array.shape(0)));
  }
  if (array.ndim() != 2) {
    throw core::InputError("", name, std::to_string(array.ndim()) + " dimensions",
                           "a 1-D or 2-D array");
  }
  return Eigen::Map<const core::RowMatrix>(array.data(), Eigen::Index(array.shape(0)),
                                           Eigen::Index(array.shape(1)));
}

core::RowMatrixF to_matrix_f(const py::handle& values, const char* name) {
  return to_matrix(values, name).cast<float>();
}

std::vector<double> to_vector(const py::handle& values, const char* name) {
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!array || array.ndim() != 1) {
    throw py::type_error(std::string(name) + ": expected a 1-D sequence of numbers");
  }
  return {array.data(), array.data() + array.shape(0)};
}

void KwargsReader::reject_unknown(const char* function) const {
  for (const auto& item : kwargs_) {
    const auto key = py::str(item.first).cast<std::string>();
    if (!known_.count(key)) {
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" +
                           prefix_ + key + "'");
    }
  }
}

void KwargsReader::check_range(const std::string& name, double value, core::Range range) {
  if (value >= range.min && value <= range.max) return;
  throw core::InputError("", name, core::format_value(value),
                         fmt::format("from {} to {}", range.min, range.max));
}

void KwargsReader::wrong(const char* name, const py::handle& value, const char* want) {
  throw py::type_error(std::string(name) + ": expected " + want + ", got " +
                       py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
}

void KwargsReader::read(const py::handle& value, const char* name, bool& field) {
  // numpy booleans count; integers do not (as in TOML, where 1 is not true).
  if (!py::isinstance<py::bool_>(value) &&
      !py::isinstance(value, py::module_::import("numpy").attr("bool_"))) {
    wrong(name, value, "True or False");
  }
  field = value.cast<bool>();
}

void KwargsReader::read(const py::handle& value, const char* name, int& field) {
  if (py::isinstance<py::bool_>(value) || !py::hasattr(value, "__index__")) {
    wrong(name, value, "an integer");
  }
  field = value.cast<int>();
}

void KwargsReader::read(const py::handle& value, const char* name, double& field) {
  if (py::isinstance<py::bool_>(value) || !py::hasattr(value, "__float__") ||
      py::isinstance<py::str>(value)) {
    wrong(name, value, "a number");
  }
  field = value.cast<double>();
}

void KwargsReader::read(const py::handle& value, const char* name, std::string& field) {
  if (!py::isinstance<py::str>(value)) wrong(name, value, "a string");
  field = value.cast<std::string>();
}

void KwargsReader::read(const py::handle& value, const char* name, std::vector<double>& field) {
  if (py::isinstance<py::str>(value)) wrong(name, value, "a sequence of numbers");
  field = to_vector(value, name);
}

}  // namespace scincus::python

PYBIND11_MODULE(scincus, m) {
  namespace py = pybind11;
  using namespace scincus;
  m.doc() =
      "scincus: the engines of the scincus executable (tracking, EMG bursts, granular RFT, DEM) "
      "called on numpy arrays. Units are SI unless a name says otherwise.";
  m.attr("__version__") = core::kVersion;

  // A progress bar on stderr would interleave with a notebook's output: off unless asked for.
  core::Progress::set_enabled_override(0);
  m.def(
      "set_progress", [](bool on) { core::Progress::set_enabled_override(on ? -1 : 0); },
      py::arg("on"), "Progress bars on stderr for long runs (off by default).");
  // Provenance of every group written from Python: the interpreter's command line.
  {
    std::vector<std::string> argv{"python"};
    const py::object sys_argv = py::module_::import("sys").attr("argv");
    for (const auto& item : sys_argv) argv.push_back(py::str(item).cast<std::string>());
    std::vector<const char*> pointers;
    for (const auto& a : argv) pointers.push_back(a.c_str());
    core::set_command_line(int(pointers.size()), pointers.data());
  }

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::InputError& error) {
      if (python::names_missing_file(error)) {
        PyErr_SetString(PyExc_FileNotFoundError, error.what());
      } else {
        PyErr_SetString(PyExc_ValueError, error.what());
      }
    }
  });

  python::register_trial(m);
  python::register_emg(m);
  python::register_tracking(m);
  python::register_rft(m);
  python::register_dem(m);
#ifdef SCINCUS_PYTHON_ANALYSIS
  python::register_analysis(m);
#endif
}
