// The plotting library (generator/report/plot.h): data lands where the axis mapping says, the SVG is
// well formed and holds the series, output is deterministic, bad charts are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "generator/report/axis_ticks.h"
#include "generator/report/chart_layout.h"
#include "generator/report/plot.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using handforge::testing::error_of;
using handforge::testing::slurp;
using handforge::testing::TempDir;

constexpr Rgb8 kRed{220, 0, 0};
constexpr Rgb8 kBlue{0, 0, 220};

bool is(const cv::Vec3b& px, Rgb8 c, int tolerance = 40) {
  return std::abs(px[0] - c.r) <= tolerance && std::abs(px[1] - c.g) <= tolerance && std::abs(px[2] - c.b) <= tolerance;
}

Chart two_lines() {
  Chart c;
  c.title = "Fraction of frames within D";
  c.x = {"D (mm)", 0.0, 80.0};
  c.y = {"fraction", 0.0, 1.0};
  c.lines.push_back({"flat", {0.0, 80.0}, {0.5, 0.5}, kRed});
  c.lines.push_back({"rising", {0.0, 40.0, 80.0}, {0.0, 0.6, 0.9}, kBlue});
  c.legend = LegendPosition::kBottomRight;
  return c;
}

TEST(PlotTicks, NiceStepsAndLabels) {
  const AxisTicks t = nice_ticks(0.0, 0.97, 6, true);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  EXPECT_DOUBLE_EQ(t.min, 0.0);
  EXPECT_DOUBLE_EQ(t.max, 1.0);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_EQ(format_tick(t.values[3], t.step), "0.6");
  const AxisTicks fixed = nice_ticks(3.0, 97.0, 6, false);
  EXPECT_DOUBLE_EQ(fixed.min, 3.0);
  EXPECT_DOUBLE_EQ(fixed.values.front(), 20.0);  // step 20: ticks inside [3, 97] only
  EXPECT_DOUBLE_EQ(fixed.values.back(), 80.0);
  EXPECT_EQ(format_tick(-0.0001, 0.5), "0.0");  // not "-0.0"
  EXPECT_EQ(format_tick(250.0, 50.0), "250");
}

TEST(PlotChart, HorizontalLineAtTheRowTheAxisMappingPredicts) {
  const Chart c = two_lines();
  const ChartGeometry g = chart_geometry(c);
  const cv::Mat3b image = render_image(c);
  ASSERT_EQ(image.cols, c.width_px);
  ASSERT_EQ(image.rows, c.height_px);
  const cv::Point2d left = g.to_pixel(0.0, 0.5), right = g.to_pixel(80.0, 0.5);
  EXPECT_NEAR(left.y, g.plot.y + g.plot.height / 2.0, 1e-9);
  EXPECT_NEAR(left.x, g.plot.x, 1e-9);
  EXPECT_NEAR(right.x, g.plot.x + g.plot.width, 1e-9);
  // At a quarter of the width (left of the legend, away from the rising line), the red pixels of
  // the column are exactly the rows around the predicted one.
  const int u = static_cast<int>(std::lround(g.to_pixel(20.0, 0.5).x));
  const int expected = static_cast<int>(std::lround(left.y));
  int first = -1, last = -1;
  for (int v = 0; v < image.rows; ++v)
    if (is(image(v, u), kRed)) {
      if (first < 0) first = v;
      last = v;
    }
  ASSERT_GE(first, 0) << "no red pixel in column " << u;
  EXPECT_LE(std::abs(first - expected), 1);
  EXPECT_LE(std::abs(last - expected), 1);
  // The rising line passes through (40, 0.6).
  const cv::Point2d p = g.to_pixel(40.0, 0.6);
  bool blue = false;
  for (int dv = -1; dv <= 1; ++dv)
    blue = blue || is(image(static_cast<int>(std::lround(p.y)) + dv, static_cast<int>(std::lround(p.x))), kBlue);
  EXPECT_TRUE(blue);
  // Nothing of the data outside the plot area: clipping keeps the frame and labels clean.
  for (int v = 0; v < image.rows; ++v)
    for (int x = 0; x < static_cast<int>(g.plot.x) - 2; ++x) ASSERT_FALSE(is(image(v, x), kRed, 30));
}

TEST(PlotChart, LineOutsideTheFixedRangeIsClipped) {
  Chart c;
  c.x = {"", 0.0, 1.0};
  c.y = {"", 0.0, 1.0};
  c.lines.push_back({"", {0.0, 1.0}, {0.5, 3.0}, kRed});  // leaves through the top at x = 0.2
  const ChartGeometry g = chart_geometry(c);
  const cv::Mat3b image = render_image(c);
  for (int v = 0; v < static_cast<int>(g.plot.y) - 2; ++v)
    for (int u = 0; u < image.cols; ++u) ASSERT_FALSE(is(image(v, u), kRed, 30)) << u << "," << v;
}

TEST(PlotChart, BarsReachTheirValue) {
  Chart c;
  c.title = "per-joint error";
  c.y = {"mm", 0.0, 40.0};
  c.categories = {"wrist", "thumb_tip", "index_tip"};
  c.bars.push_back({"mean", {10.0, 30.0, 20.0}, {}, kBlue});
  const ChartGeometry g = chart_geometry(c);
  const cv::Mat3b image = render_image(c);
  for (int i = 0; i < 3; ++i) {
    const cv::Point2d top = g.to_pixel(i, c.bars[0].values[i]);
    const int u = static_cast<int>(std::lround(top.x));
    EXPECT_TRUE(is(image(static_cast<int>(top.y) + 2, u), kBlue, 0)) << "bar " << i;
    EXPECT_FALSE(is(image(static_cast<int>(top.y) - 2, u), kBlue, 0)) << "bar " << i;
  }
}

TEST(PlotChart, HeatmapCellsInViridisOrder) {
  Chart c;
  c.title = "coverage";
  c.heatmap = Heatmap{2, 3, {0, 1, 2, 3, 4, 5}, {"r0", "r1"}, {"a", "b", "c"}, std::nullopt, std::nullopt, "frames", true};
  const ChartGeometry g = chart_geometry(c);
  const cv::Mat3b image = render_image(c);
  // Row 0 is at the top; cell (r, k) centre at x = k + 0.5, y = rows - r - 0.5. Sample off-centre to
  // miss the annotation text.
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 3; ++k) {
      const cv::Point2d p = g.to_pixel(k + 0.15, 2 - r - 0.15);
      const Rgb8 want = viridis((r * 3 + k) / 5.0);
      EXPECT_TRUE(is(image(static_cast<int>(p.y), static_cast<int>(p.x)), want, 0)) << r << "," << k;
    }
}

TEST(PlotChart, SvgIsWellFormedAndHoldsTheSeries) {
  Chart c = two_lines();
  c.lines[0].name = "flat <&> \"quoted\"";
  const std::string svg = to_svg(c);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_NE(svg.find("flat &lt;&amp;&gt; &quot;quoted&quot;"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#dc0000\""), std::string::npos);  // the red series
  EXPECT_NE(svg.find("stroke=\"#0000dc\""), std::string::npos);
  EXPECT_NE(svg.find(">Fraction of frames within D</text>"), std::string::npos);
  // Tags balance: every opened element is closed, in order (a minimal XML well-formedness check).
  std::vector<std::string> stack;
  const std::regex tag("<(/?)([a-zA-Z]+)[^>]*?(/?)>");
  const std::string body = svg.substr(svg.find("<svg"));
  for (auto it = std::sregex_iterator(body.begin(), body.end(), tag); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    if (m[3] == "/") continue;  // self-closing
    if (m[1] == "/") {
      ASSERT_FALSE(stack.empty()) << "unexpected </" << m[2] << ">";
      ASSERT_EQ(stack.back(), m[2].str());
      stack.pop_back();
    } else {
      stack.push_back(m[2]);
    }
  }
  EXPECT_TRUE(stack.empty());
  // No raw '&' or '<' outside markup: every '&' starts an entity.
  for (size_t i = body.find('&'); i != std::string::npos; i = body.find('&', i + 1))
    EXPECT_TRUE(std::regex_search(body.substr(i, 7), std::regex("^&(amp|lt|gt|quot|apos);"))) << body.substr(i, 10);
  // The flat line at y = 0.5 is a polyline whose two points share the row the mapping predicts.
  const ChartGeometry g = chart_geometry(c);
  char row[32];
  std::snprintf(row, sizeof row, ",%g ", std::round(g.to_pixel(0, 0.5).y * 100) / 100);
  EXPECT_NE(svg.find(row), std::string::npos) << row;
}

TEST(PlotChart, PngAndSvgBytesIdenticalAcrossRuns) {
  TempDir dir;
  const Chart c = two_lines();
  render_png(c, dir / "a.png");
  render_png(c, dir / "b.png");
  EXPECT_EQ(slurp(dir.path / "a.png"), slurp(dir.path / "b.png"));
  EXPECT_FALSE(slurp(dir.path / "a.png").empty());
  write_svg(c, dir / "a.svg");
  EXPECT_EQ(slurp(dir.path / "a.svg"), to_svg(c));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.png.tmp"));
}

TEST(PlotChart, LongCategoryLabelsTurnInsteadOfOverlapping) {
  Chart c;
  c.y = {"deg", std::nullopt, std::nullopt};
  for (int i = 0; i < 20; ++i) c.categories.push_back("index_pip_flexion_" + std::to_string(i));
  c.bars.push_back({"", std::vector<double>(20, 1.0), {}, std::nullopt});
  const ChartGeometry g = chart_geometry(c);
  // Room for the turned labels below the plot: the plot ends well above the bottom.
  EXPECT_LT(g.plot.y + g.plot.height, c.height_px - text_extent(c.categories[0], 8.0).width);
  EXPECT_GT(g.plot.height, 100.0);
}

TEST(PlotChart, InvalidChartsAreRefusedWithTheField) {
  Chart empty;
  EXPECT_NE(error_of([&] { render_image(empty); }).find("expected exactly one of lines, bars or heatmap"), std::string::npos);
  Chart c = two_lines();
  c.lines[1].y.pop_back();
  EXPECT_NE(error_of([&] { render_image(c); }).find("line 'rising': 3 x and 2 y values"), std::string::npos);
  Chart b;
  b.categories = {"a", "b"};
  b.bars.push_back({"s", {1.0}, {}, std::nullopt});
  EXPECT_NE(error_of([&] { to_svg(b); }).find("1 values for 2 categories"), std::string::npos);
  Chart r = two_lines();
  r.y.min = 1.0;
  EXPECT_NE(error_of([&] { render_image(r); }).find("expected min < max"), std::string::npos);
  Chart h;
  h.heatmap = Heatmap{2, 2, {1, 2, 3}, {}, {}, std::nullopt, std::nullopt, "", false};
  EXPECT_NE(error_of([&] { render_image(h); }).find("3 values for 2 x 2 cells"), std::string::npos);
}

}  // namespace
}  // namespace handforge::generator
