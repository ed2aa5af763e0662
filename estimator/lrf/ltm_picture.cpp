#include "estimator/lrf/ltm_picture.h"

#include <algorithm>
#include <cmath>

#include "generator/report/drawing.h"
#include "generator/report/raster_canvas.h"
#include "render/hand/part_palette.h"
#include "render/image/image_io.h"

namespace handforge::estimator {

namespace {

using generator::Dot;
using generator::Drawing;
using generator::FilledRect;
using generator::Polyline;
using generator::Rgb8;
using generator::Text;

// Label colour of part p (1-based vertex id) of the set.
Rgb8 part_colour(const std::string& parts, int p) {
  if (parts == "thesis16") return render::kPartPalette[p];  // P, T1 .. L3 are part labels 1..16
  const int joint = p - 1;
  const int bone = render::joint_bone(joint) >= 0 ? render::joint_bone(joint) : render::joint_bone(render::joint_parent(joint));
  return render::kPartPalette[render::bone_part(bone)];
}

void leaves_in_order(const LatentTree& t, int v, std::vector<int>& out) {
  if (t.is_leaf(v)) {
    out.push_back(v);
    return;
  }
  leaves_in_order(t, t.children[v][0], out);
  leaves_in_order(t, t.children[v][1], out);
}

}  // namespace

void write_latent_tree_png(const std::string& path, const LatentTree& t, const Eigen::MatrixXd& distance,
                           const std::string& parts, const std::string& title) {
  std::vector<int> leaves;
  leaves_in_order(t, 0, leaves);
  const double spacing = 44, left = 40, top = 70, row = 64, radius = 11;
  const int stages = t.stages();
  const double tree_width = left * 2 + spacing * (static_cast<double>(leaves.size()) - 1);
  const double cell = 22, matrix_left = tree_width + 60, matrix_top = top;
  const int obs = t.observable;
  Drawing d;
  d.width = static_cast<int>(matrix_left + cell * obs + 40);
  d.height = static_cast<int>(std::max(top + row * stages + 70, matrix_top + cell * obs + 40));
  d.items.push_back(Text{{20, 30}, title, 15, {0, 0, 0}});

  // Vertex positions: leaves evenly spaced, internal vertices above their children's middle.
  std::vector<cv::Point2d> at(t.vertex_count());
  for (size_t i = 0; i < leaves.size(); ++i)
    at[leaves[i]] = {left + spacing * static_cast<double>(i), top + row * t.stage(leaves[i])};
  for (int s = stages - 1; s >= 0; --s)
    for (int v = 0; v < t.vertex_count(); ++v)
      if (!t.is_leaf(v) && t.stage(v) == s)
        at[v] = {(at[t.children[v][0]].x + at[t.children[v][1]].x) / 2, top + row * s};
  for (int v = 1; v < t.vertex_count(); ++v) d.items.push_back(Polyline{{at[t.parent[v]], at[v]}, {120, 120, 120}, 1.5});
  for (int v = 0; v < t.vertex_count(); ++v) {
    const cv::Point2d c = at[v];
    if (v == 0) {
      d.items.push_back(Dot{c, radius, {255, 255, 255}});
      d.items.push_back(Polyline{{{c.x - 7, c.y - 7}, {c.x + 7, c.y + 7}}, {0, 0, 0}, 2});
      d.items.push_back(Polyline{{{c.x - 7, c.y + 7}, {c.x + 7, c.y - 7}}, {0, 0, 0}, 2});
    } else if (t.is_leaf(v)) {
      d.items.push_back(Dot{c, radius, part_colour(parts, v)});
      d.items.push_back(Text{{c.x, c.y + radius + 6}, t.names[v], 10, {0, 0, 0}, generator::HAlign::kCentre, generator::VAlign::kTop});
    } else {
      Polyline circle{{}, {80, 80, 80}, 1.5, true};
      for (int k = 0; k <= 32; ++k) {
        const double a = 2 * M_PI * k / 32;
        circle.points.push_back({c.x + radius * std::cos(a), c.y + radius * std::sin(a)});
      }
      d.items.push_back(Dot{c, radius, {255, 255, 255}});
      d.items.push_back(circle);
    }
  }

  // The matrix, rows and columns in the order centroid, then the leaves left to right.
  std::vector<int> order{0};
  order.insert(order.end(), leaves.begin(), leaves.end());
  double most = 0;
  for (int i = 0; i < obs; ++i)
    for (int j = 0; j < obs; ++j) most = std::max(most, distance(i, j));
  for (int i = 0; i < obs; ++i) {
    for (int j = 0; j < obs; ++j) {
      const double f = most > 0 ? distance(order[i], order[j]) / most : 0;
      const auto g = static_cast<uint8_t>(std::lround(255 * std::clamp(f, 0.0, 1.0)));
      d.items.push_back(FilledRect{{matrix_left + cell * j, matrix_top + cell * i, cell, cell}, {g, g, g}});
    }
    const std::string name = t.names[order[i]];
    d.items.push_back(Text{{matrix_left - 4, matrix_top + cell * i + cell / 2}, name, 9, {0, 0, 0}, generator::HAlign::kRight,
                           generator::VAlign::kMiddle});
    d.items.push_back(Text{{matrix_left + cell * i + cell / 2, matrix_top - 4}, name, 9, {0, 0, 0}, generator::HAlign::kLeft,
                           generator::VAlign::kMiddle, true});
  }
  d.items.push_back(Text{{matrix_left, matrix_top + cell * obs + 18},
                         "distance 0 (black) .. " + std::to_string(static_cast<int>(std::lround(most * 1000))) + " mm (white)", 10,
                         {0, 0, 0}});
  render::write_rgb_png(path, generator::rasterize(d));
}

}  // namespace handforge::estimator
