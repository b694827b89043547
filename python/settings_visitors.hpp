#pragma once
// Visitors over an options struct's visit() list for the Python side: its fields as a dict, and
// its fields as docstring lines. Included by bindings.hpp.
#include <sstream>
#include <string>
#include <type_traits>

#include <pybind11/pybind11.h>

namespace scincus::python {

namespace detail {

class DictWriter {
 public:
  template <class T, class Range>
  void operator()(const char* name, const T& field, const char* doc, const Range& /*range*/) {
    (*this)(name, field, doc);
  }
  template <class T>
  void operator()(const char* name, const T& field, const char* /*doc*/) {
    if constexpr (std::is_enum_v<T>) {
      dict_[name] = std::string(to_string(field));
    } else {
      dict_[name] = field;
    }
  }
  pybind11::dict& dict() { return dict_; }

 private:
  pybind11::dict dict_;
};

class DocWriter {
 public:
  template <class T, class Range>
  void operator()(const char* name, const T& field, const char* doc, const Range& /*range*/) {
    (*this)(name, field, doc);
  }
  template <class T>
  void operator()(const char* name, const T& field, const char* doc) {
    text_ << "    " << name << " = ";
    if constexpr (std::is_enum_v<T>) {
      text_ << '"' << to_string(field) << '"';
    } else if constexpr (std::is_same_v<T, bool>) {
      text_ << (field ? "True" : "False");
    } else if constexpr (std::is_same_v<T, std::string>) {
      text_ << '"' << field << '"';
    } else if constexpr (std::is_arithmetic_v<T>) {
      text_ << pybind11::str(pybind11::cast(field)).cast<std::string>();
    } else {
      text_ << pybind11::str(pybind11::cast(field)).cast<std::string>();
    }
    text_ << ": " << doc << "\n";
  }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
};

}  // namespace detail

template <class Options>
pybind11::dict settings_dict(Options options) {
  detail::DictWriter writer;
  options.visit(writer);
  return writer.dict();
}

template <class Options>
std::string settings_doc(Options options) {
  detail::DocWriter writer;
  options.visit(writer);
  return writer.text();
}

}  // namespace scincus::python
