#include "generator/report/raster_canvas.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace handforge::generator {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kShift = 4;  // sub-pixel bits: lines and dots land where the layout put them
constexpr double kSubpixel = 1 << kShift;

double font_scale(double size_px) {
  // Hershey simplex capitals are 21 units high at scale 1 (cv::getTextSize("H") = 21 px + rounding).
  static const double cap_height_at_1 = [] {
    int baseline = 0;
    return static_cast<double>(cv::getTextSize("H", kFont, 1.0, 1, &baseline).height);
  }();
  return size_px / cap_height_at_1;
}

cv::Scalar scalar(Rgb8 c) { return {double(c.r), double(c.g), double(c.b)}; }

cv::Point fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kSubpixel)), static_cast<int>(std::lround(p.y * kSubpixel))};
}

int thickness(double width_px) { return std::max(1, static_cast<int>(std::lround(width_px))); }

// Dashes of 6 px with gaps of 4 px (scaled with the line width) along the polyline.
std::vector<std::pair<cv::Point2d, cv::Point2d>> dashes(const std::vector<cv::Point2d>& points, double width) {
  const double on = 6.0 * std::max(1.0, width / 2.0), off = 4.0 * std::max(1.0, width / 2.0);
  std::vector<std::pair<cv::Point2d, cv::Point2d>> out;
  double phase = 0.0;  // distance into the current on+off period
  for (size_t i = 1; i < points.size(); ++i) {
    const cv::Point2d a = points[i - 1], d = points[i] - points[i - 1];
    const double length = std::hypot(d.x, d.y);
    double s = 0.0;
    while (s < length) {
      const bool drawing = phase < on;
      const double run = std::min(length - s, drawing ? on - phase : on + off - phase);
      if (drawing && length > 0) out.push_back({a + d * (s / length), a + d * ((s + run) / length)});
      s += run;
      phase = std::fmod(phase + run, on + off);
    }
  }
  return out;
}

void paint(cv::Mat3b& image, const Polyline& p) {
  const int t = thickness(p.width_px);
  if (p.dashed) {
    for (const auto& [a, b] : dashes(p.points, p.width_px))
      cv::line(image, fixed(a), fixed(b), scalar(p.colour), t, cv::LINE_AA, kShift);
    return;
  }
  std::vector<cv::Point> pts;
  pts.reserve(p.points.size());
  for (const cv::Point2d& q : p.points) pts.push_back(fixed(q));
  cv::polylines(image, pts, false, scalar(p.colour), t, cv::LINE_AA, kShift);
}

// Pixel edges of a rectangle: rounded, so that adjacent cells tile without gaps or overlaps.
cv::Rect pixel_rect(const cv::Rect2d& r) {
  const int x0 = static_cast<int>(std::lround(r.x)), y0 = static_cast<int>(std::lround(r.y));
  const int x1 = static_cast<int>(std::lround(r.x + r.width)), y1 = static_cast<int>(std::lround(r.y + r.height));
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

void paint(cv::Mat3b& image, const FilledRect& r) {
  const cv::Rect px = pixel_rect(r.rect) & cv::Rect(0, 0, image.cols, image.rows);
  if (px.area() == 0) return;
  image(px).setTo(cv::Vec3b(r.fill.r, r.fill.g, r.fill.b));
  if (r.outline) cv::rectangle(image, px, scalar(r.outline_colour), 1, cv::LINE_8);
}

void paint(cv::Mat3b& image, const Dot& d) {
  cv::circle(image, fixed(d.centre), static_cast<int>(std::lround(d.radius_px * kSubpixel)), scalar(d.colour),
             cv::FILLED, cv::LINE_AA, kShift);
}

// Text is drawn white-on-black into a coverage mask, turned if vertical, then blended in its colour:
// one path for both orientations, and antialiased edges over any background.
void paint(cv::Mat3b& image, const Text& t) {
  if (t.text.empty()) return;
  const double scale = font_scale(t.size_px);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(t.text, kFont, scale, 1, &baseline);
  const int pad = 2;
  cv::Mat1b mask = cv::Mat1b::zeros(size.height + baseline + 2 * pad, size.width + 2 * pad);
  cv::putText(mask, t.text, {pad, pad + size.height}, kFont, scale, cv::Scalar(255), 1, cv::LINE_AA);
  // Where the anchor sits in the (unturned) mask: the cap-height box [pad, pad + height] is what
  // the layout measured (text_extent), the descender hangs below it.
  double ax = t.halign == HAlign::kLeft ? pad : t.halign == HAlign::kCentre ? pad + size.width / 2.0 : pad + size.width;
  double ay = t.valign == VAlign::kTop ? pad : t.valign == VAlign::kMiddle ? pad + size.height / 2.0 : pad + size.height;
  if (t.vertical) {
    cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
    // (x, y) of the unturned mask maps to (y, W - 1 - x) in the turned one.
    const double old_ax = ax;
    ax = ay;
    ay = (mask.rows - 1) - old_ax;
  }
  const int x0 = static_cast<int>(std::lround(t.anchor.x - ax)), y0 = static_cast<int>(std::lround(t.anchor.y - ay));
  for (int v = 0; v < mask.rows; ++v) {
    const int y = y0 + v;
    if (y < 0 || y >= image.rows) continue;
    for (int u = 0; u < mask.cols; ++u) {
      const int x = x0 + u;
      const int a = mask(v, u);
      if (a == 0 || x < 0 || x >= image.cols) continue;
      cv::Vec3b& px = image(y, x);
      const int colour[3] = {t.colour.r, t.colour.g, t.colour.b};
      for (int c = 0; c < 3; ++c) px[c] = static_cast<uint8_t>((px[c] * (255 - a) + colour[c] * a + 127) / 255);
    }
  }
}

}  // namespace

cv::Size2d text_extent(const std::string& text, double size_px) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, font_scale(size_px), 1, &baseline);
  return {static_cast<double>(s.width), static_cast<double>(s.height)};
}

cv::Mat3b rasterize(const Drawing& drawing) {
  cv::Mat3b image(drawing.height, drawing.width,
                  cv::Vec3b(drawing.background.r, drawing.background.g, drawing.background.b));
  for (const Primitive& item : drawing.items) std::visit([&](const auto& p) { paint(image, p); }, item);
  return image;
}

}  // namespace handforge::generator
