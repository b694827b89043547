#include "tracking/point_import.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "tracking/csv_text.hpp"
#include "tracking/dlc_hdf5.hpp"

namespace scincus::tracking {
namespace {

// One imported point series: its name and, per frame, x, y and quality.
struct Series {
  std::string name;
  std::vector<double> x, y;
  std::vector<float> quality;
};

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i ? ", " : "") + names[i];
  return text;
}

// Keeps the requested body parts, in the requested order; a name the file lacks is an error.
std::vector<Series> select(std::vector<Series> series, const ImportOptions& options,
                           const std::string& file, const char* what) {
  if (options.body_parts.empty()) return series;
  std::vector<Series> chosen;
  for (const auto& wanted : options.body_parts) {
    auto it = std::find_if(series.begin(), series.end(),
                           [&](const Series& s) { return s.name == wanted; });
    if (it == series.end()) {
      std::vector<std::string> names;
      for (const auto& s : series) names.push_back(s.name);
      throw core::InputError(file, what, wanted, "not in the file; it holds: " + join(names));
    }
    chosen.push_back(*it);
  }
  return chosen;
}

PixelTracks to_tracks(const std::vector<Series>& series, int frames, const char* method) {
  PixelTracks tracks;
  tracks.method = method;
  tracks.resize(frames, int(series.size()));
  for (int m = 0; m < int(series.size()); ++m) {
    for (int f = 0; f < frames; ++f) {
      const double x = series[m].x[f], y = series[m].y[f];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      tracks.x_px(f, m) = x;
      tracks.y_px(f, m) = y;
      tracks.quality(f, m) = series[m].quality[f];
    }
  }
  return tracks;
}

// ---- XMALab and DLTdv: one header row of <name>_cam<j>_<axis>, one row per frame ----------

struct NamedColumn {
  std::string name;
  int camera = 0;
  char axis = 0;  // 'X' or 'Y' (U is read as X, V as Y)
};

bool parse_column_name(std::string_view text, NamedColumn& column) {
  text = trim(text);
  if (text.size() < 8) return false;
  const char axis = text.back();
  if (text[text.size() - 2] != '_') return false;
  char normalized = 0;
  if (axis == 'X' || axis == 'x' || axis == 'U' || axis == 'u') normalized = 'X';
  if (axis == 'Y' || axis == 'y' || axis == 'V' || axis == 'v') normalized = 'Y';
  if (!normalized) return false;
  const std::string_view head = text.substr(0, text.size() - 2);  // <name>_cam<j>
  const std::size_t cam = head.rfind("_cam");
  if (cam == std::string_view::npos || cam == 0) return false;
  int camera = 0;
  if (!parse_int(head.substr(cam + 4), camera) || camera < 1) return false;
  column.name = std::string(head.substr(0, cam));
  column.camera = camera;
  column.axis = normalized;
  return true;
}

struct ColumnTable {
  std::vector<NamedColumn> columns;
  std::vector<std::string> names;  // markers of the chosen camera, in file order
  std::vector<int> x_column, y_column;
  std::set<int> cameras;
};

ColumnTable read_column_header(std::string_view header, int header_line, const std::string& file,
                               const ImportOptions& options, const char* tool) {
  ColumnTable table;
  const auto fields = split_fields(header);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    NamedColumn column;
    if (!parse_column_name(fields[i], column)) {
      throw core::InputError(
          file, fmt::format("line {} column {}", header_line, i + 1), std::string(trim(fields[i])),
          fmt::format("expected a {} column name <marker>_cam<j>_X or _Y{}", tool,
                      options.format == PointFormat::dltdv ? " (or _U, _V)" : ""));
    }
    table.columns.push_back(column);
    table.cameras.insert(column.camera);
  }
  if (!table.cameras.count(options.camera)) {
    std::vector<std::string> cams;
    for (int c : table.cameras) cams.push_back(std::to_string(c));
    throw core::InputError(file, "--camera", std::to_string(options.camera),
                           "the file holds camera(s) " + join(cams));
  }
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    const auto& column = table.columns[i];
    if (column.camera != options.camera) continue;
    auto it = std::find(table.names.begin(), table.names.end(), column.name);
    std::size_t index = std::size_t(it - table.names.begin());
    if (it == table.names.end()) {
      table.names.push_back(column.name);
      table.x_column.push_back(-1);
      table.y_column.push_back(-1);
    }
    int& slot = column.axis == 'X' ? table.x_column[index] : table.y_column[index];
    if (slot >= 0) {
      throw core::InputError(file, fmt::format("line {} column {}", header_line, i + 1),
                             std::string(trim(fields[i])), "repeated column");
    }
    slot = int(i);
  }
  for (std::size_t m = 0; m < table.names.size(); ++m) {
    if (table.x_column[m] < 0 || table.y_column[m] < 0) {
      throw core::InputError(
          file, fmt::format("line {}", header_line), table.names[m],
          fmt::format("marker has only one of its X/Y columns for camera {}", options.camera));
    }
  }
  return table;
}

std::vector<Series> read_column_file(const std::filesystem::path& path,
                                     const ImportOptions& options, int* frame_count,
                                     std::vector<std::string>* names_only) {
  const std::string file = path.string();
  const char* tool = options.format == PointFormat::xmalab ? "XMALab" : "DLTdv";
  const std::string text = core::read_text_file(path);
  TextLines lines(text);
  std::string_view header;
  int header_line = 0;
  if (!lines.next(header, header_line)) {
    throw core::InputError(file, "line 1", "empty file",
                           fmt::format("expected a {} 2D points header", tool));
  }
  const ColumnTable table = read_column_header(header, header_line, file, options, tool);
  if (names_only) {
    *names_only = table.names;
    return {};
  }
  std::vector<Series> series(table.names.size());
  for (std::size_t m = 0; m < series.size(); ++m) series[m].name = table.names[m];

  const bool dltdv = options.format == PointFormat::dltdv;
  const double height = double(options.image_height_px);
  std::string_view line;
  int number = 0;
  int frames = 0;
  while (lines.next(line, number)) {
    const auto fields = split_fields(line);
    if (fields.size() != table.columns.size()) {
      throw core::InputError(file, fmt::format("line {}", number),
                             fmt::format("{} fields", fields.size()),
                             fmt::format("expected {} comma-separated fields, as in the header",
                                         table.columns.size()));
    }
    for (std::size_t m = 0; m < series.size(); ++m) {
      double value[2] = {std::nan(""), std::nan("")};
      const int columns[2] = {table.x_column[m], table.y_column[m]};
      for (int axis = 0; axis < 2; ++axis) {
        const std::string_view field = fields[std::size_t(columns[axis])];
        if (trim(field).empty()) continue;  // empty = missing
        if (!parse_number(field, value[axis])) {
          throw core::InputError(
              file,
              fmt::format("line {} column {} ({})", number, columns[axis] + 1,
                          trim(split_fields(header)[std::size_t(columns[axis])])),
              std::string(trim(field)), "expected a number or NaN");
        }
      }
      double x = value[0], y = value[1];
      if (!std::isfinite(x) || !std::isfinite(y)) x = y = std::nan("");
      if (dltdv && height > 0.0 && std::isfinite(x)) {
        // DLTdv: MATLAB's 1-based pixel centres, origin at the lower left, y up.
        x = x - 1.0;
        y = height - y;
      }
      series[m].x.push_back(x);
      series[m].y.push_back(y);
      series[m].quality.push_back(std::isfinite(x) ? 1.0f : 0.0f);
    }
    ++frames;
  }
  if (frames == 0) {
    throw core::InputError(file, "line 2", "no rows", "expected one row per frame");
  }
  *frame_count = frames;
  return series;
}

// ---- DeepLabCut CSV: header rows scorer / [individuals] / bodyparts / coords --------------

struct DlcColumn {
  std::string individual, bodypart, coord;
};

struct DlcTable {
  int index_columns = 0;
  std::vector<DlcColumn> columns;  // for the data columns after the index
};

// Resolves the columns of one individual into series (x, y, likelihood column indices).
struct DlcSelection {
  std::vector<std::string> names;
  std::vector<int> x, y, likelihood;
  std::string individual;
};

DlcSelection select_dlc_columns(const std::vector<DlcColumn>& columns, const std::string& file,
                                const ImportOptions& options) {
  std::vector<std::string> individuals;
  for (const auto& c : columns) {
    if (std::find(individuals.begin(), individuals.end(), c.individual) == individuals.end())
      individuals.push_back(c.individual);
  }
  DlcSelection selection;
  if (!options.individual.empty()) {
    if (std::find(individuals.begin(), individuals.end(), options.individual) ==
        individuals.end()) {
      throw core::InputError(file, "individual", options.individual,
                             "not in the file; it holds: " + join(individuals));
    }
    selection.individual = options.individual;
  } else if (!individuals.empty()) {
    selection.individual = individuals.front();
  }
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const auto& c = columns[i];
    if (c.individual != selection.individual) continue;
    auto it = std::find(selection.names.begin(), selection.names.end(), c.bodypart);
    const std::size_t index = std::size_t(it - selection.names.begin());
    if (it == selection.names.end()) {
      selection.names.push_back(c.bodypart);
      selection.x.push_back(-1);
      selection.y.push_back(-1);
      selection.likelihood.push_back(-1);
    }
    if (c.coord == "x") selection.x[index] = int(i);
    if (c.coord == "y") selection.y[index] = int(i);
    if (c.coord == "likelihood") selection.likelihood[index] = int(i);
  }
  for (std::size_t m = 0; m < selection.names.size(); ++m) {
    if (selection.x[m] < 0 || selection.y[m] < 0) {
      throw core::InputError(file, "coords", selection.names[m],
                             "body part lacks its x or y column");
    }
  }
  if (selection.names.empty()) {
    throw core::InputError(file, "bodyparts", "none", "expected at least one body part");
  }
  return selection;
}

std::vector<Series> series_from_dlc(const DlcSelection& selection,
                                    const std::vector<std::vector<double>>& rows,
                                    const ImportOptions& options) {
  std::vector<Series> series(selection.names.size());
  for (std::size_t m = 0; m < series.size(); ++m) {
    series[m].name = selection.names[m];
    for (const auto& row : rows) {
      double x = row[std::size_t(selection.x[m])], y = row[std::size_t(selection.y[m])];
      double likelihood = selection.likelihood[m] >= 0 ? row[std::size_t(selection.likelihood[m])]
                                                       : (std::isfinite(x) ? 1.0 : 0.0);
      if (!std::isfinite(likelihood)) likelihood = 0.0;
      likelihood = std::clamp(likelihood, 0.0, 1.0);
      if (!std::isfinite(x) || !std::isfinite(y) || likelihood < options.min_likelihood) {
        x = y = std::nan("");
        likelihood = 0.0;
      }
      series[m].x.push_back(x);
      series[m].y.push_back(y);
      series[m].quality.push_back(float(likelihood));
    }
  }
  return series;
}

std::vector<Series> read_dlc_csv(const std::filesystem::path& path, const ImportOptions& options,
                                 int* frame_count, std::vector<std::string>* names_only) {
  const std::string file = path.string();
  const std::string text = core::read_text_file(path);
  TextLines lines(text);
  std::vector<std::vector<std::string_view>> header;
  std::vector<int> header_lines;
  std::string_view line;
  int number = 0;
  // The header rows are labelled in their first field; the coords row is the last.
  while (lines.next(line, number)) {
    auto fields = split_fields(line);
    const std::string_view label = trim(fields.front());
    if (label != "scorer" && label != "individuals" && label != "bodyparts" && label != "coords") {
      throw core::InputError(
          file, fmt::format("line {}", number), std::string(label),
          "expected a DeepLabCut header row (scorer, [individuals,] bodyparts, coords)");
    }
    header.push_back(std::move(fields));
    header_lines.push_back(number);
    if (label == "coords") break;
  }
  if (header.empty() || trim(header.back().front()) != "coords") {
    throw core::InputError(file, "header", "no coords row",
                           "expected the rows scorer, [individuals,] bodyparts, coords");
  }
  const std::size_t width = header.front().size();
  int bodypart_row = -1, individual_row = -1;
  for (std::size_t r = 0; r < header.size(); ++r) {
    if (header[r].size() != width) {
      throw core::InputError(file, fmt::format("line {}", header_lines[r]),
                             fmt::format("{} fields", header[r].size()),
                             fmt::format("expected {} fields, as in the scorer row", width));
    }
    const auto label = trim(header[r].front());
    if (label == "bodyparts") bodypart_row = int(r);
    if (label == "individuals") individual_row = int(r);
  }
  if (bodypart_row < 0) {
    throw core::InputError(file, "header", "no bodyparts row",
                           "expected the rows scorer, [individuals,] bodyparts, coords");
  }
  // Index columns: those whose coords entry is not x, y or likelihood (frame number or the
  // labeled-data image path, one to three columns).
  const auto& coords = header.back();
  std::size_t index_columns = 0;
  while (index_columns < width) {
    const auto c = trim(coords[index_columns]);
    if (c == "x" || c == "y" || c == "likelihood") break;
    ++index_columns;
  }
  if (index_columns == 0) index_columns = 1;
  std::vector<DlcColumn> columns;
  for (std::size_t i = index_columns; i < width; ++i) {
    DlcColumn column;
    column.bodypart = std::string(trim(header[std::size_t(bodypart_row)][i]));
    column.coord = std::string(trim(coords[i]));
    if (individual_row >= 0)
      column.individual = std::string(trim(header[std::size_t(individual_row)][i]));
    if (column.coord != "x" && column.coord != "y" && column.coord != "likelihood") {
      throw core::InputError(file, fmt::format("line {} column {}", header_lines.back(), i + 1),
                             column.coord, "expected x, y or likelihood");
    }
    columns.push_back(std::move(column));
  }
  const DlcSelection selection = select_dlc_columns(columns, file, options);
  if (names_only) {
    *names_only = selection.names;
    return {};
  }
  std::vector<std::vector<double>> rows;
  while (lines.next(line, number)) {
    const auto fields = split_fields(line);
    if (fields.size() != width) {
      throw core::InputError(
          file, fmt::format("line {}", number), fmt::format("{} fields", fields.size()),
          fmt::format("expected {} comma-separated fields, as in the header", width));
    }
    std::vector<double> row(width - index_columns);
    for (std::size_t i = index_columns; i < width; ++i) {
      double& value = row[i - index_columns];
      if (trim(fields[i]).empty()) {
        value = std::nan("");
      } else if (!parse_number(fields[i], value)) {
        throw core::InputError(file, fmt::format("line {} column {}", number, i + 1),
                               std::string(trim(fields[i])), "expected a number or NaN");
      }
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) {
    throw core::InputError(file, fmt::format("line {}", number + 1), "no rows",
                           "expected one row per frame after the header");
  }
  *frame_count = int(rows.size());
  return series_from_dlc(selection, rows, options);
}

bool is_hdf5(const std::filesystem::path& path) {
  auto extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension == ".h5" || extension == ".hdf5" || extension == ".hdf";
}

std::vector<Series> read_dlc_hdf5(const std::filesystem::path& path, const ImportOptions& options,
                                  int* frame_count, std::vector<std::string>* names_only) {
  const DlcTableData data = read_dlc_hdf5_table(path);
  std::vector<DlcColumn> columns;
  for (const auto& c : data.columns) columns.push_back({c.individual, c.bodypart, c.coord});
  const DlcSelection selection = select_dlc_columns(columns, path.string(), options);
  if (names_only) {
    *names_only = selection.names;
    return {};
  }
  *frame_count = int(data.rows.size());
  return series_from_dlc(selection, data.rows, options);
}

std::vector<Series> read_any(const std::filesystem::path& path, const ImportOptions& options,
                             int* frames, std::vector<std::string>* names_only) {
  if (options.camera < 1) {
    throw core::InputError("", "--camera", std::to_string(options.camera), "must be >= 1");
  }
  if (!(options.min_likelihood >= 0.0 && options.min_likelihood <= 1.0)) {
    throw core::InputError("", "min_likelihood", core::format_value(options.min_likelihood),
                           "must be in [0, 1]");
  }
  switch (options.format) {
    case PointFormat::xmalab:
    case PointFormat::dltdv:
      return read_column_file(path, options, frames, names_only);
    case PointFormat::dlc:
      return is_hdf5(path) ? read_dlc_hdf5(path, options, frames, names_only)
                           : read_dlc_csv(path, options, frames, names_only);
  }
  return {};
}

}  // namespace

std::string_view to_string(PointFormat format) {
  switch (format) {
    case PointFormat::xmalab:
      return "xmalab";
    case PointFormat::dltdv:
      return "dltdv";
    case PointFormat::dlc:
      return "dlc";
  }
  return "unknown";
}

bool parse(std::string_view text, PointFormat& format) {
  if (text == "xmalab")
    format = PointFormat::xmalab;
  else if (text == "dltdv")
    format = PointFormat::dltdv;
  else if (text == "dlc")
    format = PointFormat::dlc;
  else
    return false;
  return true;
}

std::vector<std::string> list_point_names(const std::filesystem::path& path,
                                          const ImportOptions& options) {
  std::vector<std::string> names;
  int frames = 0;
  read_any(path, options, &frames, &names);
  return names;
}

PixelTracks import_points(const std::filesystem::path& path, const ImportOptions& options) {
  int frames = 0;
  auto series = read_any(path, options, &frames, nullptr);
  const char* what = options.format == PointFormat::dlc ? "body part" : "marker";
  series = select(std::move(series), options, path.string(), what);
  return to_tracks(series, frames, std::string(to_string(options.format)).c_str());
}

}  // namespace scincus::tracking
