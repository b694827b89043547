#include "core/trial_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "core/output_error.hpp"

namespace scincus::core {
namespace tp = trial_paths;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A table longer than this is refused before its rows are allocated (a burst or electrode table
// of a real trial has thousands of rows at most).
constexpr std::size_t kMaxTableRows = 10'000'000;

std::string string_attribute_or_empty(const Hdf5File& file, const std::string& object,
                                      const std::string& name) {
  return file.read_string_attribute(object, name).value_or("");
}

double required_attribute(const Hdf5File& file, const std::string& object,
                          const std::string& name) {
  auto value = file.read_double_attribute(object, name);
  if (!value) throw InputError(file.name(), object + "@" + name, "missing", "attribute required");
  return *value;
}

void require_dims(const Hdf5File& file, const std::string& path,
                  const std::vector<std::uint64_t>& dims, std::size_t index, std::uint64_t want,
                  const std::string& meaning) {
  if (dims.size() <= index || dims[index] != want) {
    throw InputError(file.name(), path,
                     "dimension " + std::to_string(index) + " = " +
                         (dims.size() > index ? std::to_string(dims[index]) : std::string("none")),
                     "expected " + std::to_string(want) + " (" + meaning + ")");
  }
}

class TypeHandle {
 public:
  explicit TypeHandle(hid_t id) : id_(id) {}
  ~TypeHandle() { H5Tclose(id_); }
  TypeHandle(const TypeHandle&) = delete;
  TypeHandle& operator=(const TypeHandle&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
};

template <class Pointer>
struct MemberOf;
template <class Record, class Member>
struct MemberOf<Member Record::*> {
  using type = Member;
};
template <class Pointer>
using member_t = typename MemberOf<Pointer>::type;

// --- Records stored as attributes of one group (/meta, /xray, /kinematics) ---

void put_attribute(Hdf5File& file, const std::string& group, const FieldInfo& f,
                   const std::string& value) {
  file.write_attribute(group, f.key, value);
}
void put_attribute(Hdf5File& file, const std::string& group, const FieldInfo& f, double value) {
  file.write_attribute(group, f.key, value);
}
void put_attribute(Hdf5File& file, const std::string& group, const FieldInfo& f, int value) {
  file.write_attribute(group, f.key, std::int64_t(value));
}
void put_attribute(Hdf5File& file, const std::string& group, const FieldInfo& f,
                   const Estimate& value) {
  file.write_attribute(group, f.key, value.value);
  file.write_attribute(group, std::string(f.key) + "_se", value.se);
}

// An absent attribute leaves the record's default (NaN, 0 or empty) unless the field is required.
std::optional<double> number_attribute(const Hdf5File& file, const std::string& group,
                                       const FieldInfo& f, const std::string& name) {
  auto value = file.read_double_attribute(group, name);
  if (!value && f.required) {
    throw InputError(file.name(), group + "@" + name, "missing", "attribute required");
  }
  return value;
}
void get_attribute(const Hdf5File& file, const std::string& group, const FieldInfo& f,
                   std::string& value) {
  if (auto text = file.read_string_attribute(group, f.key)) value = *text;
}
void get_attribute(const Hdf5File& file, const std::string& group, const FieldInfo& f,
                   double& value) {
  if (auto number = number_attribute(file, group, f, f.key)) value = *number;
}
void get_attribute(const Hdf5File& file, const std::string& group, const FieldInfo& f, int& value) {
  const auto number = number_attribute(file, group, f, f.key);
  if (!number) return;
  if (!(*number >= 0 && *number <= double(std::numeric_limits<int>::max())) ||
      *number != std::floor(*number)) {
    throw InputError(file.name(), group + "@" + f.key, format_value(*number),
                     "a whole number from 0 to " + std::to_string(std::numeric_limits<int>::max()));
  }
  value = int(*number);
}
void get_attribute(const Hdf5File& file, const std::string& group, const FieldInfo& f,
                   Estimate& value) {
  if (auto number = number_attribute(file, group, f, f.key)) value.value = *number;
  if (auto se = file.read_double_attribute(group, std::string(f.key) + "_se")) value.se = *se;
}

template <class Record>
void write_record(Hdf5File& file, const std::string& group, const Record& record) {
  file.ensure_group(group);
  Record::visit_fields(
      [&](const FieldInfo& f, auto member) { put_attribute(file, group, f, record.*member); });
}

template <class Record>
Record read_record(const Hdf5File& file, const std::string& group) {
  Record record;
  Record::visit_fields(
      [&](const FieldInfo& f, auto member) { get_attribute(file, group, f, record.*member); });
  return record;
}

// --- Records stored as rows of a compound table (/emg/bursts, /comparison/phase_lag) ---

// How each member type is stored. Optional integers are −1 on disk and optional numbers NaN
// (documented in the dataset's "missing" attribute); Side is 0 = left, 1 = right.
template <class M>
struct DiskMember;
template <>
struct DiskMember<int> {
  using type = std::int32_t;
  static hid_t h5() { return H5T_NATIVE_INT32; }
  static type store(int v) { return v; }
  static void load(type d, int& v) { v = d; }
};
template <>
struct DiskMember<std::optional<int>> {
  using type = std::int32_t;
  static hid_t h5() { return H5T_NATIVE_INT32; }
  static type store(const std::optional<int>& v) { return v.value_or(-1); }
  static void load(type d, std::optional<int>& v) {
    if (d >= 0) v = d;
  }
};
template <>
struct DiskMember<double> {
  using type = double;
  static hid_t h5() { return H5T_NATIVE_DOUBLE; }
  static type store(double v) { return v; }
  static void load(type d, double& v) { v = d; }
};
template <>
struct DiskMember<std::optional<double>> {
  using type = double;
  static hid_t h5() { return H5T_NATIVE_DOUBLE; }
  static type store(const std::optional<double>& v) { return v.value_or(kNaN); }
  static void load(type d, std::optional<double>& v) {
    if (std::isfinite(d)) v = d;
  }
};
template <>
struct DiskMember<bool> {
  using type = std::uint8_t;
  static hid_t h5() { return H5T_NATIVE_UINT8; }
  static type store(bool v) { return v ? 1 : 0; }
  static void load(type d, bool& v) { v = d != 0; }
};
template <>
struct DiskMember<Side> {
  using type = std::int32_t;
  static hid_t h5() { return H5T_NATIVE_INT32; }
  static type store(Side v) { return v == Side::left ? 0 : 1; }
  static void load(type d, Side& v) { v = d == 0 ? Side::left : Side::right; }
};

// Members at their natural alignment, as a C struct of the disk types would lay them out, so that
// the files match those written before the layout was derived from the field list.
struct TableLayout {
  std::vector<std::size_t> offsets;
  std::size_t row_bytes = 0;
  std::string units;  // "key: unit; ..." for the dataset's units attribute
};

template <class Row>
TableLayout table_layout() {
  TableLayout layout;
  std::size_t end = 0, alignment = 1;
  Row::visit_fields([&](const FieldInfo& f, auto member) {
    const std::size_t size = sizeof(typename DiskMember<member_t<decltype(member)>>::type);
    end = (end + size - 1) / size * size;
    layout.offsets.push_back(end);
    end += size;
    alignment = std::max(alignment, size);
    if (*f.unit)
      layout.units += (layout.units.empty() ? "" : "; ") + std::string(f.key) + ": " + f.unit;
  });
  layout.row_bytes = (end + alignment - 1) / alignment * alignment;
  return layout;
}

template <class Row>
hid_t table_type(const TableLayout& layout) {
  const hid_t type = H5Tcreate(H5T_COMPOUND, layout.row_bytes);
  std::size_t k = 0;
  Row::visit_fields([&](const FieldInfo& f, auto member) {
    H5Tinsert(type, f.key, layout.offsets[k++], DiskMember<member_t<decltype(member)>>::h5());
  });
  return type;
}

template <class Row>
void write_table(Hdf5File& file, const std::string& path, const std::vector<Row>& rows) {
  const TableLayout layout = table_layout<Row>();
  std::vector<unsigned char> bytes(rows.size() * layout.row_bytes);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::size_t k = 0;
    Row::visit_fields([&](const FieldInfo&, auto member) {
      const auto stored = DiskMember<member_t<decltype(member)>>::store(rows[i].*member);
      std::memcpy(bytes.data() + i * layout.row_bytes + layout.offsets[k++], &stored,
                  sizeof stored);
    });
  }
  TypeHandle type(table_type<Row>(layout));
  const auto slash = path.find_last_of('/');
  file.ensure_group(slash == 0 ? "/" : path.substr(0, slash));
  const hid_t handle = hid_t(file.raw_handle());
  if (file.exists(path)) H5Ldelete(handle, path.c_str(), H5P_DEFAULT);
  hsize_t count = rows.size();
  const hid_t space = H5Screate_simple(1, &count, nullptr);
  const hid_t dataset =
      H5Dcreate2(handle, path.c_str(), type.get(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = dataset >= 0 && (count == 0 || H5Dwrite(dataset, type.get(), H5S_ALL, H5S_ALL,
                                                          H5P_DEFAULT, bytes.data()) >= 0);
  if (dataset >= 0) H5Dclose(dataset);
  H5Sclose(space);
  if (!ok)
    throw OutputError(file.name(), path + ": cannot write table (disk full or not writable?)");
  file.write_attribute(path, "units", layout.units);
}

template <class Row>
std::vector<Row> read_table(const Hdf5File& file, const std::string& path) {
  const DatasetInfo description = file.info(path);
  if (description.kind != DatasetInfo::Kind::compound || description.dims.size() != 1) {
    throw InputError(file.name(), path, "", "expected a one-dimensional compound table");
  }
  const TableLayout layout = table_layout<Row>();
  const std::size_t count = description.dims[0];
  if (count > kMaxTableRows) {
    throw InputError(file.name(), path, std::to_string(count) + " rows",
                     "at most " + std::to_string(kMaxTableRows));
  }
  std::vector<unsigned char> bytes(count * layout.row_bytes);
  TypeHandle type(table_type<Row>(layout));
  const hid_t dataset = H5Dopen2(hid_t(file.raw_handle()), path.c_str(), H5P_DEFAULT);
  // HDF5 converts by member name, so a table written by another tool with the same member names
  // (in any order) reads; a missing member makes the read fail and is reported.
  const bool ok = dataset >= 0 && (count == 0 || H5Dread(dataset, type.get(), H5S_ALL, H5S_ALL,
                                                         H5P_DEFAULT, bytes.data()) >= 0);
  if (dataset >= 0) H5Dclose(dataset);
  if (!ok) throw InputError(file.name(), path, "", "table members do not match the schema");
  std::vector<Row> rows(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t k = 0;
    Row::visit_fields([&](const FieldInfo&, auto member) {
      using Disk = DiskMember<member_t<decltype(member)>>;
      typename Disk::type stored;
      std::memcpy(&stored, bytes.data() + i * layout.row_bytes + layout.offsets[k++],
                  sizeof stored);
      Disk::load(stored, rows[i].*member);
    });
  }
  return rows;
}

}  // namespace

TrialOutput::TrialOutput(const std::filesystem::path& destination, bool keep_existing)
    : output_(destination, keep_existing) {
  std::error_code ec;
  const bool reuse = keep_existing && std::filesystem::exists(output_.temporary_path(), ec);
  file_ = std::make_unique<Hdf5File>(output_.temporary_path(),
                                     reuse ? Hdf5File::Mode::read_write : Hdf5File::Mode::create);
}

void TrialOutput::commit() {
  file_->flush();
  file_->close();  // checked, before the rename, so that only a complete file gets the final name
  file_.reset();
  output_.commit();
}

Hdf5File open_trial(const std::filesystem::path& path) {
  return Hdf5File(path, Hdf5File::Mode::read);
}

void write_meta(Hdf5File& file, const TrialMeta& meta) {
  write_record(file, tp::kMeta, meta);
}

TrialMeta read_meta(const Hdf5File& file) {
  if (!file.exists(tp::kMeta))
    throw InputError(file.name(), tp::kMeta, "missing", "group required");
  return read_record<TrialMeta>(file, tp::kMeta);
}

void write_xray(Hdf5File& file, const XrayInfo& xray) {
  write_record(file, tp::kXray, xray);
}

XrayInfo read_xray(const Hdf5File& file) {
  return read_record<XrayInfo>(file, tp::kXray);
}

void write_tracks(Hdf5File& file, const MarkerTracks& tracks) {
  const auto frames = std::uint64_t(tracks.frames());
  const auto markers = std::uint64_t(tracks.markers());
  std::vector<double> interleaved(frames * markers * 2);
  for (std::uint64_t f = 0; f < frames; ++f) {
    for (std::uint64_t m = 0; m < markers; ++m) {
      interleaved[(f * markers + m) * 2 + 0] = tracks.x_m(f, m);
      interleaved[(f * markers + m) * 2 + 1] = tracks.y_m(f, m);
    }
  }
  file.write_doubles(tp::kMarkers, interleaved.data(), {frames, markers, 2}, "m");
  file.write_attribute(tp::kMarkers, "missing", std::string("NaN"));
  file.write_floats(tp::kQuality, tracks.quality.data(), {frames, markers}, "1");
  file.write_attribute(tp::kQuality, "method", tracks.method);
  file.write_attribute(tp::kTracking, "fps", tracks.fps);
  file.write_attribute(tp::kTracking, "time_offset_s", tracks.time_offset_s);
}

MarkerTracks read_tracks(const Hdf5File& file) {
  std::vector<std::uint64_t> dims;
  const auto values = file.read_doubles(tp::kMarkers, 3, &dims);
  require_dims(file, tp::kMarkers, dims, 2, 2, "x and y");
  const auto units = file.read_string_attribute(tp::kMarkers, "units");
  if (units && !units->empty() && *units != "m") {
    throw InputError(file.name(), std::string(tp::kMarkers) + "@units", *units,
                     "expected lab-frame positions in m");
  }
  MarkerTracks tracks;
  tracks.resize(int(dims[0]), int(dims[1]));
  for (std::uint64_t f = 0; f < dims[0]; ++f) {
    for (std::uint64_t m = 0; m < dims[1]; ++m) {
      tracks.x_m(f, m) = values[(f * dims[1] + m) * 2 + 0];
      tracks.y_m(f, m) = values[(f * dims[1] + m) * 2 + 1];
    }
  }
  if (file.exists(tp::kQuality)) {
    std::vector<std::uint64_t> qdims;
    const auto quality = file.read_doubles(tp::kQuality, 2, &qdims);
    require_dims(file, tp::kQuality, qdims, 0, dims[0], "frames");
    require_dims(file, tp::kQuality, qdims, 1, dims[1], "markers");
    for (std::size_t i = 0; i < quality.size(); ++i) {
      tracks.quality.data()[i] = float(quality[i]);
    }
    tracks.method = string_attribute_or_empty(file, tp::kQuality, "method");
  } else {
    // A plain file without quality: present points count as fully trusted.
    for (int f = 0; f < tracks.frames(); ++f)
      for (int m = 0; m < tracks.markers(); ++m) tracks.quality(f, m) = tracks.present(f, m);
  }
  // The frame rate may sit on /tracking or, for files from other tools, only on /xray.
  auto fps = file.read_double_attribute(tp::kTracking, "fps");
  if (!fps && file.exists(tp::kXray)) fps = file.read_double_attribute(tp::kXray, "fps");
  if (!fps) {
    throw InputError(file.name(), "/tracking@fps", "missing",
                     "the frame rate is needed (attribute fps on /tracking or /xray)");
  }
  tracks.fps = *fps;
  tracks.time_offset_s = file.read_double_attribute(tp::kTracking, "time_offset_s").value_or(0.0);
  return tracks;
}

void write_wave(Hdf5File& file, const WaveParameters& wave) {
  write_record(file, tp::kKinematics, wave);
}

WaveParameters read_wave(const Hdf5File& file) {
  if (!file.has_attribute(tp::kKinematics, "f_hz")) {
    throw InputError(file.name(), "/kinematics@f_hz", "missing", "run `scincus wave` first");
  }
  return read_record<WaveParameters>(file, tp::kKinematics);
}

void write_field(Hdf5File& file, const std::string& group, const Field& field) {
  const std::string path = group + "/" + field.name;
  file.write_doubles(path, field.values.data(),
                     {std::uint64_t(field.values.rows()), std::uint64_t(field.values.cols())},
                     field.units);
  file.write_attribute(path, "sign_convention", field.sign_convention);
  file.write_doubles(group + "/positions_s", field.positions_s_m.data(),
                     {field.positions_s_m.size()}, "m");
  file.write_doubles(group + "/times_s", field.times_s.data(), {field.times_s.size()}, "s");
}

Field read_field(const Hdf5File& file, const std::string& group, const std::string& name) {
  const std::string path = group + "/" + name;
  Field field;
  field.name = name;
  std::vector<std::uint64_t> dims;
  const auto values = file.read_doubles(path, 2, &dims);
  field.units = string_attribute_or_empty(file, path, "units");
  field.sign_convention = string_attribute_or_empty(file, path, "sign_convention");
  field.positions_s_m = file.read_doubles(group + "/positions_s", 1);
  field.times_s = file.read_doubles(group + "/times_s", 1);
  require_dims(file, path, dims, 0, field.times_s.size(), "length of times_s");
  require_dims(file, path, dims, 1, field.positions_s_m.size(), "length of positions_s");
  field.values =
      Eigen::Map<const RowMatrix>(values.data(), Eigen::Index(dims[0]), Eigen::Index(dims[1]));
  return field;
}

void write_emg(Hdf5File& file, const EmgRecording& recording) {
  file.write_doubles(
      tp::kEmgRaw, recording.samples.data(),
      {std::uint64_t(recording.samples.rows()), std::uint64_t(recording.samples.cols())},
      recording.units);
  file.write_attribute(tp::kEmgRaw, "fs_hz", recording.fs_hz);
  file.write_attribute(tp::kEmgRaw, "time_offset_s", recording.time_offset_s);
  std::vector<std::string> names, sides;
  std::vector<double> positions;
  for (const auto& channel : recording.channels) {
    names.push_back(channel.name);
    sides.emplace_back(channel.side ? std::string(to_string(*channel.side)) : std::string());
    positions.push_back(channel.s_svl.value_or(kNaN));
  }
  file.write_strings("/emg/channels/name", names);
  file.write_strings("/emg/channels/side", sides);
  file.write_doubles("/emg/channels/s_svl", positions.data(), {positions.size()}, "SVL");
}

EmgRecording read_emg(const Hdf5File& file) {
  std::vector<std::uint64_t> dims;
  const auto values = file.read_doubles(tp::kEmgRaw, 2, &dims);
  EmgRecording recording;
  recording.samples =
      Eigen::Map<const RowMatrix>(values.data(), Eigen::Index(dims[0]), Eigen::Index(dims[1]));
  recording.units = string_attribute_or_empty(file, tp::kEmgRaw, "units");
  recording.fs_hz = required_attribute(file, tp::kEmgRaw, "fs_hz");
  recording.time_offset_s = file.read_double_attribute(tp::kEmgRaw, "time_offset_s").value_or(0.0);
  recording.channels.resize(dims[0]);
  for (std::size_t c = 0; c < dims[0]; ++c) recording.channels[c].name = "ch" + std::to_string(c);
  if (file.exists("/emg/channels/name")) {
    const auto names = file.read_strings("/emg/channels/name");
    if (names.size() != dims[0]) {
      throw InputError(file.name(), "/emg/channels/name", std::to_string(names.size()) + " names",
                       "expected one per channel (" + std::to_string(dims[0]) + ")");
    }
    for (std::size_t c = 0; c < dims[0]; ++c) recording.channels[c].name = names[c];
  }
  if (file.exists("/emg/channels/side")) {
    const auto sides = file.read_strings("/emg/channels/side");
    for (std::size_t c = 0; c < dims[0] && c < sides.size(); ++c) {
      if (sides[c].empty()) continue;
      auto side = parse_side(sides[c]);
      if (!side) {
        throw InputError(file.name(), "/emg/channels/side[" + std::to_string(c) + "]", sides[c],
                         "expected left or right");
      }
      recording.channels[c].side = side;
    }
  }
  if (file.exists("/emg/channels/s_svl")) {
    const auto positions = file.read_doubles("/emg/channels/s_svl", 1);
    for (std::size_t c = 0; c < dims[0] && c < positions.size(); ++c) {
      if (std::isfinite(positions[c])) recording.channels[c].s_svl = positions[c];
    }
  }
  return recording;
}

void write_bursts(Hdf5File& file, const BurstTable& bursts, const std::string& path) {
  write_table(file, path, bursts);
  file.write_attribute(path, "missing", std::string("cycle = -1 where not assigned"));
}

BurstTable read_bursts(const Hdf5File& file, const std::string& path) {
  return read_table<Burst>(file, path);
}

void write_phase_lags(Hdf5File& file, const PhaseLagTable& table, const std::string& path) {
  write_table(file, path, table);
  file.write_attribute(path, "side_encoding", std::string("0 = left, 1 = right"));
  file.write_attribute(path, "missing",
                       std::string("predicted_rft, predicted_dem = NaN where absent"));
}

PhaseLagTable read_phase_lags(const Hdf5File& file, const std::string& path) {
  return read_table<PhaseLagRow>(file, path);
}

std::vector<std::string> check_trial_schema(const Hdf5File& file) {
  std::vector<std::string> found;
  auto check = [&](const char* path, auto reader) {
    if (!file.exists(path)) return;
    reader();
    found.emplace_back(path);
  };
  check(tp::kMeta, [&] { read_meta(file); });
  check(tp::kXray, [&] { read_xray(file); });
  check(tp::kMarkers, [&] { read_tracks(file); });
  check(tp::kKinematics, [&] {
    if (file.has_attribute(tp::kKinematics, "f_hz")) read_wave(file);
    if (file.exists(tp::kCurvature)) read_field(file, tp::kKinematics, "curvature");
  });
  check(tp::kEmgRaw, [&] { read_emg(file); });
  check(tp::kBursts, [&] { read_bursts(file); });
  check("/comparison/phase_lag", [&] { read_phase_lags(file); });
  return found;
}

void write_vector(Hdf5File& file, const std::string& path, const std::vector<double>& values,
                  const std::string& units) {
  file.write_doubles(path, values.data(), {values.size()}, units);
}

std::vector<double> read_vector(const Hdf5File& file, const std::string& path) {
  return file.read_doubles(path, 1);
}

void write_matrix(Hdf5File& file, const std::string& path, const RowMatrix& values,
                  const std::string& units) {
  file.write_doubles(path, values.data(),
                     {std::uint64_t(values.rows()), std::uint64_t(values.cols())}, units);
}

RowMatrix read_matrix(const Hdf5File& file, const std::string& path) {
  std::vector<std::uint64_t> dims;
  const auto values = file.read_doubles(path, 2, &dims);
  return Eigen::Map<const RowMatrix>(values.data(), Eigen::Index(dims[0]), Eigen::Index(dims[1]));
}

}  // namespace scincus::core
