#include "generator/report/chart_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace handforge::generator {

namespace {

constexpr Rgb8 kInk{40, 40, 40};         // axes, labels
constexpr Rgb8 kGrid{228, 228, 228};     // grid lines
constexpr Rgb8 kFrame{120, 120, 120};    // plot frame, legend outline
constexpr Rgb8 kWhite{255, 255, 255};

// Font sizes (cap heights, px) and spacings of a chart, scaled with its size so that a larger
// chart is a magnified one rather than a sparser one.
struct Metrics {
  double scale, tick_text, label_text, title_text, pad, gap, tick_length;
  explicit Metrics(const Chart& c) {
    scale = std::clamp(std::min(c.width_px / 640.0, c.height_px / 400.0), 0.75, 3.0);
    tick_text = 8.0 * scale;
    label_text = 9.0 * scale;
    title_text = 11.0 * scale;
    pad = 8.0 * scale;
    gap = 5.0 * scale;
    tick_length = 4.0 * scale;
  }
};

enum class Kind { kLines, kBars, kHeatmap };

Kind kind_of(const Chart& c) {
  return !c.lines.empty() ? Kind::kLines : !c.bars.empty() ? Kind::kBars : Kind::kHeatmap;
}

AxisTicks numeric_axis(const Axis& axis, double data_lo, double data_hi) {
  if (!(data_lo <= data_hi)) data_lo = 0.0, data_hi = 1.0;  // no finite data at all
  const double lo = axis.min.value_or(data_lo), hi = axis.max.value_or(data_hi);
  AxisTicks t = nice_ticks(std::min(lo, hi), std::max(lo, hi), axis.ticks, false);
  if (!axis.min || !axis.max) {
    // Widen only the free ends to the enclosing round ticks.
    const AxisTicks wide = nice_ticks(std::min(lo, hi), std::max(lo, hi), axis.ticks, true);
    t = nice_ticks(axis.min ? *axis.min : wide.min, axis.max ? *axis.max : wide.max, axis.ticks, false);
  }
  return t;
}

// Value range of the data of each kind.
void data_range(const Chart& c, double& x_lo, double& x_hi, double& y_lo, double& y_hi) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  x_lo = y_lo = inf;
  x_hi = y_hi = -inf;
  for (const LineSeries& l : c.lines)
    for (size_t i = 0; i < l.x.size(); ++i) {
      x_lo = std::min(x_lo, l.x[i]);
      x_hi = std::max(x_hi, l.x[i]);
      if (std::isnan(l.y[i])) continue;
      y_lo = std::min(y_lo, l.y[i]);
      y_hi = std::max(y_hi, l.y[i]);
    }
  if (!c.bars.empty()) {
    y_lo = y_hi = 0.0;  // bars grow from zero
    for (const BarSeries& b : c.bars)
      for (size_t i = 0; i < b.values.size(); ++i) {
        const double e = b.errors.empty() ? 0.0 : b.errors[i];
        y_lo = std::min(y_lo, b.values[i] - e);
        y_hi = std::max(y_hi, b.values[i] + e);
      }
  }
}

std::vector<std::string> tick_labels(const AxisTicks& t) {
  std::vector<std::string> out;
  for (double v : t.values) out.push_back(format_tick(v, t.step));
  return out;
}

double max_width(const std::vector<std::string>& labels, double size) {
  double w = 0.0;
  for (const std::string& s : labels) w = std::max(w, text_extent(s, size).width);
  return w;
}

// Category labels below a bar chart or heatmap: horizontal when they fit their slot, else turned
// and thinned to every k-th label so that neighbours do not overlap.
struct CategoryLabels {
  bool vertical = false;
  int every = 1;
  double extent = 0.0;  // px taken below the axis
};

CategoryLabels fit_categories(const std::vector<std::string>& labels, double slot, const Metrics& m) {
  CategoryLabels c;
  if (labels.empty()) return c;
  const double widest = max_width(labels, m.tick_text);
  if (widest + m.gap <= slot) {
    c.extent = m.tick_text;
    return c;
  }
  c.vertical = true;
  c.every = std::max(1, static_cast<int>(std::ceil((m.tick_text + m.gap) / std::max(slot, 1e-6))));
  c.extent = widest;
  return c;
}

void add_line(Drawing& d, cv::Point2d a, cv::Point2d b, Rgb8 colour, double width = 1.0) {
  d.items.push_back(Polyline{{a, b}, colour, width, false});
}

void add_text(Drawing& d, cv::Point2d at, std::string text, double size, HAlign h, VAlign v,
              bool vertical = false, Rgb8 colour = kInk) {
  d.items.push_back(Text{at, std::move(text), size, colour, h, v, vertical});
}

// Liang-Barsky: clips segment a-b to rectangle r; false when nothing is left.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, const cv::Rect2d& r) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - r.x, r.x + r.width - a.x, a.y - r.y, r.y + r.height - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const cv::Point2d a0 = a;
  a = a0 + cv::Point2d(dx, dy) * t0;
  b = a0 + cv::Point2d(dx, dy) * t1;
  return true;
}

// The visible pieces of a series: NaN values break it, the plot rectangle clips it.
std::vector<std::vector<cv::Point2d>> series_pieces(const LineSeries& l, const ChartGeometry& g) {
  std::vector<std::vector<cv::Point2d>> pieces;
  std::vector<cv::Point2d> current;
  auto flush = [&] {
    if (current.size() >= 2) pieces.push_back(current);
    current.clear();
  };
  for (size_t i = 1; i < l.x.size(); ++i) {
    if (std::isnan(l.y[i - 1]) || std::isnan(l.y[i])) {
      flush();
      continue;
    }
    cv::Point2d a = g.to_pixel(l.x[i - 1], l.y[i - 1]), b = g.to_pixel(l.x[i], l.y[i]);
    const cv::Point2d a0 = a;
    if (!clip_segment(a, b, g.plot)) {
      flush();
      continue;
    }
    if (current.empty() || a != a0) {
      flush();
      current.push_back(a);
    }
    current.push_back(b);
    if (b != g.to_pixel(l.x[i], l.y[i])) flush();
  }
  flush();
  return pieces;
}

struct LegendEntry {
  std::string name;
  Rgb8 colour;
  bool dashed = false;
  bool swatch_is_box = false;  // bars: a filled box instead of a line
};

void add_legend(Drawing& d, const std::vector<LegendEntry>& entries, LegendPosition where,
                const cv::Rect2d& plot, const Metrics& m) {
  if (entries.empty() || where == LegendPosition::kNone) return;
  const double row = m.tick_text + m.gap + 1.0, swatch = 18.0 * m.scale;
  double text_w = 0.0;
  for (const LegendEntry& e : entries) text_w = std::max(text_w, text_extent(e.name, m.tick_text).width);
  const double w = m.gap * 3 + swatch + text_w, h = m.gap * 2 + row * entries.size() - m.gap + 1.0;
  const bool right = where == LegendPosition::kTopRight || where == LegendPosition::kBottomRight;
  const bool top = where == LegendPosition::kTopRight || where == LegendPosition::kTopLeft;
  const double x = right ? plot.x + plot.width - m.pad - w : plot.x + m.pad;
  const double y = top ? plot.y + m.pad : plot.y + plot.height - m.pad - h;
  d.items.push_back(FilledRect{{x, y, w, h}, kWhite, true, kFrame});
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + m.gap + row * i + m.tick_text / 2.0;
    const double sx = x + m.gap;
    if (e.swatch_is_box)
      d.items.push_back(FilledRect{{sx, cy - m.tick_text / 2.0, swatch, m.tick_text}, e.colour, false, {}});
    else
      d.items.push_back(Polyline{{{sx, cy}, {sx + swatch, cy}}, e.colour, 2.0 * m.scale, e.dashed});
    add_text(d, {sx + swatch + m.gap, cy}, e.name, m.tick_text, HAlign::kLeft, VAlign::kMiddle);
  }
}

// Shortest readable form of a heatmap value: integers as integers, else 3 significant digits.
std::string format_value(double v) {
  char buffer[64];
  if (std::abs(v - std::round(v)) < 1e-9 && std::abs(v) < 1e15)
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
  else
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

double luminance(Rgb8 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// Colour range of a heatmap: [min(0, data), max(data)] unless fixed.
void heatmap_range(const Heatmap& h, double& lo, double& hi) {
  lo = std::min(0.0, *std::min_element(h.values.begin(), h.values.end()));
  hi = *std::max_element(h.values.begin(), h.values.end());
  if (h.min) lo = *h.min;
  if (h.max) hi = *h.max;
  if (!(hi > lo)) hi = lo + 1.0;
}

// Everything about the frame of the chart that both chart_geometry() and layout_chart() need.
struct Frame {
  ChartGeometry g;
  Metrics m;
  Kind kind;
  std::vector<std::string> y_labels;  // tick labels (numeric) or row labels (heatmap), bottom to top
  std::vector<double> y_label_at;     // their y values
  std::vector<std::string> x_labels;
  std::vector<double> x_label_at;
  CategoryLabels x_fit;               // categorical x labels
  AxisTicks colour_ticks;             // heatmap colour bar
  double colour_lo = 0.0, colour_hi = 1.0;
  cv::Rect2d colour_bar;
};

Frame make_frame(const Chart& c) {
  c.validate();
  Frame f{ChartGeometry{}, Metrics(c), kind_of(c), {}, {}, {}, {}, {}, {}, 0.0, 1.0, {}};
  const Metrics& m = f.m;
  ChartGeometry& g = f.g;
  double x_lo, x_hi, y_lo, y_hi;
  data_range(c, x_lo, x_hi, y_lo, y_hi);

  // y axis: ticks first, because their labels' width sets the left margin.
  std::vector<std::string> categories_x;
  if (f.kind == Kind::kHeatmap) {
    const Heatmap& h = *c.heatmap;
    g.y = AxisTicks{0.0, double(h.rows), 1.0, {}};
    g.x = AxisTicks{0.0, double(h.cols), 1.0, {}};
    for (int r = 0; r < h.rows && !h.row_labels.empty(); ++r) {
      f.y_labels.push_back(h.row_labels[r]);
      f.y_label_at.push_back(h.rows - r - 0.5);
    }
    categories_x = h.col_labels;
    for (int k = 0; k < int(categories_x.size()); ++k) f.x_label_at.push_back(k + 0.5);
    heatmap_range(h, f.colour_lo, f.colour_hi);
    f.colour_ticks = nice_ticks(f.colour_lo, f.colour_hi, 5, false);
  } else {
    g.y = numeric_axis(c.y, y_lo, y_hi);
    f.y_labels = tick_labels(g.y);
    f.y_label_at = g.y.values;
    if (f.kind == Kind::kBars) {
      const double n = static_cast<double>(c.categories.size());
      g.x = AxisTicks{-0.5, n - 0.5, 1.0, {}};
      categories_x = c.categories;
      for (int k = 0; k < int(n); ++k) f.x_label_at.push_back(k);
    } else {
      g.x = numeric_axis(c.x, x_lo, x_hi);
      f.x_labels = tick_labels(g.x);
      f.x_label_at = g.x.values;
    }
  }

  const double left = m.pad + (c.y.label.empty() ? 0.0 : m.label_text + m.gap) +
                      max_width(f.y_labels, m.tick_text) + m.gap + m.tick_length;
  double right = m.pad;
  if (f.kind == Kind::kLines && !f.x_labels.empty())
    right = std::max(right, text_extent(f.x_labels.back(), m.tick_text).width / 2.0 + 2.0);
  if (f.kind == Kind::kHeatmap) {
    double bar_labels = max_width(tick_labels(f.colour_ticks), m.tick_text);
    right += 2 * m.gap + 14.0 * m.scale + m.tick_length + m.gap + bar_labels +
             (c.heatmap->colour_label.empty() ? 0.0 : m.gap + m.label_text);
  }
  const double top = m.pad + (c.title.empty() ? 0.0 : m.title_text + m.pad);
  const double plot_w = std::max(10.0, c.width_px - left - right);

  // x labels: numeric ticks are horizontal; categories turn when they do not fit their slot.
  double x_extent = m.tick_text;
  if (!categories_x.empty()) {
    const double slot = plot_w / (g.x.max - g.x.min);
    f.x_fit = fit_categories(categories_x, slot, m);
    x_extent = f.x_fit.extent;
    f.x_labels = categories_x;
  } else if (f.kind != Kind::kLines) {
    x_extent = 0.0;
  }
  const double bottom = m.pad + (c.x.label.empty() ? 0.0 : m.label_text + m.gap) + x_extent + m.gap + m.tick_length;
  const double plot_h = std::max(10.0, c.height_px - top - bottom);
  g.plot = cv::Rect2d(left, top, plot_w, plot_h);
  if (f.kind == Kind::kHeatmap) {
    const double bx = g.plot.x + g.plot.width + 2 * m.gap;
    f.colour_bar = cv::Rect2d(bx, g.plot.y, 14.0 * m.scale, g.plot.height);
  }
  return f;
}

void draw_axes(Drawing& d, const Chart& c, const Frame& f) {
  const ChartGeometry& g = f.g;
  const Metrics& m = f.m;
  const double x0 = g.plot.x, x1 = g.plot.x + g.plot.width, y0 = g.plot.y, y1 = g.plot.y + g.plot.height;
  // Grid lines under the data.
  if (f.kind != Kind::kHeatmap) {
    for (double v : g.y.values) add_line(d, {x0, g.to_pixel(0, v).y}, {x1, g.to_pixel(0, v).y}, kGrid);
    if (f.kind == Kind::kLines)
      for (double v : g.x.values) add_line(d, {g.to_pixel(v, 0).x, y0}, {g.to_pixel(v, 0).x, y1}, kGrid);
  }
  // y tick labels.
  for (size_t i = 0; i < f.y_labels.size(); ++i) {
    const double y = g.to_pixel(0, f.y_label_at[i]).y;
    add_line(d, {x0 - m.tick_length, y}, {x0, y}, kFrame);
    add_text(d, {x0 - m.tick_length - m.gap, y}, f.y_labels[i], m.tick_text, HAlign::kRight, VAlign::kMiddle);
  }
  // x tick labels.
  for (size_t i = 0; i < f.x_labels.size(); ++i) {
    const double x = g.to_pixel(f.x_label_at[i], 0).x;
    add_line(d, {x, y1}, {x, y1 + m.tick_length}, kFrame);
    if (f.x_fit.vertical) {
      if (i % f.x_fit.every != 0) continue;
      add_text(d, {x, y1 + m.tick_length + m.gap}, f.x_labels[i], m.tick_text, HAlign::kRight, VAlign::kMiddle, true);
    } else {
      add_text(d, {x, y1 + m.tick_length + m.gap}, f.x_labels[i], m.tick_text, HAlign::kCentre, VAlign::kTop);
    }
  }
  // Axis labels and title.
  if (!c.x.label.empty())
    add_text(d, {x0 + g.plot.width / 2.0, c.height_px - m.pad}, c.x.label, m.label_text, HAlign::kCentre, VAlign::kBottom);
  if (!c.y.label.empty())
    add_text(d, {m.pad, y0 + g.plot.height / 2.0}, c.y.label, m.label_text, HAlign::kCentre, VAlign::kTop, true);
  if (!c.title.empty())
    add_text(d, {c.width_px / 2.0, m.pad}, c.title, m.title_text, HAlign::kCentre, VAlign::kTop);
}

void draw_frame(Drawing& d, const cv::Rect2d& r) {
  const cv::Point2d a(r.x, r.y), b(r.x + r.width, r.y), c(r.x + r.width, r.y + r.height), e(r.x, r.y + r.height);
  d.items.push_back(Polyline{{a, b, c, e, a}, kFrame, 1.0, false});
}

void draw_lines(Drawing& d, const Chart& c, const Frame& f) {
  std::vector<LegendEntry> legend;
  for (size_t s = 0; s < c.lines.size(); ++s) {
    const LineSeries& l = c.lines[s];
    const Rgb8 colour = l.colour.value_or(palette_colour(static_cast<int>(s)));
    const double width = l.width_px * f.m.scale;
    for (auto& piece : series_pieces(l, f.g)) d.items.push_back(Polyline{std::move(piece), colour, width, l.dashed});
    if (l.markers)
      for (size_t i = 0; i < l.x.size(); ++i) {
        if (std::isnan(l.y[i])) continue;
        const cv::Point2d p = f.g.to_pixel(l.x[i], l.y[i]);
        if (f.g.plot.contains(p) || p.x == f.g.plot.x + f.g.plot.width || p.y == f.g.plot.y + f.g.plot.height)
          d.items.push_back(Dot{p, 1.5 * width, colour});
      }
    if (!l.name.empty()) legend.push_back({l.name, colour, l.dashed, false});
  }
  draw_frame(d, f.g.plot);
  add_legend(d, legend, c.legend, f.g.plot, f.m);
}

void draw_bars(Drawing& d, const Chart& c, const Frame& f) {
  const ChartGeometry& g = f.g;
  const double slot = g.to_pixel(1, 0).x - g.to_pixel(0, 0).x;
  const int k = static_cast<int>(c.bars.size());
  const double group = 0.8 * slot, bar = group / k;
  const double zero_y = g.to_pixel(0, std::clamp(0.0, g.y.min, g.y.max)).y;
  std::vector<LegendEntry> legend;
  for (int s = 0; s < k; ++s) {
    const BarSeries& b = c.bars[s];
    const Rgb8 colour = b.colour.value_or(palette_colour(s));
    for (size_t i = 0; i < b.values.size(); ++i) {
      const double x = g.to_pixel(double(i), 0).x - group / 2.0 + s * bar;
      const double y = g.to_pixel(0, std::clamp(b.values[i], g.y.min, g.y.max)).y;
      const double top = std::min(y, zero_y), height = std::abs(zero_y - y);
      if (height > 0.0) d.items.push_back(FilledRect{{x, top, std::max(1.0, bar - 1.0), height}, colour, false, {}});
      if (!b.errors.empty() && b.errors[i] > 0.0) {
        const double cx = x + bar / 2.0, cap = std::max(2.0, bar / 4.0);
        const double lo = g.to_pixel(0, std::max(g.y.min, b.values[i] - b.errors[i])).y;
        const double hi = g.to_pixel(0, std::min(g.y.max, b.values[i] + b.errors[i])).y;
        add_line(d, {cx, lo}, {cx, hi}, kInk);
        add_line(d, {cx - cap, lo}, {cx + cap, lo}, kInk);
        add_line(d, {cx - cap, hi}, {cx + cap, hi}, kInk);
      }
    }
    if (!b.name.empty()) legend.push_back({b.name, colour, false, true});
  }
  if (g.y.min < 0.0 && g.y.max > 0.0) add_line(d, {g.plot.x, zero_y}, {g.plot.x + g.plot.width, zero_y}, kFrame);
  draw_frame(d, g.plot);
  if (legend.size() > 1) add_legend(d, legend, c.legend, g.plot, f.m);
}

void draw_heatmap(Drawing& d, const Chart& c, const Frame& f) {
  const Heatmap& h = *c.heatmap;
  const ChartGeometry& g = f.g;
  const Metrics& m = f.m;
  const double cw = g.plot.width / h.cols, ch = g.plot.height / h.rows;
  const double span = f.colour_hi - f.colour_lo;
  // Annotate only when every value fits its cell.
  double widest = 0.0;
  const double text = std::min(m.tick_text, ch * 0.45);
  if (h.annotate)
    for (double v : h.values) widest = std::max(widest, text_extent(format_value(v), text).width);
  const bool annotate = h.annotate && text >= 5.0 && widest + 2.0 <= cw;
  for (int r = 0; r < h.rows; ++r)
    for (int k = 0; k < h.cols; ++k) {
      const double v = h.values[size_t(r) * h.cols + k];
      const Rgb8 colour = viridis((v - f.colour_lo) / span);
      const cv::Rect2d cell(g.plot.x + k * cw, g.plot.y + r * ch, cw, ch);
      d.items.push_back(FilledRect{cell, colour, false, {}});
      if (annotate)
        add_text(d, {cell.x + cw / 2.0, cell.y + ch / 2.0}, format_value(v), text, HAlign::kCentre, VAlign::kMiddle,
                 false, luminance(colour) > 140.0 ? Rgb8{0, 0, 0} : kWhite);
    }
  draw_frame(d, g.plot);
  // Colour bar: 64 steps of the map, ticks and label on its right.
  const cv::Rect2d& bar = f.colour_bar;
  constexpr int kSteps = 64;
  for (int i = 0; i < kSteps; ++i) {
    const double y = bar.y + bar.height * (kSteps - 1 - i) / kSteps;
    d.items.push_back(FilledRect{{bar.x, y, bar.width, bar.height / kSteps + 0.5}, viridis((i + 0.5) / kSteps), false, {}});
  }
  draw_frame(d, bar);
  double labels_w = 0.0;
  for (double v : f.colour_ticks.values) {
    const double y = bar.y + bar.height * (1.0 - (v - f.colour_lo) / span);
    add_line(d, {bar.x + bar.width, y}, {bar.x + bar.width + m.tick_length, y}, kFrame);
    const std::string label = format_tick(v, f.colour_ticks.step);
    labels_w = std::max(labels_w, text_extent(label, m.tick_text).width);
    add_text(d, {bar.x + bar.width + m.tick_length + m.gap, y}, label, m.tick_text, HAlign::kLeft, VAlign::kMiddle);
  }
  if (!h.colour_label.empty())
    add_text(d, {bar.x + bar.width + m.tick_length + 2 * m.gap + labels_w, bar.y + bar.height / 2.0}, h.colour_label,
             m.label_text, HAlign::kCentre, VAlign::kTop, true);
}

}  // namespace

cv::Point2d ChartGeometry::to_pixel(double xv, double yv) const {
  return {plot.x + (xv - x.min) / (x.max - x.min) * plot.width,
          plot.y + plot.height - (yv - y.min) / (y.max - y.min) * plot.height};
}

ChartGeometry chart_geometry(const Chart& chart) { return make_frame(chart).g; }

Drawing layout_chart(const Chart& chart) {
  const Frame f = make_frame(chart);
  Drawing d;
  d.width = chart.width_px;
  d.height = chart.height_px;
  draw_axes(d, chart, f);
  switch (f.kind) {
    case Kind::kLines: draw_lines(d, chart, f); break;
    case Kind::kBars: draw_bars(d, chart, f); break;
    case Kind::kHeatmap: draw_heatmap(d, chart, f); break;
  }
  return d;
}

Rgb8 viridis(double t) {
  static const cv::Mat3b lookup = [] {
    cv::Mat1b ramp(1, 256);
    for (int i = 0; i < 256; ++i) ramp(0, i) = static_cast<uint8_t>(i);
    cv::Mat3b bgr;
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_VIRIDIS);
    return bgr;
  }();
  const int i = static_cast<int>(std::lround(std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 255.0));
  const cv::Vec3b c = lookup(0, i);
  return {c[2], c[1], c[0]};
}

}  // namespace handforge::generator
