#include "generator/report/chart.h"

#include <array>
#include <cmath>

#include "core/error.h"

namespace handforge::generator {

namespace {

void check_axis(const Axis& a, const std::string& name) {
  if (a.min && !std::isfinite(*a.min)) throw Error("chart: " + name + ".min is not finite");
  if (a.max && !std::isfinite(*a.max)) throw Error("chart: " + name + ".max is not finite");
  if (a.min && a.max && !(*a.min < *a.max))
    throw Error("chart: " + name + " range [" + std::to_string(*a.min) + ", " +
                std::to_string(*a.max) + "], expected min < max");
  if (a.ticks < 2 || a.ticks > 50)
    throw Error("chart: " + name + ".ticks = " + std::to_string(a.ticks) + ", expected 2..50");
}

}  // namespace

void Chart::validate() const {
  const int kinds = (!lines.empty()) + (!bars.empty()) + heatmap.has_value();
  if (kinds != 1)
    throw Error("chart '" + title + "': " + std::to_string(kinds) +
                " kinds of content, expected exactly one of lines, bars or heatmap");
  if (width_px < 160 || height_px < 120 || width_px > 8192 || height_px > 8192)
    throw Error("chart '" + title + "': size " + std::to_string(width_px) + "x" +
                std::to_string(height_px) + ", expected 160x120 .. 8192x8192");
  check_axis(x, "x");
  check_axis(y, "y");
  for (size_t s = 0; s < lines.size(); ++s) {
    const LineSeries& l = lines[s];
    const std::string name = "chart '" + title + "': line '" + l.name + "'";
    if (l.x.size() != l.y.size())
      throw Error(name + ": " + std::to_string(l.x.size()) + " x and " + std::to_string(l.y.size()) +
                  " y values, expected equal counts");
    for (size_t i = 0; i < l.x.size(); ++i) {
      if (!std::isfinite(l.x[i])) throw Error(name + ": x[" + std::to_string(i) + "] is not finite");
      if (std::isinf(l.y[i])) throw Error(name + ": y[" + std::to_string(i) + "] is infinite");
    }
    if (!(l.width_px > 0.0 && l.width_px <= 20.0))
      throw Error(name + ": width_px = " + std::to_string(l.width_px) + ", expected (0, 20]");
  }
  for (const BarSeries& b : bars) {
    const std::string name = "chart '" + title + "': bars '" + b.name + "'";
    if (b.values.size() != categories.size())
      throw Error(name + ": " + std::to_string(b.values.size()) + " values for " +
                  std::to_string(categories.size()) + " categories, expected one per category");
    if (!b.errors.empty() && b.errors.size() != b.values.size())
      throw Error(name + ": " + std::to_string(b.errors.size()) +
                  " errors, expected none or one per value");
    for (size_t i = 0; i < b.values.size(); ++i)
      if (!std::isfinite(b.values[i]) || (!b.errors.empty() && !(std::isfinite(b.errors[i]) && b.errors[i] >= 0)))
        throw Error(name + ": value or error " + std::to_string(i) + " is not finite (errors >= 0)");
  }
  if (!bars.empty() && categories.empty())
    throw Error("chart '" + title + "': bars without categories");
  if (heatmap) {
    const Heatmap& h = *heatmap;
    const std::string name = "chart '" + title + "': heatmap";
    if (h.rows < 1 || h.cols < 1 || h.values.size() != size_t(h.rows) * size_t(h.cols))
      throw Error(name + ": " + std::to_string(h.values.size()) + " values for " + std::to_string(h.rows) +
                  " x " + std::to_string(h.cols) + " cells, expected rows, cols >= 1 and rows * cols values");
    if (!h.row_labels.empty() && h.row_labels.size() != size_t(h.rows))
      throw Error(name + ": " + std::to_string(h.row_labels.size()) + " row labels, expected 0 or " +
                  std::to_string(h.rows));
    if (!h.col_labels.empty() && h.col_labels.size() != size_t(h.cols))
      throw Error(name + ": " + std::to_string(h.col_labels.size()) + " column labels, expected 0 or " +
                  std::to_string(h.cols));
    for (double v : h.values)
      if (!std::isfinite(v)) throw Error(name + ": a value is not finite");
    if (h.min && h.max && !(*h.min < *h.max)) throw Error(name + ": colour range min >= max");
  }
}

Rgb8 palette_colour(int index) {
  // Tableau 10: distinguishable, and readable for the common colour-vision deficiencies.
  static constexpr std::array<Rgb8, 10> kTableau = {{{31, 119, 180},  {255, 127, 14}, {44, 160, 44},
                                                     {214, 39, 40},   {148, 103, 189}, {140, 86, 75},
                                                     {227, 119, 194}, {127, 127, 127}, {188, 189, 34},
                                                     {23, 190, 207}}};
  return kTableau[static_cast<size_t>(index < 0 ? 0 : index) % kTableau.size()];
}

}  // namespace handforge::generator
