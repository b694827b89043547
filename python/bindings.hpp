#pragma once
// Shared pieces of the `scincus` Python module: numpy views of the library's arrays, keyword
// arguments read into an options struct through its visit() field list, and the declarations of
// each binding file's register function. The bindings convert and call; the work is the
// libraries'.
#include <cmath>
#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/burst.hpp"
#include "core/error.hpp"
#include "core/matrix.hpp"
#include "core/phase_lag.hpp"
#include "core/settings.hpp"

// Tables are bound as classes with numpy columns, not converted to lists.
PYBIND11_MAKE_OPAQUE(scincus::core::BurstTable)
PYBIND11_MAKE_OPAQUE(scincus::core::PhaseLagTable)

namespace scincus::python {

namespace py = pybind11;

// Numpy view of a row-major matrix that lives inside `owner` (a bound C++ object): no copy, and
// the array keeps the owner alive.
template <class Scalar>
py::array_t<Scalar> matrix_view(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& m,
    py::handle owner) {
  const auto rows = py::ssize_t(m.rows()), cols = py::ssize_t(m.cols());
  return py::array_t<Scalar>({rows, cols},
                             {py::ssize_t(sizeof(Scalar)) * cols, py::ssize_t(sizeof(Scalar))},
                             m.data(), owner);
}

// Numpy view of a vector inside `owner`.
template <class T>
py::array_t<T> vector_view(const std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({py::ssize_t(v.size())}, {py::ssize_t(sizeof(T))}, v.data(), owner);
}

// Numpy view of one member of every element of a vector of structs (a column of a table): a
// strided view, no copy.
template <class Row, class T>
py::array_t<T> column_view(const std::vector<Row>& rows, T Row::*member, py::handle owner) {
  static_assert(std::is_arithmetic_v<T>);
  static const Row probe{};
  const auto offset =
      reinterpret_cast<const char*>(&(probe.*member)) - reinterpret_cast<const char*>(&probe);
  const char* base = rows.empty() ? reinterpret_cast<const char*>(&probe)
                                  : reinterpret_cast<const char*>(rows.data());
  return py::array_t<T>({py::ssize_t(rows.size())}, {py::ssize_t(sizeof(Row))},
                        reinterpret_cast<const T*>(base + offset), owner);
}

// A copy of an array-like into a row-major matrix (inputs: the library takes its own types).
core::RowMatrix to_matrix(const py::handle& values, const char* name);
core::RowMatrixF to_matrix_f(const py::handle& values, const char* name);
std::vector<double> to_vector(const py::handle& values, const char* name);

// Reads keyword arguments into an options struct through its visit() list: the same names as the
// TOML keys, the struct's own defaults for anything not given. A keyword no field claims, or a
// value of the wrong type, is a TypeError; values are then checked by the library's validation
// (ValueError with its message).
//
// prefix names the TOML table in messages ("analysis." for analyze(analysis={...})).
class KwargsReader {
 public:
  explicit KwargsReader(const py::dict& kwargs, std::string prefix = "")
      : kwargs_(kwargs), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const char* name, T& field, const char* /*doc*/) {
    known_.insert(name);
    if (!kwargs_.contains(name)) return;
    read(kwargs_[name], (prefix_ + name).c_str(), field);
  }
  // A field with a range: checked as the TOML reader checks it, with its message.
  template <class T>
  void operator()(const char* name, T& field, const char* doc, core::Range range) {
    (*this)(name, field, doc);
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (kwargs_.contains(name)) check_range(prefix_ + name, double(field), range);
    }
  }
  // Call after every visit(): rejects keywords that no field claimed.
  void reject_unknown(const char* function) const;

 private:
  static void check_range(const std::string& name, double value, core::Range range);
  [[noreturn]] static void wrong(const char* name, const py::handle& value, const char* want);
  static void read(const py::handle& value, const char* name, bool& field);
  static void read(const py::handle& value, const char* name, int& field);
  static void read(const py::handle& value, const char* name, double& field);
  static void read(const py::handle& value, const char* name, std::string& field);
  static void read(const py::handle& value, const char* name, std::vector<double>& field);
  template <class E>
  requires std::is_enum_v<E>
  static void read(const py::handle& value, const char* name, E& field) {
    if (!py::isinstance<py::str>(value)) wrong(name, value, "a string");
    const auto text = value.cast<std::string>();
    // The TOML reader's message for an unknown choice.
    if (!parse(text, field)) throw core::InputError("", name, text, "not a known choice");
  }

  py::dict kwargs_;
  std::string prefix_;
  std::set<std::string> known_;
};

// Options from keyword arguments: KwargsReader over options.visit(), unknown keywords rejected.
template <class Options>
Options options_from_kwargs(const py::dict& kwargs, const char* function, Options options = {}) {
  KwargsReader reader(kwargs);
  options.visit(reader);
  reader.reject_unknown(function);
  return options;
}

// The fields of an options struct as a dict (name -> value), the --json echo's content.
template <class Options>
py::dict settings_dict(Options options);

// "name=default: doc" lines for a docstring, from visit().
template <class Options>
std::string settings_doc(Options options = {});

// "left" / "right", or None.
py::object side_object(const std::optional<core::Side>& side);
std::optional<core::Side> side_from(const py::handle& value, const char* name);

void register_trial(py::module_& m);
void register_emg(py::module_& m);
void register_tracking(py::module_& m);
void register_rft(py::module_& m);
void register_dem(py::module_& m);
void register_analysis(py::module_& m);

}  // namespace scincus::python

#include "python/settings_visitors.hpp"
