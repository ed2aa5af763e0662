#pragma once
// Lays a Chart out as a Drawing: margins from the measured tick and axis labels, round ticks,
// grid lines, the data (lines clipped to the plot area, grouped bars with error bars, heatmap cells
// with a colour bar), the legend and the title. Both the PNG and the SVG of a chart come from this
// one layout.
#include <opencv2/core.hpp>

#include "generator/report/axis_ticks.h"
#include "generator/report/chart.h"
#include "generator/report/drawing.h"

namespace handforge::generator {

// Where the data goes in the image.
struct ChartGeometry {
  cv::Rect2d plot;        // plot area, px (x, y of the top-left corner; pixel centres at integers)
  AxisTicks x, y;         // numeric ranges and ticks. Bar charts: x spans [-0.5, n - 0.5] so that
                          // category i is centred at x = i; heatmaps: x in [0, cols], y in [0, rows]
                          // with row 0 at the top (y = rows - 0.5 is the centre of row 0's cells)
  // Pixel position of data point (x, y): linear in both axes, y up.
  cv::Point2d to_pixel(double x, double y) const;
};

// Throws Error (Chart::validate) on an invalid chart.
ChartGeometry chart_geometry(const Chart& chart);
Drawing layout_chart(const Chart& chart);

// The viridis colour of t in [0, 1] (clamped): the heatmap colour map (OpenCV's COLORMAP_VIRIDIS).
Rgb8 viridis(double t);

}  // namespace handforge::generator
