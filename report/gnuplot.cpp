#include "report/gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/atomic_output.hpp"
#include "core/error.hpp"

namespace scincus::report {
namespace {

// A gnuplot double-quoted string (the terminals run noenhanced, so only quotes, backslashes and
// newlines need escaping). Not named "quoted": for a non-const std::string argument, ADL would
// pick std::quoted's non-const overload over it, which leaves a newline raw and breaks the script.
std::string gnuplot_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string number(double value) {
  return std::isfinite(value) ? fmt::format("{:.9g}", value) : std::string("NaN");
}

void check_name(const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok) throw core::InputError("", "figure name", name, "letters, digits, '_' and '-'");
}

const char* style_text(SeriesStyle style) {
  switch (style) {
    case SeriesStyle::points:
      return "points pt 7 ps 1.2";
    case SeriesStyle::lines:
      return "lines";
    case SeriesStyle::linespoints:
      return "linespoints pt 7 ps 1.0";
    case SeriesStyle::errorbars:
      return "yerrorbars pt 7 ps 1.2";
    case SeriesStyle::filled_steps:
      return "filledcurves y1=0";
  }
  return "lines";
}

struct Blocks {
  std::ostringstream data;
  int count = 0;
  int add_series(const Series& series) {
    if (count) data << "\n\n";
    data << "# " << (series.title.empty() ? "series" : series.title) << "\n";
    for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
      data << number(series.x[i]) << ' ' << number(series.y[i]);
      if (!series.y_low.empty()) {
        data << ' ' << number(i < series.y_low.size() ? series.y_low[i] : series.y[i]) << ' '
             << number(i < series.y_high.size() ? series.y_high[i] : series.y[i]);
      } else if (!series.y_error.empty()) {
        data << ' ' << number(i < series.y_error.size() ? series.y_error[i] : 0.0);
      }
      data << '\n';
    }
    return count++;
  }
};

bool has_points(const Series& series) {
  for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i) {
    if (std::isfinite(series.x[i]) && std::isfinite(series.y[i])) return true;
  }
  return false;
}

// A round tick step (1, 2 or 5 × 10^k) giving at most `most` intervals over `extent`.
double tick_step(double extent, int most) {
  const double raw = extent / most;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

// The y extent of the series on one axis, error bars included; nullopt when none is finite.
std::optional<std::pair<double, double>> y_extent(const Panel& panel, bool second_axis) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& s : panel.series) {
    if (s.second_axis != second_axis) continue;
    for (std::size_t i = 0; i < s.y.size(); ++i) {
      const double e = i < s.y_error.size() && std::isfinite(s.y_error[i]) ? s.y_error[i] : 0.0;
      if (!std::isfinite(s.y[i])) continue;
      low = std::min(low, s.y[i] - e);
      high = std::max(high, s.y[i] + e);
      if (i < s.y_low.size() && std::isfinite(s.y_low[i])) low = std::min(low, s.y_low[i]);
      if (i < s.y_high.size() && std::isfinite(s.y_high[i])) high = std::max(high, s.y_high[i]);
    }
  }
  if (!(high > low)) return std::nullopt;
  return std::make_pair(low, high);
}

// Ticks a reader can read on a short stacked panel: at most `most` intervals (gnuplot's own
// choice gives 8-10 overlapping labels on a 200-px axis).
void readable_ticks(std::ostringstream& gp, const char* axis, const Panel& panel, bool second,
                    int most) {
  const auto range = !second && panel.y_range ? panel.y_range : y_extent(panel, second);
  if (!range || (!second && panel.log_y)) return;
  gp << "  set " << axis << " " << number(tick_step(range->second - range->first, most)) << "\n";
}

// The panel's title with its notes as further lines: above the axes, never on the data. (Pass
// the result on as a temporary or a const string: a non-const std::string lvalue binds better to
// std::quoted's non-const overload, found by ADL, than to gnuplot_string() above, and std::quoted
// leaves the newline raw.)
std::string title_with_notes(const Panel& panel) {
  std::string title = panel.title;
  for (const auto& note : panel.notes) title += (title.empty() ? "" : "\n") + note;
  return title;
}

void panel_script(std::ostringstream& gp, const Panel& panel, const std::string& data_file,
                  Blocks& blocks, int panel_count) {
  gp << "  reset\n";
  gp << "  set grid lc rgb '#dddddd'\n";
  gp << "  set title " << gnuplot_string(title_with_notes(panel)) << "\n";
  gp << "  set xlabel " << gnuplot_string(panel.x_label) << "\n";
  gp << "  set ylabel " << gnuplot_string(panel.y_label) << "\n";
  // Below the axes, so that no legend covers a point; autoscaled axes get a margin, so that no
  // point sits on the frame and no point label is cut at the edge.
  // gnuplot 5.4 leaves too little bottom margin for a legend below the axes and draws it over the
  // x label: the margin is set for the label and the legend's rows (at most two entries a row).
  const auto entries = std::count_if(panel.series.begin(), panel.series.end(),
                                     [](const Series& s) { return !s.title.empty(); });
  if (panel.key && entries > 0) {
    gp << "  set key outside below center horizontal maxcols 2 box\n  set bmargin "
       << 3 + 2 * ((entries + 1) / 2) << "\n";
  } else {
    gp << "  unset key\n";
  }
  const bool marks = std::any_of(panel.series.begin(), panel.series.end(), [](const Series& s) {
    return s.style != SeriesStyle::lines && s.style != SeriesStyle::filled_steps;
  });
  if (marks) gp << "  set offsets graph 0.06, graph 0.06, graph 0.05, graph 0.05\n";
  const bool second = std::any_of(panel.series.begin(), panel.series.end(),
                                  [](const Series& s) { return s.second_axis; });
  const int most_intervals = panel_count > 2 ? 4 : 8;
  if (second) {
    gp << "  set y2label " << gnuplot_string(panel.y2_label) << "\n";
    readable_ticks(gp, "y2tics", panel, true, most_intervals);
  }
  if (second || panel_count > 2) readable_ticks(gp, "ytics", panel, false, most_intervals);
  if (second) gp << "  set ytics nomirror\n";
  if (panel.log_x) gp << "  set logscale x\n  set format x '%g'\n";
  if (panel.log_y) gp << "  set logscale y\n  set format y '%g'\n";
  if (panel.x_range) {
    gp << "  set xrange [" << number(panel.x_range->first) << ":" << number(panel.x_range->second)
       << "]\n";
  }
  if (panel.y_range) {
    gp << "  set yrange [" << number(panel.y_range->first) << ":" << number(panel.y_range->second)
       << "]\n";
  }
  int object = 1;
  for (const auto& shade : panel.shades) {
    gp << "  set object " << object++ << " rect from " << number(shade.x_from) << ", graph 0 to "
       << number(shade.x_to) << ", graph 1 fc rgb " << gnuplot_string(shade.color)
       << " fs solid 0.6 noborder behind\n";
  }
  int label = 1;
  std::vector<std::string> plots;
  for (const auto& series : panel.series) {
    if (!has_points(series)) continue;
    const int index = blocks.add_series(series);
    std::string columns = series.style != SeriesStyle::errorbars ? "1:2"
                          : series.y_low.empty()                 ? "1:2:3"
                                                                 : "1:2:3:4";
    std::string item =
        fmt::format("{} index {} using {} with {} lw {}", gnuplot_string(data_file), index, columns,
                    style_text(series.style), number(series.line_width));
    if (!series.color.empty()) item += " lc rgb " + gnuplot_string(series.color);
    if (series.style == SeriesStyle::filled_steps) item += " fs transparent solid 0.35 noborder";
    if (series.second_axis) item += " axes x1y2";
    item += series.title.empty() ? " notitle" : " title " + gnuplot_string(series.title);
    plots.push_back(item);
    if (!series.labels.empty()) {
      for (std::size_t i = 0; i < series.labels.size() && i < series.x.size(); ++i) {
        if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) continue;
        gp << "  set label " << label++ << " " << gnuplot_string(series.labels[i]) << " at first "
           << number(series.x[i]) << (series.second_axis ? ", second " : ", first ")
           << number(series.y[i]) << " offset 0.8, 0.8 font ',8'\n";
      }
    }
  }
  if (plots.empty()) {
    gp << "  set label " << label << " 'no data' at graph 0.45, graph 0.5\n";
    if (!panel.x_range) gp << "  set xrange [0:1]\n";
    if (!panel.y_range) gp << "  set yrange [0:1]\n";
    gp << "  plot NaN notitle\n";
    return;
  }
  gp << "  plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) gp << (i ? ", \\\n       " : "") << plots[i];
  gp << "\n";
}

void heatmap_data(std::ostringstream& data, const Heatmap& map) {
  const core::Field& field = *map.field;
  // At most ~400 time rows: a figure cannot show more, and the files stay small.
  const int rows = field.time_count();
  const int stride = std::max(1, rows / 400);
  for (int i = 0; i < rows; i += stride) {
    for (int j = 0; j < field.position_count(); ++j) {
      data << number(field.times_s[std::size_t(i)]) << ' '
           << number(field.positions_s_m[std::size_t(j)] * map.position_scale) << ' '
           << number(field.values(i, j)) << '\n';
    }
    data << '\n';
  }
}

void heatmap_script(std::ostringstream& gp, const Heatmap& map, const std::string& data_file) {
  const core::Field& field = *map.field;
  double extent = 0.0;
  for (Eigen::Index k = 0; k < field.values.size(); ++k) {
    const double v = field.values.data()[k];
    if (std::isfinite(v)) extent = std::max(extent, std::abs(v));
  }
  if (!(extent > 0.0)) extent = 1.0;
  gp << "  reset\n";
  gp << "  set title " << gnuplot_string(map.title) << "\n";
  gp << "  set xlabel " << gnuplot_string(map.x_label) << "\n";
  gp << "  set ylabel " << gnuplot_string(map.y_label) << "\n";
  gp << "  set cblabel " << gnuplot_string(map.cb_label) << "\n";
  gp << "  set view map\n  set pm3d map corners2color c1\n  unset key\n  set yrange [*:*] "
        "reverse\n";
  if (map.symmetric) {
    gp << "  set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n";
    gp << "  set cbrange [" << number(-extent) << ":" << number(extent) << "]\n";
  } else {
    gp << "  set palette rgbformulae 33,13,10\n";
  }
  const std::string& sign = map.sign_note.empty() ? field.sign_convention : map.sign_note;
  if (!sign.empty()) {
    gp << "  set label 1 " << gnuplot_string(sign) << " at screen 0.02, screen 0.02 font ',8'\n";
  }
  gp << "  splot " << gnuplot_string(data_file) << " using 1:2:3 with pm3d notitle\n";
}

}  // namespace

std::string gnuplot_script(const Figure& figure, const RenderOptions& options) {
  check_name(figure.name);
  const std::string data_file = figure.name + ".dat";
  const int panels = figure.heatmap ? 1 : std::max<int>(1, int(figure.panels.size()));
  const int height =
      panels == 1 ? figure.height_px : std::min(1800, figure.height_px * panels / 2 + 120);
  std::ostringstream body;
  Blocks blocks;
  if (figure.heatmap) {
    heatmap_script(body, *figure.heatmap, data_file);
  } else {
    // A caption is the multiplot's title, which gnuplot keeps clear of the panels.
    const bool multiplot = panels > 1 || !figure.caption.empty();
    if (multiplot) {
      body << "  set multiplot layout " << panels << ",1";
      if (!figure.caption.empty())
        body << " title " << gnuplot_string(figure.caption) << " font ',9'";
      body << "\n";
    }
    for (const auto& panel : figure.panels) {
      panel_script(body, panel, data_file, blocks, panels);
    }
    if (multiplot) body << "  unset multiplot\n";
  }
  std::ostringstream gp;
  gp << "# " << figure.name << ": written by scincus. Edit and rerun from this folder:\n"
     << "#   gnuplot " << figure.name << ".gp\n"
     << "# Data: " << data_file << " (one block per series, select with 'index').\n"
     << "set encoding utf8\n";
  std::vector<std::pair<std::string, std::string>> outputs;
  if (options.png) {
    outputs.emplace_back(fmt::format("pngcairo size {},{} noenhanced font {}", figure.width_px,
                                     height, gnuplot_string(options.font)),
                         figure.name + ".png");
  }
  if (options.svg) {
    outputs.emplace_back(fmt::format("svg size {},{} noenhanced font {} background '#ffffff'",
                                     figure.width_px, height, gnuplot_string(options.font)),
                         figure.name + ".svg");
  }
  for (const auto& [terminal, file] : outputs) {
    gp << "set terminal " << terminal << "\nset output " << gnuplot_string(file) << "\n"
       << body.str() << "set output\n";
  }
  return gp.str();
}

namespace {
std::string figure_data(const Figure& figure) {
  std::ostringstream data;
  if (figure.heatmap) {
    heatmap_data(data, *figure.heatmap);
    return data.str();
  }
  // Same block order as the script: replay the panels.
  Blocks blocks;
  std::ostringstream ignored;
  for (const auto& panel : figure.panels) panel_script(ignored, panel, "", blocks, 1);
  return blocks.data.str();
}
}  // namespace

bool gnuplot_available(const RenderOptions& options) {
  const std::string command = shell_quoted(options.gnuplot) + " --version >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

FigureFiles render_figure(const std::filesystem::path& folder_in, const Figure& figure,
                          const RenderOptions& options) {
  check_name(figure.name);
  if (figure.heatmap && !figure.heatmap->field) {
    throw core::InputError("", "figure " + figure.name, "no field", "a field for the heatmap");
  }
  std::filesystem::create_directories(folder_in);
  // Absolute, since gnuplot runs after a cd into the folder.
  const std::filesystem::path folder = std::filesystem::absolute(folder_in);
  FigureFiles files;
  files.name = figure.name;
  files.data = folder / (figure.name + ".dat");
  files.script = folder / (figure.name + ".gp");
  files.png = folder / (figure.name + ".png");
  files.svg = folder / (figure.name + ".svg");
  core::write_text_file(files.data, figure_data(figure));
  core::write_text_file(files.script, gnuplot_script(figure, options));
  const auto log = folder / (figure.name + ".log");
  const std::string command =
      "cd " + shell_quoted(folder.string()) + " && " + shell_quoted(options.gnuplot) + " " +
      shell_quoted(figure.name + ".gp") + " >" + shell_quoted(log.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  std::string output;
  {
    std::ifstream stream(log);
    std::ostringstream text;
    text << stream.rdbuf();
    output = text.str();
  }
  std::error_code ec;
  std::filesystem::remove(log, ec);
  auto good = [](const std::filesystem::path& path) {
    std::error_code error;
    return std::filesystem::exists(path, error) && std::filesystem::file_size(path, error) > 0;
  };
  files.rendered =
      status == 0 && (!options.png || good(files.png)) && (!options.svg || good(files.svg));
  if (!files.rendered) {
    files.message = "gnuplot failed (exit status " + std::to_string(status) + ")";
    if (!output.empty()) {
      const auto line_end = output.find('\n');
      files.message += ": " + output.substr(0, std::min<std::size_t>(line_end, 300));
    }
  }
  return files;
}

}  // namespace scincus::report
