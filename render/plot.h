// Charts drawn with cairo into a PNG or an SVG: line charts (training
// curves), grouped bar charts (metrics), and matrices (confusion matrices),
// each with a title, axis labels, tick labels and, for more than one series,
// a legend. A PlotFigure lays several charts out in a grid under an optional
// title.
#pragma once

#include <cairo.h>

#include <string>
#include <variant>
#include <vector>

namespace motion::render {

struct LineSeries {
  std::string name;
  std::vector<double> x, y;  // same length; a NaN y breaks the line
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> categories;      // along x
  std::vector<std::string> series;          // bars side by side within a category
  std::vector<std::vector<double>> values;  // [series][category]; NaN: no bar
  bool value_labels = true;                 // print each bar's value above it
};

// Cells shaded by their share of the row's total (a confusion matrix's
// recall), with the value printed in each cell.
struct MatrixChart {
  std::string title, x_label, y_label;
  std::vector<std::string> row_labels, column_labels;
  std::vector<std::vector<double>> cells;  // [row][column]
};

using Chart = std::variant<LineChart, BarChart, MatrixChart>;

struct PlotFigure {
  std::string title;
  std::vector<Chart> charts;
  int columns = 0;  // charts per row; 0: all in one row
};

// Throws std::invalid_argument for a figure without charts, a chart with
// nothing to draw (no finite value, mismatched lengths, an empty or ragged
// matrix) naming the chart, and a bad size (canvas.h).
void check_plot(const PlotFigure& figure);
void draw_plot(cairo_t* cr, const PlotFigure& figure, double width, double height);
// The picture's bytes (.png or .svg), or the file (atomic).
std::string render_plot(const PlotFigure& figure, const std::string& format_path, int width, int height);
void write_plot_file(const std::string& path, const PlotFigure& figure, int width, int height);

// Round tick values covering [lo, hi], about `target` of them (1, 2 or 5 times a power of ten apart).
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

}  // namespace motion::render
