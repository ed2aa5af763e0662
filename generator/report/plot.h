#pragma once
// The project's plotting library, for reports (dataset stats, evaluation, annotation): describe a
// chart (chart.h), then render it as an RGB image, write it as a PNG (OpenImageIO, atomic), or as
// standalone SVG text for embedding in HTML. Output is deterministic: the same chart gives the same
// PNG bytes and the same SVG text on every run.
//
//   Chart c;
//   c.title = "Fraction of frames within D";
//   c.x = {"D (mm)", 0.0, 80.0};
//   c.y = {"fraction of frames", 0.0, 1.0};
//   c.lines.push_back({"LRF", thresholds_mm, fractions});   // thesis §4.3 eq. 4.5
//   c.legend = LegendPosition::kBottomRight;
//   render_png(c, "out/fraction_within.png");
//   const std::string svg = to_svg(c);
#include <opencv2/core.hpp>
#include <string>

#include "generator/report/chart.h"

namespace handforge::generator {

// chart.height_px x chart.width_px, channel order R, G, B. Throws Error on an invalid chart.
cv::Mat3b render_image(const Chart& chart);
// render_image written as an 8-bit RGB PNG at `path` (atomic: path.tmp, then rename).
void render_png(const Chart& chart, const std::string& path);
// The chart as a standalone SVG 1.1 document (its title as the <title>).
std::string to_svg(const Chart& chart);
// to_svg written to `path` (atomic).
void write_svg(const Chart& chart, const std::string& path);

}  // namespace handforge::generator
