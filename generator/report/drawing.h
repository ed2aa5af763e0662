#pragma once
// A chart laid out as a flat list of vector primitives in pixel coordinates (x right, y down,
// origin at the top-left corner of the image, pixel centres at integer coordinates), painted in
// list order. chart_layout.h produces it; raster_canvas.h paints it with OpenCV, svg_canvas.h writes
// it as SVG, so the PNG and the SVG of a chart show the same geometry.
#include <opencv2/core.hpp>
#include <string>
#include <variant>
#include <vector>

#include "render/hand/part_palette.h"

namespace handforge::generator {

using render::Rgb8;

struct Polyline {
  std::vector<cv::Point2d> points;  // px, at least 2
  Rgb8 colour{0, 0, 0};
  double width_px = 1.0;
  bool dashed = false;
};

struct FilledRect {
  cv::Rect2d rect;                  // px: x, y of the top-left corner, width, height
  Rgb8 fill{0, 0, 0};
  bool outline = false;             // a 1 px outline in outline_colour
  Rgb8 outline_colour{0, 0, 0};
};

struct Dot {
  cv::Point2d centre;               // px
  double radius_px = 3.0;
  Rgb8 colour{0, 0, 0};
};

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

struct Text {
  cv::Point2d anchor;               // px; the text box is placed against it by halign / valign
  std::string text;                 // printable ASCII (the raster font has no other glyphs)
  double size_px = 12.0;            // height of a capital letter, px
  Rgb8 colour{0, 0, 0};
  HAlign halign = HAlign::kLeft;
  VAlign valign = VAlign::kBottom;
  bool vertical = false;            // turned 90 deg counter-clockwise (reads bottom to top)
};

using Primitive = std::variant<Polyline, FilledRect, Dot, Text>;

struct Drawing {
  int width = 640, height = 400;    // px
  Rgb8 background{255, 255, 255};
  std::vector<Primitive> items;     // painted first to last
};

// Width and cap height (px) of `text` at `size_px` in the raster font, which the layout uses to
// place labels (the SVG text is anchored the same way, so small font differences do not shift it).
cv::Size2d text_extent(const std::string& text, double size_px);

}  // namespace handforge::generator
