#pragma once
// Figures through gnuplot. Each figure is written as three things beside each other: its data
// (<name>.dat, whitespace-separated columns, one block per series), its script (<name>.gp, which a
// user can edit and rerun with `gnuplot <name>.gp` from that folder) and the renderings
// (<name>.png through pngcairo, <name>.svg). The script is the figure's single source: scincus runs
// exactly the file it leaves behind.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/field.hpp"

namespace scincus::report {

enum class SeriesStyle { points, lines, linespoints, errorbars, filled_steps };

struct Series {
  std::string title;  // legend entry; empty: no entry
  std::vector<double> x, y;
  std::vector<double> y_error;        // for errorbars: y ± y_error
  std::vector<double> y_low, y_high;  // for errorbars from y_low to y_high (instead of y_error)
  std::vector<std::string> labels;    // optional text at each point (e.g. "n=12")
  SeriesStyle style = SeriesStyle::linespoints;
  std::string color = "";    // gnuplot colour name or #rrggbb; empty: gnuplot's cycle
  bool second_axis = false;  // plot against y2
  double line_width = 1.5;
};

// An x interval shaded across the panel (e.g. an EMG burst).
struct Shade {
  double x_from = 0.0, x_to = 0.0;
  std::string color = "#f4c7a1";
};

struct Panel {
  std::string title, x_label, y_label, y2_label;
  std::vector<Series> series;
  std::vector<Shade> shades;
  std::optional<std::pair<double, double>> x_range, y_range;
  std::vector<std::string> notes;     // lines under the panel's title (off the data)
  bool key = true;                    // the legend, drawn below the axes (never on the data)
  bool log_x = false, log_y = false;  // logarithmic axes (non-positive values are not drawn)
};

// A space-time image of a field over (s, t).
struct Heatmap {
  const core::Field* field = nullptr;
  std::string title, x_label = "time (s)", y_label = "arc length s from snout (mm)", cb_label;
  double position_scale = 1e3;  // m → mm on the y axis
  bool symmetric = true;        // colour range ±max|value| with a diverging palette
  std::string sign_note = "";   // text under the map; empty: the field's sign convention
};

struct Figure {
  std::string name;                // file stem: letters, digits, '_' and '-'
  std::vector<Panel> panels;       // stacked vertically (multiplot) when more than one
  std::string caption;             // one line of small text above the panels (conventions)
  std::optional<Heatmap> heatmap;  // instead of panels
  int width_px = 900;
  int height_px = 560;  // per panel for stacked panels (capped)
};

struct RenderOptions {
  std::string gnuplot = "gnuplot";  // executable
  bool png = true;
  bool svg = true;
  std::string font = "Sans,11";

  template <class V>
  void visit(V& v) {
    v("gnuplot", gnuplot, "gnuplot executable");
    v("png", png, "render PNG through pngcairo");
    v("svg", svg, "render SVG");
    v("font", font, "font of the renderings");
  }
};

struct FigureFiles {
  std::string name;
  std::filesystem::path data, script, png, svg;
  bool rendered = false;
  std::string message;  // why it was not rendered, when it was not
};

// Writes the data and script of `figure` into `folder` and runs gnuplot there.
FigureFiles render_figure(const std::filesystem::path& folder, const Figure& figure,
                          const RenderOptions& options = {});

// The script text alone (for tests and for a user who wants it without rendering).
std::string gnuplot_script(const Figure& figure, const RenderOptions& options);

// Whether the gnuplot executable can be run.
bool gnuplot_available(const RenderOptions& options = {});

}  // namespace scincus::report
