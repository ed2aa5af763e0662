#pragma once
// What a chart shows, independent of how it is drawn (plot.h renders it as PNG or SVG). One chart
// is exactly one of:
//   - a line plot: numeric x and y, several named series, a legend (e.g. the cumulative "fraction
//     of frames with all joints within D mm" curves of thesis §4.3 eq. 4.5, Fig. 6.x);
//   - a bar chart: one bar per category and series, grouped, optional symmetric error bars
//     (per-joint errors, histograms);
//   - a heatmap: a rows x cols grid of values through the viridis colour map with a colour bar
//     (viewpoint coverage, angle histograms).
// Values are in the caller's units; the axis labels say which. Sizes are pixels of the PNG (the
// SVG uses the same coordinates).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/hand/part_palette.h"

namespace handforge::generator {

using render::Rgb8;

struct Axis {
  Axis(std::string label_ = {}, std::optional<double> min_ = std::nullopt, std::optional<double> max_ = std::nullopt)
      : label(std::move(label_)), min(min_), max(max_) {}
  std::string label;                  // e.g. "error threshold D (mm)"; "" = none
  std::optional<double> min, max;     // fixed range; unset = from the data, widened to round ticks
  // Approximate number of ticks on a numeric axis (nice steps 1, 2, 5 x 10^k are chosen).
  int ticks = 6;
};

struct LineSeries {
  LineSeries() = default;
  LineSeries(std::string name_, std::vector<double> x_, std::vector<double> y_, std::optional<Rgb8> colour_ = std::nullopt)
      : name(std::move(name_)), x(std::move(x_)), y(std::move(y_)), colour(colour_) {}
  std::string name;                   // legend entry; "" = not in the legend
  std::vector<double> x, y;           // equal lengths; a NaN y breaks the line there
  std::optional<Rgb8> colour;         // unset = the next colour of the default palette
  double width_px = 2.0;
  bool markers = false;               // a dot at every point
  bool dashed = false;
};

struct BarSeries {
  BarSeries() = default;
  BarSeries(std::string name_, std::vector<double> values_, std::vector<double> errors_ = {},
            std::optional<Rgb8> colour_ = std::nullopt)
      : name(std::move(name_)), values(std::move(values_)), errors(std::move(errors_)), colour(colour_) {}
  std::string name;                   // legend entry (shown when there are several series)
  std::vector<double> values;         // one per category
  std::vector<double> errors;         // empty, or one symmetric error (e.g. std) per category
  std::optional<Rgb8> colour;
};

struct Heatmap {
  int rows = 0, cols = 0;
  std::vector<double> values;             // rows x cols, row-major; row 0 drawn at the top
  std::vector<std::string> row_labels;    // empty or `rows` labels (left of the grid)
  std::vector<std::string> col_labels;    // empty or `cols` labels (below the grid)
  std::optional<double> min, max;         // colour range; unset = [min(0, data), max(data)]
  std::string colour_label;               // label of the colour bar, e.g. "frames"
  bool annotate = false;                  // print each value in its cell when it fits
};

enum class LegendPosition { kTopRight, kTopLeft, kBottomRight, kBottomLeft, kNone };

struct Chart {
  std::string title;
  Axis x, y;                        // bar charts: x is categorical (the labels below), y the value
  std::vector<LineSeries> lines;
  std::vector<std::string> categories;  // bar charts: one label per category
  std::vector<BarSeries> bars;
  std::optional<Heatmap> heatmap;
  LegendPosition legend = LegendPosition::kTopRight;
  int width_px = 640, height_px = 400;  // >= 160 x 120

  // Throws Error naming the field: exactly one of lines / bars / heatmap; equal series lengths;
  // finite data (NaN y allowed in lines); min < max where both are set; sizes in range.
  void validate() const;
};

// The default series colours (Tableau 10), used in order for series without a colour.
Rgb8 palette_colour(int index);

}  // namespace handforge::generator
