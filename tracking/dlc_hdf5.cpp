#include "tracking/dlc_hdf5.hpp"

#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/hdf5_file.hpp"
#include "core/hdf5_handle.hpp"

namespace scincus::tracking {
namespace {

using Handle = core::Hdf5Handle;

// ---- a minimal unpickler: lists and tuples of ints, strings and None -------------------------
// PyTables stores Python objects in attributes as pickles; pandas' `non_index_axes` is
// [(1, [column tuple, …])]. Protocol 0 (text) and the binary protocols 2–5 are read; any other
// object (a numpy scalar, a class) is reported as unsupported.
struct PickleValue {
  enum class Kind { none, integer, text, list, tuple, mark } kind = Kind::none;
  std::int64_t integer = 0;
  std::string text;
  std::vector<PickleValue> items;
};

PickleValue of(PickleValue::Kind kind) {
  PickleValue value;
  value.kind = kind;
  return value;
}

class Unpickler {
 public:
  Unpickler(std::string data, std::string where)
      : data_(std::move(data)), where_(std::move(where)) {}

  PickleValue load() {
    while (position_ < data_.size()) {
      const unsigned char op = byte();
      switch (op) {
        case 0x80:
          byte();
          break;  // PROTO
        case 0x95:
          bytes(8);
          break;  // FRAME
        case '.':
          return pop();  // STOP
        case '(':
          push(of(PickleValue::Kind::mark));
          break;
        case ']':
          push(of(PickleValue::Kind::list));
          break;
        case ')':
          push(of(PickleValue::Kind::tuple));
          break;
        case 'N':
          push({});
          break;
        case 0x88:
        case 0x89:
          push(integer(op == 0x88));
          break;
        case 'K':
          push(integer(std::int64_t(byte())));
          break;
        case 'M':
          push(integer(std::int64_t(little(2))));
          break;
        case 'J':
          push(integer(std::int64_t(std::int32_t(little(4)))));
          break;
        case 0x8a: {  // LONG1
          const std::size_t n = byte();
          std::int64_t value = 0;
          for (std::size_t i = 0; i < n && i < 8; ++i) value |= std::int64_t(byte()) << (8 * i);
          push(integer(value));
          break;
        }
        case 'I':
        case 'L': {
          std::string line = text_line();
          if (!line.empty() && line.back() == 'L') line.pop_back();
          if (line == "01" || line == "00")
            push(integer(line == "01"));
          else
            push(integer(std::stoll(line)));
          break;
        }
        case 0x8c:
        case 'C':
        case 'U':
          push(text(bytes(byte())));
          break;
        case 'X':
        case 'B':
        case 'T':
          push(text(bytes(little(4))));
          break;
        case 0x8d:
        case 0x8e:
          push(text(bytes(little(8))));
          break;
        case 'V':
          push(text(text_line()));
          break;  // raw-unicode-escape; ASCII names pass as is
        case 'S': {
          std::string line = text_line();
          if (line.size() >= 2 && (line.front() == '\'' || line.front() == '"')) {
            line = line.substr(1, line.size() - 2);
          }
          push(text(line));
          break;
        }
        case 0x94:
          memo_.push_back(top());
          break;  // MEMOIZE
        case 'q':
          put(byte());
          break;
        case 'r':
          put(little(4));
          break;
        case 'p':
          put(std::stoull(text_line()));
          break;
        case 'h':
          get(byte());
          break;
        case 'j':
          get(little(4));
          break;
        case 'g':
          get(std::stoull(text_line()));
          break;
        case 0x85:
        case 0x86:
        case 0x87: {
          const std::size_t n = op - 0x84u;
          PickleValue tuple = of(PickleValue::Kind::tuple);
          if (stack_.size() < n) fail("stack underflow");
          tuple.items.assign(stack_.end() - std::ptrdiff_t(n), stack_.end());
          stack_.resize(stack_.size() - n);
          push(tuple);
          break;
        }
        case 't':
        case 'l': {
          PickleValue value = of(op == 't' ? PickleValue::Kind::tuple : PickleValue::Kind::list);
          value.items = pop_to_mark();
          push(value);
          break;
        }
        case 'a': {
          PickleValue item = pop();
          if (stack_.empty() || stack_.back().kind != PickleValue::Kind::list) fail("APPEND");
          stack_.back().items.push_back(std::move(item));
          break;
        }
        case 'e': {
          auto items = pop_to_mark();
          if (stack_.empty() || stack_.back().kind != PickleValue::Kind::list) fail("APPENDS");
          for (auto& item : items) stack_.back().items.push_back(std::move(item));
          break;
        }
        default:
          fail(fmt::format("unsupported pickle opcode 0x{:02x}", unsigned(op)));
      }
    }
    fail("no STOP");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw core::InputError(where_, "non_index_axes", what,
                           "expected pandas' pickled column list (lists, tuples, strings)");
  }
  unsigned char byte() {
    if (position_ >= data_.size()) fail("truncated");
    return static_cast<unsigned char>(data_[position_++]);
  }
  std::uint64_t little(int n) {
    std::uint64_t value = 0;
    for (int i = 0; i < n; ++i) value |= std::uint64_t(byte()) << (8 * i);
    return value;
  }
  std::string bytes(std::uint64_t n) {
    if (position_ + n > data_.size()) fail("truncated");
    std::string out = data_.substr(position_, n);
    position_ += n;
    return out;
  }
  std::string text_line() {
    const std::size_t end = data_.find('\n', position_);
    if (end == std::string::npos) fail("truncated");
    std::string out = data_.substr(position_, end - position_);
    position_ = end + 1;
    return out;
  }
  static PickleValue integer(std::int64_t value) {
    PickleValue v = of(PickleValue::Kind::integer);
    v.integer = value;
    return v;
  }
  static PickleValue text(std::string value) {
    PickleValue v = of(PickleValue::Kind::text);
    v.text = std::move(value);
    return v;
  }
  void push(PickleValue value) { stack_.push_back(std::move(value)); }
  PickleValue pop() {
    if (stack_.empty()) fail("stack underflow");
    PickleValue value = std::move(stack_.back());
    stack_.pop_back();
    return value;
  }
  const PickleValue& top() const {
    if (stack_.empty()) fail("stack underflow");
    return stack_.back();
  }
  std::vector<PickleValue> pop_to_mark() {
    std::size_t mark = stack_.size();
    while (mark > 0 && stack_[mark - 1].kind != PickleValue::Kind::mark) --mark;
    if (mark == 0) fail("no MARK");
    std::vector<PickleValue> items(stack_.begin() + std::ptrdiff_t(mark), stack_.end());
    stack_.resize(mark - 1);
    return items;
  }
  void put(std::uint64_t index) {
    if (memo_.size() <= index) memo_.resize(index + 1);
    memo_[index] = top();
  }
  void get(std::uint64_t index) {
    if (index >= memo_.size()) fail("memo index out of range");
    push(memo_[index]);
  }

  std::string data_;
  std::string where_;
  std::size_t position_ = 0;
  std::vector<PickleValue> stack_;
  std::vector<PickleValue> memo_;
};

// ---- HDF5 helpers ----------------------------------------------------------------------------

std::string read_raw_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return {};
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT));
  Handle type(H5Aget_type(attribute.get()));
  Handle space(H5Aget_space(attribute.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (H5Tget_class(type.get()) == H5T_STRING && H5Tis_variable_str(type.get()) > 0) {
    char* pointer = nullptr;
    Handle memory(H5Tcopy(H5T_C_S1));
    H5Tset_size(memory.get(), H5T_VARIABLE);
    if (H5Aread(attribute.get(), memory.get(), &pointer) < 0 || !pointer) return {};
    std::string out(pointer);
    H5free_memory(pointer);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get()) * std::size_t(std::max<hssize_t>(count, 1));
  std::string out(size, '\0');
  if (H5Aread(attribute.get(), type.get(), out.data()) < 0) return {};
  return out;
}

std::vector<DlcHdf5Column> columns_from_tuples(const std::vector<std::vector<std::string>>& tuples,
                                               const std::string& file) {
  std::vector<DlcHdf5Column> columns;
  for (const auto& t : tuples) {
    DlcHdf5Column column;
    if (t.size() == 3) {
      column.bodypart = t[1];
      column.coord = t[2];
    } else if (t.size() == 4) {
      column.individual = t[1];
      column.bodypart = t[2];
      column.coord = t[3];
    } else {
      throw core::InputError(file, "columns", fmt::format("{} levels", t.size()),
                             "expected DeepLabCut's scorer/[individuals/]bodyparts/coords");
    }
    columns.push_back(std::move(column));
  }
  return columns;
}

// pandas fixed layout: the column MultiIndex as levels (unique values) and labels (codes).
std::vector<std::vector<std::string>> multi_index(const core::Hdf5File& file,
                                                  const std::string& prefix) {
  std::vector<std::vector<std::string>> tuples;
  for (int level = 0;; ++level) {
    const std::string level_path = fmt::format("{}_level{}", prefix, level);
    const std::string label_path = fmt::format("{}_label{}", prefix, level);
    if (!file.exists(level_path) || !file.exists(label_path)) break;
    const auto names = file.read_strings(level_path);
    const auto codes = file.read_doubles(label_path, 1);
    if (tuples.empty()) tuples.resize(codes.size());
    if (codes.size() != tuples.size()) {
      throw core::InputError(file.name(), label_path, std::to_string(codes.size()),
                             "expected one code per column");
    }
    for (std::size_t i = 0; i < codes.size(); ++i) {
      const auto code = std::size_t(codes[i]);
      if (!(codes[i] >= 0) || code >= names.size()) {
        throw core::InputError(file.name(), label_path, std::to_string(codes[i]),
                               "code outside the level's names");
      }
      tuples[i].push_back(names[code]);
    }
  }
  return tuples;
}

DlcTableData read_fixed(const core::Hdf5File& file, const std::string& group) {
  DlcTableData data;
  auto tuples = multi_index(file, group + "/block0_items");
  if (tuples.empty()) tuples = multi_index(file, group + "/axis0");
  if (tuples.empty()) {
    throw core::InputError(file.name(), group + "/axis0_level0", "missing",
                           "expected pandas' column MultiIndex (a DeepLabCut table)");
  }
  data.columns = columns_from_tuples(tuples, file.name());
  std::vector<std::uint64_t> dims;
  const auto values = file.read_doubles(group + "/block0_values", 2, &dims);
  const std::uint64_t columns = data.columns.size();
  const std::uint64_t rows = file.exists(group + "/axis1")
                                 ? file.read_doubles(group + "/axis1", 1).size()
                                 : (dims[1] == columns ? dims[0] : dims[1]);
  const bool row_major = dims[0] == rows && dims[1] == columns;
  const bool column_major = dims[0] == columns && dims[1] == rows;
  if (!row_major && !column_major) {
    throw core::InputError(file.name(), group + "/block0_values",
                           fmt::format("{} x {}", dims[0], dims[1]),
                           fmt::format("expected {} rows x {} columns", rows, columns));
  }
  data.rows.assign(rows, std::vector<double>(columns));
  for (std::uint64_t r = 0; r < rows; ++r)
    for (std::uint64_t c = 0; c < columns; ++c)
      data.rows[r][c] = row_major ? values[r * columns + c] : values[c * rows + r];
  return data;
}

DlcTableData read_table(const core::Hdf5File& file, const std::string& group) {
  const std::string path = group + "/table";
  const hid_t raw = hid_t(file.raw_handle());
  Handle dataset(H5Dopen2(raw, path.c_str(), H5P_DEFAULT));
  if (!dataset.valid()) throw core::InputError(file.name(), path, "", "cannot open");
  // Column names: the pickled attribute non_index_axes = [(1, [column tuple, …])].
  const std::string pickled = read_raw_attribute(dataset.get(), "non_index_axes");
  if (pickled.empty()) {
    throw core::InputError(file.name(), path + "@non_index_axes", "missing",
                           "expected pandas' column list on the table");
  }
  const PickleValue axes = Unpickler(pickled, file.name()).load();
  std::vector<std::vector<std::string>> tuples;
  if (axes.kind == PickleValue::Kind::list && !axes.items.empty() &&
      axes.items[0].kind == PickleValue::Kind::tuple && axes.items[0].items.size() == 2) {
    for (const auto& column : axes.items[0].items[1].items) {
      std::vector<std::string> names;
      for (const auto& part : column.items) names.push_back(part.text);
      tuples.push_back(std::move(names));
    }
  }
  if (tuples.empty()) {
    throw core::InputError(file.name(), path + "@non_index_axes", "no columns",
                           "expected [(1, [column tuples])]");
  }
  DlcTableData data;
  data.columns = columns_from_tuples(tuples, file.name());
  // The numbers: member values_block_0 of the compound rows, an array of float64 per row.
  Handle type(H5Dget_type(dataset.get()));
  const int member = H5Tget_member_index(type.get(), "values_block_0");
  if (member < 0) {
    throw core::InputError(file.name(), path, "no values_block_0",
                           "expected one float block (DeepLabCut tables hold only numbers)");
  }
  Handle member_type(H5Tget_member_type(type.get(), unsigned(member)));
  std::size_t width = 1;
  if (H5Tget_class(member_type.get()) == H5T_ARRAY) {
    const int rank = H5Tget_array_ndims(member_type.get());
    std::vector<hsize_t> dims(std::size_t(std::max(rank, 1)), 1);
    H5Tget_array_dims2(member_type.get(), dims.data());
    for (int i = 0; i < rank; ++i) width *= dims[std::size_t(i)];
  }
  if (width != data.columns.size()) {
    throw core::InputError(
        file.name(), path + "/values_block_0", std::to_string(width),
        fmt::format("expected {} columns, as in non_index_axes", data.columns.size()));
  }
  Handle space(H5Dget_space(dataset.get()));
  const hssize_t rows = H5Sget_simple_extent_npoints(space.get());
  const hsize_t array_dims[1] = {hsize_t(width)};
  Handle array(H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, array_dims));
  Handle memory(H5Tcreate(H5T_COMPOUND, width * sizeof(double)));
  H5Tinsert(memory.get(), "values_block_0", 0, array.get());
  std::vector<double> values(std::size_t(rows) * width);
  if (rows > 0 &&
      H5Dread(dataset.get(), memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw core::InputError(file.name(), path, "", "cannot read the table (truncated file?)");
  }
  data.rows.assign(std::size_t(rows), std::vector<double>(width));
  for (std::size_t r = 0; r < std::size_t(rows); ++r)
    for (std::size_t c = 0; c < width; ++c) data.rows[r][c] = values[r * width + c];
  return data;
}

}  // namespace

DlcTableData read_dlc_hdf5_table(const std::filesystem::path& path) {
  const core::Hdf5File file(path, core::Hdf5File::Mode::read);
  // The DataFrame's key: DeepLabCut writes "df_with_missing"; any group holding a pandas
  // table or block serves.
  std::string fixed_group, table_group;
  for (const auto& entry : file.walk()) {
    if (entry.is_group) continue;
    const auto slash = entry.path.find_last_of('/');
    const std::string parent = entry.path.substr(0, slash);
    const std::string name = entry.path.substr(slash + 1);
    if (name == "table" && entry.info.kind == core::DatasetInfo::Kind::compound &&
        (table_group.empty() || parent == "/df_with_missing"))
      table_group = parent;
    if (name == "block0_values" && (fixed_group.empty() || parent == "/df_with_missing"))
      fixed_group = parent;
  }
  DlcTableData data;
  if (!table_group.empty()) {
    data = read_table(file, table_group);
  } else if (!fixed_group.empty()) {
    data = read_fixed(file, fixed_group);
  } else {
    throw core::InputError(path.string(), "/df_with_missing", "missing",
                           "expected a DeepLabCut pandas table (to_hdf, fixed or table format)");
  }
  if (data.rows.empty()) {
    throw core::InputError(path.string(), "rows", "0", "expected one row per frame");
  }
  return data;
}

}  // namespace scincus::tracking
