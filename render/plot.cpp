#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "render/canvas.h"
#include "render/colour.h"

namespace motion::render {
namespace {

constexpr const char* kFont = "DejaVu Sans";
constexpr Colour kAxis{90, 90, 90};
constexpr Colour kGrid{225, 225, 225};

void set_colour(cairo_t* cr, const Colour& c) { cairo_set_source_rgb(cr, c.red(), c.green(), c.blue()); }

void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// Text anchored at (x, y): ax 0 left, 0.5 centre, 1 right; ay 0 top, 0.5 middle, 1 bottom (of the
// capital letters); rotated by `angle` about the anchor.
void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay, double angle = 0) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double cap = 0.75 * fe.ascent;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -ax * e.x_advance, (1 - ay) * cap);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

std::string format_tick(double v, double step) {
  char buf[64];
  if (v == 0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e5 || a < 1e-4) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
  }
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string format_value(double v) {
  char buf[64];
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e5 || a < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else if (a >= 100) {
    std::snprintf(buf, sizeof buf, "%.1f", v);
  } else if (a >= 1) {
    std::snprintf(buf, sizeof buf, "%.2f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.3f", v);
  }
  return buf;
}

struct Range {
  double lo = 1e300, hi = -1e300;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

struct Rect {
  double x, y, w, h;
};

// Ticks and the axis range they span (the data range widened to the outer ticks).
struct Axis {
  std::vector<double> ticks;
  double lo, hi;
  double step() const { return ticks.size() > 1 ? ticks[1] - ticks[0] : 1; }
};

Axis make_axis(Range r, int target) {
  if (r.empty()) r = {0, 1};
  if (r.lo == 0 && r.hi == 0) r = {0, 1};
  if (r.hi - r.lo < 1e-12 * std::max(1.0, std::fabs(r.hi))) {
    const double pad = r.hi == 0 ? 1 : 0.1 * std::fabs(r.hi);
    r.lo -= pad;
    r.hi += pad;
  }
  Axis a;
  a.ticks = nice_ticks(r.lo, r.hi, target);
  a.lo = std::min(r.lo, a.ticks.front());
  a.hi = std::max(r.hi, a.ticks.back());
  return a;
}

// Title on top, y label rotated at the left; returns the plot area.
Rect frame_chart(cairo_t* cr, const Rect& cell, const std::string& title, const std::string& x_label,
                 const std::string& y_label, double left_pad, double bottom_pad) {
  set_colour(cr, colours::kText);
  double top = cell.y + 6;
  if (!title.empty()) {
    double size = 13;
    font(cr, size, true);
    while (size > 8 && text_width(cr, title) > cell.w - 8) font(cr, size -= 0.5, true);
    std::string shown = title;
    while (shown.size() > 4 && text_width(cr, shown) > cell.w - 8) shown = shown.substr(0, shown.size() - 4) + "...";
    text(cr, shown, cell.x + cell.w / 2, cell.y + 6, 0.5, 0);
    top += 20;
  }
  if (!y_label.empty()) {
    font(cr, 11);
    text(cr, y_label, cell.x + 6, cell.y + cell.h / 2, 0.5, 0, -std::numbers::pi / 2);
  }
  const double left = cell.x + left_pad + (y_label.empty() ? 0 : 16);
  const double bottom = cell.y + cell.h - bottom_pad - (x_label.empty() ? 0 : 16);
  if (!x_label.empty()) {
    font(cr, 11);
    text(cr, x_label, (left + cell.x + cell.w - 10) / 2, cell.y + cell.h - 6, 0.5, 1);
  }
  return {left, top + 4, std::max(1.0, cell.x + cell.w - 12 - left), std::max(1.0, bottom - top - 4)};
}

double y_tick_width(cairo_t* cr, const Axis& a) {
  font(cr, 10);
  double w = 0;
  for (double t : a.ticks) w = std::max(w, text_width(cr, format_tick(t, a.step())));
  return w;
}

void draw_y_axis(cairo_t* cr, const Rect& area, const Axis& a) {
  font(cr, 10);
  for (double t : a.ticks) {
    const double y = area.y + area.h - (t - a.lo) / (a.hi - a.lo) * area.h;
    set_colour(cr, kGrid);
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, area.x, y);
    cairo_line_to(cr, area.x + area.w, y);
    cairo_stroke(cr);
    set_colour(cr, kAxis);
    text(cr, format_tick(t, a.step()), area.x - 4, y, 1, 0.5);
  }
}

void draw_box(cairo_t* cr, const Rect& area) {
  set_colour(cr, kAxis);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_stroke(cr);
}

void draw_legend(cairo_t* cr, const Rect& area, const std::vector<std::string>& names, bool bars) {
  if (names.size() < 2) return;
  font(cr, 10);
  double w = 0;
  for (const auto& n : names) w = std::max(w, text_width(cr, n));
  const double row = 14, box_w = w + 34, box_h = row * static_cast<double>(names.size()) + 6;
  const double x = area.x + area.w - box_w - 6, y = area.y + 6;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, x, y, box_w, box_h);
  cairo_fill_preserve(cr);
  set_colour(cr, kGrid);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double cy = y + 3 + row * (static_cast<double>(i) + 0.5);
    set_colour(cr, colours::kSeries[i % colours::kSeries.size()]);
    if (bars) {
      cairo_rectangle(cr, x + 6, cy - 4, 16, 8);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 2);
      cairo_move_to(cr, x + 6, cy);
      cairo_line_to(cr, x + 22, cy);
      cairo_stroke(cr);
    }
    set_colour(cr, colours::kText);
    text(cr, names[i], x + 28, cy, 0, 0.5);
  }
}

void draw_line_chart(cairo_t* cr, const Rect& cell, const LineChart& c) {
  Range xr, yr;
  for (const auto& s : c.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      xr.add(s.x[i]);
      yr.add(s.y[i]);
    }
  }
  const Axis xa = make_axis(xr, 6);
  const Axis ya = make_axis(yr, 5);
  const Rect area = frame_chart(cr, cell, c.title, c.x_label, c.y_label, y_tick_width(cr, ya) + 10, 18);
  draw_y_axis(cr, area, ya);
  font(cr, 10);
  for (double t : xa.ticks) {
    const double x = area.x + (t - xa.lo) / (xa.hi - xa.lo) * area.w;
    set_colour(cr, kGrid);
    cairo_move_to(cr, x, area.y);
    cairo_line_to(cr, x, area.y + area.h);
    cairo_stroke(cr);
    set_colour(cr, kAxis);
    text(cr, format_tick(t, xa.step()), x, area.y + area.h + 4, 0.5, 0);
  }
  cairo_save(cr);
  cairo_rectangle(cr, area.x, area.y, area.w, area.h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  std::vector<std::string> names;
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const LineSeries& s = c.series[k];
    names.push_back(s.name);
    set_colour(cr, colours::kSeries[k % colours::kSeries.size()]);
    cairo_set_line_width(cr, 1.6);
    bool drawing = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.x[i])) {
        drawing = false;
        continue;
      }
      const double x = area.x + (s.x[i] - xa.lo) / (xa.hi - xa.lo) * area.w;
      const double y = area.y + area.h - (s.y[i] - ya.lo) / (ya.hi - ya.lo) * area.h;
      if (drawing) {
        cairo_line_to(cr, x, y);
      } else {
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x, y);  // a lone point still shows (round cap)
      }
      drawing = true;
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
  draw_box(cr, area);
  draw_legend(cr, area, names, false);
}

void draw_bar_chart(cairo_t* cr, const Rect& cell, const BarChart& c) {
  Range yr;
  yr.add(0);
  for (const auto& s : c.values)
    for (double v : s) yr.add(v);
  if (c.value_labels && !yr.empty()) yr.add(yr.hi + 0.08 * (yr.hi - yr.lo));  // room for the labels
  const Axis ya = make_axis(yr, 5);
  const Rect area = frame_chart(cr, cell, c.title, "", c.y_label, y_tick_width(cr, ya) + 10, 18);
  draw_y_axis(cr, area, ya);
  const auto y_of = [&](double v) { return area.y + area.h - (v - ya.lo) / (ya.hi - ya.lo) * area.h; };
  const double n_cat = static_cast<double>(c.categories.size());
  const double n_ser = static_cast<double>(c.series.size());
  const double group_w = area.w / n_cat;
  const double bar_w = group_w * 0.7 / n_ser;
  for (std::size_t j = 0; j < c.categories.size(); ++j) {
    const double gx = area.x + group_w * static_cast<double>(j);
    for (std::size_t k = 0; k < c.series.size(); ++k) {
      const double v = c.values[k][j];
      if (!std::isfinite(v)) continue;
      const double x = gx + group_w * 0.15 + bar_w * static_cast<double>(k);
      const double y0 = y_of(0), y1 = y_of(v);
      // One series: a colour per category (the category labels say what they are).
      const std::size_t colour = c.series.size() == 1 ? j : k;
      set_colour(cr, colours::kSeries[colour % colours::kSeries.size()]);
      cairo_rectangle(cr, x, std::min(y0, y1), bar_w, std::fabs(y1 - y0));
      cairo_fill(cr);
      if (c.value_labels) {
        set_colour(cr, colours::kText);
        font(cr, 9);
        text(cr, format_value(v), x + bar_w / 2, v >= 0 ? y1 - 2 : y1 + 2, 0.5, v >= 0 ? 1 : 0);
      }
    }
    set_colour(cr, colours::kText);
    font(cr, 10);
    text(cr, c.categories[j], gx + group_w / 2, area.y + area.h + 4, 0.5, 0);
  }
  draw_box(cr, area);
  draw_legend(cr, area, c.series, true);
}

void draw_matrix_chart(cairo_t* cr, const Rect& cell, const MatrixChart& c) {
  font(cr, 10);
  double label_w = 0;
  for (const auto& l : c.row_labels) label_w = std::max(label_w, text_width(cr, l));
  const Rect area = frame_chart(cr, cell, c.title, "", c.y_label, label_w + 10, 34);
  const double rows = static_cast<double>(c.cells.size()), cols = static_cast<double>(c.cells[0].size());
  const double side = std::min(area.w / cols, area.h / rows);
  const double x0 = area.x + (area.w - side * cols) / 2, y0 = area.y;
  const Colour hi = colours::kSeries[0];
  for (std::size_t r = 0; r < c.cells.size(); ++r) {
    double total = 0;
    for (double v : c.cells[r])
      if (std::isfinite(v)) total += v;
    for (std::size_t k = 0; k < c.cells[r].size(); ++k) {
      const double v = c.cells[r][k];
      const double share = total > 0 && std::isfinite(v) ? v / total : 0;
      const double x = x0 + side * static_cast<double>(k), y = y0 + side * static_cast<double>(r);
      cairo_set_source_rgb(cr, 1 - share * (1 - hi.red()), 1 - share * (1 - hi.green()), 1 - share * (1 - hi.blue()));
      cairo_rectangle(cr, x, y, side, side);
      cairo_fill_preserve(cr);
      set_colour(cr, kGrid);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      if (share > 0.55) {
        cairo_set_source_rgb(cr, 1, 1, 1);
      } else {
        set_colour(cr, colours::kText);
      }
      font(cr, std::clamp(side * 0.28, 8.0, 16.0));
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", v);
      text(cr, std::isfinite(v) ? buf : "-", x + side / 2, y + side / 2, 0.5, 0.5);
    }
  }
  set_colour(cr, colours::kText);
  font(cr, 10);
  for (std::size_t r = 0; r < c.row_labels.size(); ++r)
    text(cr, c.row_labels[r], x0 - 4, y0 + side * (static_cast<double>(r) + 0.5), 1, 0.5);
  for (std::size_t k = 0; k < c.column_labels.size(); ++k)
    text(cr, c.column_labels[k], x0 + side * (static_cast<double>(k) + 0.5), y0 + side * rows + 4, 0.5, 0);
  if (!c.x_label.empty()) {
    font(cr, 11);
    text(cr, c.x_label, x0 + side * cols / 2, y0 + side * rows + 20, 0.5, 0);
  }
}

std::string chart_title(const Chart& chart) {
  return std::visit([](const auto& c) { return c.title.empty() ? std::string("untitled chart") : c.title; }, chart);
}

void check_chart(const Chart& chart) {
  const std::string name = "chart '" + chart_title(chart) + "'";
  if (const auto* l = std::get_if<LineChart>(&chart)) {
    if (l->series.empty()) throw std::invalid_argument(name + " has no series");
    bool any = false;
    for (const auto& s : l->series) {
      if (s.x.size() != s.y.size())
        throw std::invalid_argument(name + ": series '" + s.name + "' has " + std::to_string(s.x.size()) + " x and " +
                                    std::to_string(s.y.size()) + " y values");
      for (std::size_t i = 0; i < s.x.size(); ++i) any = any || (std::isfinite(s.x[i]) && std::isfinite(s.y[i]));
    }
    if (!any) throw std::invalid_argument(name + " has no finite point to draw");
  } else if (const auto* b = std::get_if<BarChart>(&chart)) {
    if (b->categories.empty() || b->series.empty()) throw std::invalid_argument(name + " has no bars");
    if (b->values.size() != b->series.size()) throw std::invalid_argument(name + ": one value row per series needed");
    for (const auto& row : b->values)
      if (row.size() != b->categories.size()) throw std::invalid_argument(name + ": one value per category needed");
  } else if (const auto* m = std::get_if<MatrixChart>(&chart)) {
    if (m->cells.empty() || m->cells[0].empty()) throw std::invalid_argument(name + " is an empty matrix");
    for (const auto& row : m->cells)
      if (row.size() != m->cells[0].size()) throw std::invalid_argument(name + " is a ragged matrix");
    if (m->row_labels.size() != m->cells.size() || m->column_labels.size() != m->cells[0].size())
      throw std::invalid_argument(name + ": one label per row and per column needed");
  }
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi <= lo || target < 1) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = std::floor(lo / step + 1e-9) * step;
  for (double t = first; t <= hi + step * (1 - 1e-9) && ticks.size() < 100; t += step) {
    ticks.push_back(std::fabs(t) < step * 1e-9 ? 0.0 : t);
    if (t >= hi - step * 1e-9) break;
  }
  return ticks;
}

void check_plot(const PlotFigure& figure) {
  if (figure.charts.empty()) throw std::invalid_argument("plot: no chart to draw");
  if (figure.columns < 0) throw std::invalid_argument("plot: columns must be >= 0");
  for (const Chart& c : figure.charts) check_chart(c);
}

void draw_plot(cairo_t* cr, const PlotFigure& figure, double width, double height) {
  check_plot(figure);
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, width, height);
  cairo_fill(cr);
  double top = 0;
  if (!figure.title.empty()) {
    set_colour(cr, colours::kText);
    font(cr, 15, true);
    text(cr, figure.title, width / 2, 8, 0.5, 0);
    top = 30;
  }
  const int n = static_cast<int>(figure.charts.size());
  const int cols = figure.columns > 0 ? std::min(figure.columns, n) : n;
  const int rows = (n + cols - 1) / cols;
  const double cw = width / cols, ch = (height - top) / rows;
  for (int i = 0; i < n; ++i) {
    const Rect cell{cw * (i % cols), top + ch * (i / cols), cw, ch};
    std::visit(
        [&](const auto& c) {
          using T = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<T, LineChart>) draw_line_chart(cr, cell, c);
          if constexpr (std::is_same_v<T, BarChart>) draw_bar_chart(cr, cell, c);
          if constexpr (std::is_same_v<T, MatrixChart>) draw_matrix_chart(cr, cell, c);
        },
        figure.charts[static_cast<std::size_t>(i)]);
  }
  cairo_restore(cr);
}

std::string render_plot(const PlotFigure& figure, const std::string& format_path, int width, int height) {
  const ImageFormat format = image_format_of(format_path);
  if (format == ImageFormat::kGif)
    throw std::invalid_argument("'" + format_path + "': plots are written as .png or .svg, not .gif");
  check_image_size(width, height, "plot size");
  if (width < 120 || height < 80)
    throw std::invalid_argument("plot size: at least 120 x 80 pixels, not " + std::to_string(width) + " x " +
                                std::to_string(height));
  check_plot(figure);
  Canvas canvas(format, width, height);
  draw_plot(canvas.context(), figure, width, height);
  return canvas.finish();
}

void write_plot_file(const std::string& path, const PlotFigure& figure, int width, int height) {
  write_picture_file(path, render_plot(figure, path, width, height));
}

}  // namespace motion::render
