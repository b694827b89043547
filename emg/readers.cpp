#include "emg/readers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include "core/atomic_output.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/trial_file.hpp"

namespace scincus::emg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"'))
    s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"')) {
    s.remove_suffix(1);
  }
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Lines of a text, CRLF or LF, with 1-based numbers.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = stop + 1;
    ++number_;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

void split_cells(std::string_view line, char separator, std::vector<std::string_view>& cells) {
  cells.clear();
  if (separator == ' ') {  // any run of spaces or tabs
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      if (i > start) cells.push_back(line.substr(start, i - start));
    }
    return;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(separator, start);
    if (end == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return;
    }
    cells.push_back(trim(line.substr(start, end - start)));
    start = end + 1;
  }
}

bool parse_number(std::string_view cell, double& value) {
  cell = trim(cell);
  if (cell.empty()) {
    value = kNaN;
    return true;
  }
  if (cell.front() == '+') cell.remove_prefix(1);
  const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (result.ec == std::errc() && result.ptr == cell.data() + cell.size()) return true;
  const std::string l = lower(cell);
  if (l == "nan" || l == "-nan" || l == "na") {
    value = kNaN;
    return true;
  }
  return false;
}

bool all_numeric(const std::vector<std::string_view>& cells) {
  if (cells.empty()) return false;
  for (auto c : cells) {
    double v;
    if (trim(c).empty() || !parse_number(c, v)) return false;
  }
  return true;
}

[[noreturn]] void bad_cell(const std::string& file, int line, std::size_t column,
                           const std::string& name, std::string_view cell) {
  throw core::InputError(file,
                         "line " + std::to_string(line) + ", column " + std::to_string(column + 1) +
                             (name.empty() ? "" : " (" + name + ")"),
                         std::string(cell), "a number");
}

char guess_separator(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return ',';
  if (line.find(';') != std::string_view::npos) return ';';
  if (line.find('\t') != std::string_view::npos) return '\t';
  return ' ';
}

// Reads rows of numbers from the current position of `lines` into columns.
void read_rows(Lines& lines, char separator, std::size_t first_column,
               const std::vector<std::string>& names, const std::string& file,
               std::vector<std::vector<double>>& columns, bool stop_at_text) {
  std::string_view line;
  std::vector<std::string_view> cells;
  const std::size_t width = names.size();
  columns.assign(width, {});
  while (lines.next(line)) {
    if (trim(line).empty()) {
      if (stop_at_text) break;
      continue;
    }
    split_cells(line, separator, cells);
    if (stop_at_text && !cells.empty()) {
      double v;
      if (!trim(cells[0]).empty() && !parse_number(cells[0], v)) break;  // next Vicon section
    }
    if (cells.size() < first_column + width) {
      throw core::InputError(
          file, "line " + std::to_string(lines.number()), std::to_string(cells.size()) + " cells",
          std::to_string(first_column + width) + " cells (a missing column: " +
              names[std::min(width - 1,
                             cells.size() > first_column ? cells.size() - first_column : 0)] +
              ")");
    }
    for (std::size_t j = 0; j < width; ++j) {
      double value;
      if (!parse_number(cells[first_column + j], value)) {
        bad_cell(file, lines.number(), first_column + j, names[j], cells[first_column + j]);
      }
      columns[j].push_back(value);
    }
  }
}

bool is_time_name(const std::string& name) {
  const std::string l = lower(name);
  return l == "time" || l == "time_s" || l == "t" || l == "time (s)" || l == "time[s]" ||
         l == "seconds" || l == "t_s";
}

// Builds the recording from columns; time_column < 0 means none (fs required).
core::EmgRecording assemble(const std::string& file, std::vector<std::string> names,
                            std::vector<std::vector<double>>& columns, int time_column,
                            std::optional<double> fs_hz, int first_data_line) {
  core::EmgRecording recording;
  std::size_t n = columns.empty() ? 0 : columns[0].size();
  if (n < 2) throw core::InputError(file, "data rows", std::to_string(n), "at least 2 samples");
  double t0 = 0.0;
  double fs = fs_hz.value_or(0.0);
  if (time_column >= 0) {
    const auto& t = columns[std::size_t(time_column)];
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(t[i])) {
        throw core::InputError(file,
                               "line " + std::to_string(first_data_line + int(i)) + ", column " +
                                   std::to_string(time_column + 1) + " (" +
                                   names[std::size_t(time_column)] + ")",
                               "nan", "a time in seconds");
      }
    }
    const double dt = (t[n - 1] - t[0]) / double(n - 1);
    if (!(dt > 0)) {
      throw core::InputError(file,
                             "column " + std::to_string(time_column + 1) + " (" +
                                 names[std::size_t(time_column)] + ")",
                             core::format_value(t[n - 1]), "increasing times");
    }
    for (std::size_t i = 1; i < n; ++i) {
      if (std::abs((t[i] - t[i - 1]) - dt) > 0.01 * dt) {
        throw core::InputError(
            file,
            "line " + std::to_string(first_data_line + int(i)) + ", column " +
                std::to_string(time_column + 1) + " (" + names[std::size_t(time_column)] + ")",
            core::format_value(t[i]), "uniform sampling (step " + core::format_value(dt) + " s)");
      }
    }
    t0 = t[0];
    if (!fs_hz) fs = 1.0 / dt;
  } else if (!fs_hz) {
    throw core::InputError(file, "time column", "none",
                           "a time column (time, time_s, t) or the sampling rate via --fs");
  }
  std::vector<std::size_t> keep;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (int(j) != time_column) keep.push_back(j);
  }
  if (keep.empty())
    throw core::InputError(file, "columns", "time only", "at least one signal column");
  recording.fs_hz = fs;
  recording.time_offset_s = t0;
  recording.samples.resize(std::ptrdiff_t(keep.size()), std::ptrdiff_t(n));
  for (std::size_t r = 0; r < keep.size(); ++r) {
    core::EmgChannel channel;
    channel.name = names[keep[r]];
    recording.channels.push_back(channel);
    std::copy(columns[keep[r]].begin(), columns[keep[r]].end(),
              recording.samples.row(std::ptrdiff_t(r)).data());
  }
  return recording;
}

ReadResult read_vicon(Lines& lines, const std::string& file, std::optional<double> fs_hz) {
  std::string_view line;
  std::vector<std::string_view> cells;
  if (!lines.next(line))
    throw core::InputError(file, "line 2", "end of file", "the analog rate (Hz)");
  split_cells(line, ',', cells);
  double rate = 0.0;
  if (cells.empty() || !parse_number(cells[0], rate) || !(rate > 0)) {
    throw core::InputError(file, "line 2, column 1", cells.empty() ? "" : std::string(cells[0]),
                           "the analog rate in Hz");
  }
  lines.next(line);  // device names
  if (!lines.next(line)) throw core::InputError(file, "line 4", "end of file", "column labels");
  split_cells(line, ',', cells);
  std::vector<std::string> names;
  std::size_t first = 0;
  while (first < cells.size() &&
         (lower(cells[first]) == "frame" || lower(cells[first]) == "sub frame"))
    ++first;
  for (std::size_t j = first; j < cells.size(); ++j) names.emplace_back(cells[j]);
  while (!names.empty() && names.back().empty()) names.pop_back();
  if (names.empty()) throw core::InputError(file, "line 4", "", "column labels (EMG1, ...)");
  std::string units = "V";
  if (lines.next(line)) {  // units row
    split_cells(line, ',', cells);
    if (first < cells.size() && !cells[first].empty()) units = std::string(cells[first]);
  }
  std::vector<std::vector<double>> columns;
  const int first_data_line = lines.number() + 1;
  read_rows(lines, ',', first, names, file, columns, true);
  ReadResult result;
  result.format = InputFormat::vicon_devices;
  result.recording = assemble(file, names, columns, -1, fs_hz.value_or(rate), first_data_line);
  result.recording.units = units;
  return result;
}

ReadResult read_biosppy(std::string_view text, const std::string& file,
                        std::optional<double> fs_hz) {
  Lines lines(text);
  std::string_view line;
  std::optional<double> rate;
  std::vector<std::string> labels;
  int header_lines = 0;
  // Header lines "# Key:= value"; the data follow.
  while (lines.next(line) && !line.empty() && line.front() == '#') {
    ++header_lines;
    const std::size_t sep = line.find(":=");
    if (sep == std::string_view::npos) continue;
    const std::string key = lower(trim(line.substr(1, sep - 1)));
    const std::string_view value = trim(line.substr(sep + 2));
    if (key.find("sampling rate") != std::string::npos) {
      double v;
      if (!parse_number(value, v) || !(v > 0)) {
        throw core::InputError(file, "line " + std::to_string(lines.number()) + " (Sampling Rate)",
                               std::string(value), "a positive rate in Hz");
      }
      rate = v;
    } else if (key.find("labels") != std::string::npos) {
      std::vector<std::string_view> cells;
      split_cells(value, guess_separator(value), cells);
      for (auto c : cells) labels.emplace_back(c);
    }
  }
  // Re-scan from the first data line with correct numbering.
  Lines data(text);
  for (int i = 0; i < header_lines; ++i) data.next(line);
  const int first_data_line = header_lines + 1;
  // Width from the first data line.
  Lines probe = data;
  std::string_view first_line;
  while (probe.next(first_line) && trim(first_line).empty()) {
  }
  const char separator = guess_separator(first_line);
  std::vector<std::string_view> cells;
  split_cells(first_line, separator, cells);
  std::vector<std::string> names;
  for (std::size_t j = 0; j < cells.size(); ++j) {
    names.push_back(j < labels.size() ? labels[j] : "ch" + std::to_string(j + 1));
  }
  if (names.empty())
    throw core::InputError(file, "line " + std::to_string(first_data_line), "", "samples");
  std::vector<std::vector<double>> columns;
  read_rows(data, separator, 0, names, file, columns, false);
  ReadResult result;
  result.format = InputFormat::biosppy_text;
  if (!fs_hz && !rate) {
    throw core::InputError(file, "header", "no '# Sampling Rate (Hz):=' line",
                           "a sampling rate (or --fs)");
  }
  result.recording = assemble(file, names, columns, -1, fs_hz ? fs_hz : rate, first_data_line);
  result.recording.units = "counts";
  return result;
}

}  // namespace

const char* to_string(InputFormat format) {
  switch (format) {
    case InputFormat::headerless_csv:
      return "headerless CSV";
    case InputFormat::biosppy_text:
      return "BioSPPy text";
    case InputFormat::vicon_devices:
      return "Vicon Devices CSV";
    case InputFormat::trial:
      return "trial file";
    default:
      return "CSV";
  }
}

ReadResult read_emg_file(const std::filesystem::path& path, std::optional<double> fs_hz) {
  const std::string file = path.string();
  if (fs_hz && (!(*fs_hz > 0) || !std::isfinite(*fs_hz))) {
    throw core::InputError(file, "--fs", core::format_value(*fs_hz), "a positive sampling rate");
  }
  const std::string extension = lower(path.extension().string());
  if (extension == ".h5" || extension == ".hdf5") {
    ReadResult result;
    result.format = InputFormat::trial;
    const auto trial = core::open_trial(path);
    result.recording = core::read_emg(trial);
    if (fs_hz) result.recording.fs_hz = *fs_hz;
    return result;
  }
  const std::string text = core::read_text_file(path);
  Lines lines(text);
  std::string_view line;
  while (lines.next(line) && trim(line).empty()) {
  }
  if (trim(line).empty()) throw core::InputError(file, "contents", "empty", "an EMG recording");
  if (line.front() == '#') return read_biosppy(text, file, fs_hz);
  const char separator = guess_separator(line);
  std::vector<std::string_view> cells;
  split_cells(line, separator, cells);
  if (!cells.empty() && lower(cells[0]) == "devices") return read_vicon(lines, file, fs_hz);

  ReadResult result;
  std::vector<std::string> names;
  int time_column = -1;
  std::vector<std::vector<double>> columns;
  if (all_numeric(cells)) {
    // Headerless: the first column is time unless --fs is given (then every column is a channel).
    result.format = InputFormat::headerless_csv;
    for (std::size_t j = 0; j < cells.size(); ++j) names.push_back("ch" + std::to_string(j + 1));
    if (!fs_hz) {
      if (cells.size() < 2) {
        throw core::InputError(file, "line " + std::to_string(lines.number()), std::string(line),
                               "time,value columns (or --fs for a single column)");
      }
      names[0] = "time_s";
      for (std::size_t j = 1; j < cells.size(); ++j) names[j] = "ch" + std::to_string(j);
      time_column = 0;
    }
    const int first_data_line = lines.number();
    Lines again(text);
    for (int i = 1; i < first_data_line; ++i) again.next(line);
    read_rows(again, separator, 0, names, file, columns, false);
    result.recording = assemble(file, names, columns, time_column, fs_hz, first_data_line);
    return result;
  }
  result.format = InputFormat::csv;
  for (std::size_t j = 0; j < cells.size(); ++j) {
    std::string name(cells[j]);
    if (name.empty()) {
      throw core::InputError(
          file, "line " + std::to_string(lines.number()) + ", column " + std::to_string(j + 1), "",
          "a column name");
    }
    if (time_column < 0 && is_time_name(name)) time_column = int(j);
    names.push_back(name);
  }
  const int first_data_line = lines.number() + 1;
  read_rows(lines, separator, 0, names, file, columns, false);
  result.recording = assemble(file, names, columns, time_column, fs_hz, first_data_line);
  return result;
}

void select_channels(core::EmgRecording& recording, const std::vector<std::string>& names,
                     const std::string& file) {
  if (names.empty()) return;
  std::vector<int> rows;
  for (const auto& name : names) {
    int found = -1;
    for (int c = 0; c < recording.channel_count(); ++c) {
      if (recording.channels[std::size_t(c)].name == name) found = c;
    }
    if (found < 0 && !name.empty() && std::all_of(name.begin(), name.end(), ::isdigit)) {
      const int number = std::stoi(name);
      if (number >= 1 && number <= recording.channel_count()) found = number - 1;
    }
    if (found < 0) {
      std::string available;
      for (const auto& c : recording.channels) available += (available.empty() ? "" : ",") + c.name;
      throw core::InputError(file, "--channels", name, "a column of the file (" + available + ")");
    }
    rows.push_back(found);
  }
  core::EmgRecording selected;
  selected.fs_hz = recording.fs_hz;
  selected.time_offset_s = recording.time_offset_s;
  selected.units = recording.units;
  selected.samples.resize(std::ptrdiff_t(rows.size()), recording.samples.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    selected.samples.row(std::ptrdiff_t(r)) = recording.samples.row(rows[r]);
    selected.channels.push_back(recording.channels[std::size_t(rows[r])]);
  }
  recording = std::move(selected);
}

std::vector<double> take_channel(core::EmgRecording& recording, const std::string& name,
                                 const std::string& file) {
  core::EmgRecording copy = recording;
  select_channels(copy, {name}, file);
  std::vector<double> values(copy.samples.row(0).data(),
                             copy.samples.row(0).data() + copy.samples.cols());
  std::vector<std::string> others;
  for (const auto& c : recording.channels) {
    if (c.name != copy.channels[0].name) others.push_back(c.name);
  }
  if (others.empty())
    throw core::InputError(file, "--trigger", name, "a channel other than the only EMG channel");
  select_channels(recording, others, file);
  return values;
}

void require_finite(const core::EmgRecording& recording, const std::string& file) {
  const std::ptrdiff_t n = recording.samples.cols();
  for (int c = 0; c < recording.channel_count(); ++c) {
    const auto row = recording.samples.row(c);
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (std::isfinite(row[i])) continue;
      throw core::InputError(
          file,
          "channel " + recording.channels[std::size_t(c)].name + ", sample " + std::to_string(i) +
              " (t = " + core::format_value(recording.time_offset_s + double(i) / recording.fs_hz) +
              " s)",
          core::format_value(row[i]), "finite samples (or --fill-nan to interpolate gaps)");
    }
  }
}

int check_finite(core::EmgRecording& recording, const std::string& file, bool fill) {
  if (!fill) {
    require_finite(recording, file);
    return 0;
  }
  int filled = 0;
  const std::ptrdiff_t n = recording.samples.cols();
  for (int c = 0; c < recording.channel_count(); ++c) {
    auto row = recording.samples.row(c);
    std::ptrdiff_t first_bad = -1;
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (!std::isfinite(row[i])) {
        first_bad = i;
        break;
      }
    }
    if (first_bad < 0) continue;
    const std::string name = recording.channels[std::size_t(c)].name;
    std::ptrdiff_t previous = -1;
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (std::isfinite(row[i])) {
        if (previous >= 0 && i - previous > 1) {
          for (std::ptrdiff_t k = previous + 1; k < i; ++k) {
            const double w = double(k - previous) / double(i - previous);
            row[k] = (1 - w) * row[previous] + w * row[i];
            ++filled;
          }
        } else if (previous < 0 && i > 0) {
          for (std::ptrdiff_t k = 0; k < i; ++k, ++filled) row[k] = row[i];
        }
        previous = i;
      }
    }
    if (previous < 0) {
      throw core::InputError(file, "channel " + name, "all samples NaN", "some finite samples");
    }
    for (std::ptrdiff_t k = previous + 1; k < n; ++k, ++filled) row[k] = row[previous];
  }
  return filled;
}

void apply_channel_map(core::EmgRecording& recording, const std::vector<double>& positions_svl,
                       std::optional<core::Side> side, const std::string& field) {
  if (!positions_svl.empty() && int(positions_svl.size()) != recording.channel_count()) {
    throw core::InputError(
        "", field, std::to_string(positions_svl.size()) + " positions",
        "one position per channel (" + std::to_string(recording.channel_count()) + " channels)");
  }
  for (std::size_t c = 0; c < recording.channels.size(); ++c) {
    if (!positions_svl.empty()) {
      if (!(positions_svl[c] >= 0) || positions_svl[c] > 2.0) {
        throw core::InputError("", field, core::format_value(positions_svl[c]),
                               "a body position in SVL fractions, 0 to 2");
      }
      recording.channels[c].s_svl = positions_svl[c];
    }
    if (side) recording.channels[c].side = side;
  }
}

void apply_channel_map_file(core::EmgRecording& recording, const std::filesystem::path& path) {
  const auto table = core::load_toml(path);
  const std::string file = path.string();
  const auto* list = table["channel"].as_array();
  if (!list)
    throw core::InputError(file, "channel", "missing", "[[channel]] tables with name, side, s_svl");
  for (const auto& node : *list) {
    const auto* entry = node.as_table();
    if (!entry) throw core::InputError(file, "channel (" + core::where(node) + ")", "", "a table");
    const auto name = (*entry)["name"].value<std::string>();
    if (!name)
      throw core::InputError(file, "channel.name (" + core::where(node) + ")", "",
                             "a channel name");
    auto it = std::find_if(recording.channels.begin(), recording.channels.end(),
                           [&](const core::EmgChannel& c) { return c.name == *name; });
    if (it == recording.channels.end()) {
      throw core::InputError(file, "channel.name (" + core::where(node) + ")", *name,
                             "a channel of the recording");
    }
    if (const auto side = (*entry)["side"].value<std::string>()) {
      const auto parsed = core::parse_side(*side);
      if (!parsed)
        throw core::InputError(file, "channel.side (" + core::where(node) + ")", *side,
                               "left or right");
      it->side = parsed;
    }
    if (const auto s = (*entry)["s_svl"].value<double>()) it->s_svl = *s;
  }
}

std::vector<std::string> split_list(const std::string& text, const std::string& field) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(',', start);
    const std::string item(trim(std::string_view(text).substr(
        start, end == std::string::npos ? std::string::npos : end - start)));
    if (item.empty())
      throw core::InputError("", field, text, "a comma-separated list without empty items");
    items.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return items;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& field) {
  std::vector<double> values;
  for (const auto& item : split_list(text, field)) {
    double v;
    if (!parse_number(item, v) || !std::isfinite(v))
      throw core::InputError("", field, item, "a number");
    values.push_back(v);
  }
  return values;
}

}  // namespace scincus::emg

#include <fmt/format.h>

namespace scincus::emg {

std::string recording_csv_text(const core::EmgRecording& recording) {
  std::string text = "time_s";
  for (const auto& c : recording.channels) text += "," + c.name;
  text += "\n";
  text.reserve(text.size() + std::size_t(recording.samples.size()) * 14);
  auto out = std::back_inserter(text);
  for (std::ptrdiff_t i = 0; i < recording.samples.cols(); ++i) {
    fmt::format_to(out, "{:.10g}", recording.time_offset_s + double(i) / recording.fs_hz);
    for (std::ptrdiff_t c = 0; c < recording.samples.rows(); ++c) {
      fmt::format_to(out, ",{:.7g}", recording.samples(c, i));
    }
    text.push_back('\n');
  }
  return text;
}

}  // namespace scincus::emg
