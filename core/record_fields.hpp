#pragma once
// Result records list their fields once. Each record struct (TrialMeta, XrayInfo, WaveParameters,
// Burst, PhaseLagRow) has
//
//   template <class Visitor> static void visit_fields(Visitor&& v) {
//     v(FieldInfo{.key = "onset_s", .unit = "s", .doc = "burst start"}, &Burst::onset_s);
//     ...
//   }
//
// and the trial file's reader and writer (core/trial_file.cpp), the Python attributes and table
// columns (python/), and the kinematics tables, --json keys and terminal lines go through it, so
// that a field added in one place reaches every format. The settings structs have the same idea
// with a per-object visit() (core/settings.hpp).
//
// Member types a visitor must handle: std::string, double, int, bool, Estimate, Side,
// std::optional<int> and std::optional<double>.

namespace scincus::core {

// How a quantity is shown to people: the --json key and the plain and typeset labels, in the
// unit a reader expects (millimetres rather than metres), with `scale` converting from SI.
struct ShownAs {
  const char* json_key = nullptr;  // nullptr: not in --json
  const char* label = nullptr;     // ASCII: CSV rows and the terminal
  const char* symbol = nullptr;    // the HTML report
  const char* unit = "";
  double scale = 1.0;
};

struct FieldInfo {
  const char* key;        // HDF5 attribute or table member
  const char* unit = "";  // SI; "1" for a ratio, "" for text and counts
  const char* doc = "";
  const char* attribute = nullptr;  // the Python attribute where it differs from `key`
  bool required = false;            // a file without it is refused when read
  ShownAs shown{};

  const char* python_name() const { return attribute ? attribute : key; }
};

}  // namespace scincus::core
