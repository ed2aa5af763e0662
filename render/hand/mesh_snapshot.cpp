#include "render/hand/mesh_snapshot.h"
#include "core/atomic_file.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "render/hand/part_palette.h"
#include "render/hand/postures.h"
#include "render/hand/skinning.h"

namespace handforge::render {

cv::Mat render_mesh_view(const HandMesh& mesh, const VerticesF& posed, const Eigen::Matrix3d& view,
                         const Eigen::Vector3d& centre, double pixels_per_metre, int width,
                         int height) {
  if (posed.rows() != mesh.vertices.rows())
    throw Error("render_mesh_view: posed vertices have " + std::to_string(posed.rows()) +
                " rows, expected " + std::to_string(mesh.vertices.rows()));
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<float> depth(static_cast<size_t>(width) * height,
                           std::numeric_limits<float>::infinity());
  const Eigen::Index nv = posed.rows();
  std::vector<Eigen::Vector3d> q(nv);  // pixel x, pixel y, depth
  for (Eigen::Index i = 0; i < nv; ++i) {
    const Eigen::Vector3d p = view * posed.row(i).cast<double>().transpose() - centre;
    q[i] = Eigen::Vector3d(width * 0.5 + p.x() * pixels_per_metre,
                           height * 0.5 + p.y() * pixels_per_metre, p.z());
  }
  // Key light from the camera, a little from the upper left; the view looks along +z.
  const Eigen::Vector3d light = Eigen::Vector3d(-0.35, -0.45, -1.0).normalized();
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d& a = q[mesh.triangles(t, 0)];
    const Eigen::Vector3d& b = q[mesh.triangles(t, 1)];
    const Eigen::Vector3d& c = q[mesh.triangles(t, 2)];
    // Shading normal in metric view space (pixel x/y scale is uniform, so the pixel-space cross
    // product has the same direction up to the depth axis scale).
    const Eigen::Vector3d pa(a.x(), a.y(), a.z() * pixels_per_metre);
    const Eigen::Vector3d pb(b.x(), b.y(), b.z() * pixels_per_metre);
    const Eigen::Vector3d pc(c.x(), c.y(), c.z() * pixels_per_metre);
    const Eigen::Vector3d n = (pb - pa).cross(pc - pa).normalized();
    const double lambert = std::max(0.0, n.dot(light));
    const Rgb8 colour = kPartPalette[mesh.triangle_part.empty() ? 0 : mesh.triangle_part[t]];
    const double shade = 0.22 + 0.78 * lambert;
    const cv::Vec3b bgr(static_cast<uint8_t>(std::min(255.0, colour.b * shade)),
                        static_cast<uint8_t>(std::min(255.0, colour.g * shade)),
                        static_cast<uint8_t>(std::min(255.0, colour.r * shade)));
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;  // pixel centre
        const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
        const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0) continue;
        const float z = static_cast<float>(w0 * a.z() + w1 * b.z() + w2 * c.z());
        float& zb = depth[static_cast<size_t>(y) * width + x];
        if (z >= zb) continue;
        zb = z;
        image.at<cv::Vec3b>(y, x) = bgr;
      }
    }
  }
  return image;
}

cv::Mat render_posture_sheet(const HandModel& model, const PostureSheetOptions& options) {
  if (options.postures.empty()) throw Error("posture sheet: no postures, expected at least one");
  if (options.tile < 64 || options.tile > 2048)
    throw Error("posture sheet: tile = " + std::to_string(options.tile) +
                " px, expected 64 .. 2048");
  const int tile = options.tile;
  const int cols = static_cast<int>(options.postures.size());
  cv::Mat sheet(2 * tile, cols * tile, CV_8UC3, cv::Scalar(255, 255, 255));
  // Views: the camera view (palm towards the viewer), and the hand turned 60 degrees about its
  // long axis and tipped 15 degrees, so the thumb side and the palm thickness show.
  const Eigen::Matrix3d views[2] = {
      Eigen::Matrix3d::Identity(),
      Eigen::Matrix3d(Eigen::AngleAxisd(0.26, Eigen::Vector3d::UnitX()) *
                      Eigen::AngleAxisd(1.05, Eigen::Vector3d::UnitY()))};
  const double scale = tile / 0.30;  // 30 cm across a tile
  const Eigen::Vector3d centre(0.0, -0.065, 0.0);
  for (int c = 0; c < cols; ++c) {
    const VerticesF posed = pose_mesh(model, posture(options.postures[c]));
    for (int r = 0; r < 2; ++r) {
      const cv::Mat view = render_mesh_view(model.mesh, posed, views[r], views[r] * centre, scale,
                                            tile, tile);
      view.copyTo(sheet(cv::Rect(c * tile, r * tile, tile, tile)));
    }
    cv::putText(sheet, options.postures[c], cv::Point(c * tile + 10, 28), cv::FONT_HERSHEY_SIMPLEX,
                0.8, cv::Scalar(40, 40, 40), 2, cv::LINE_AA);
  }
  return sheet;
}

void write_png(const cv::Mat& bgr, const std::string& path) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw Error(path + ": image to write is empty or not 8-bit BGR");
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const std::string tmp = path + ".tmp";
  {
    auto out = OIIO::ImageOutput::create("png");
    if (!out) throw Error(path + ": OpenImageIO has no PNG writer");
    const OIIO::ImageSpec spec(rgb.cols, rgb.rows, 3, OIIO::TypeDesc::UINT8);
    if (!out->open(tmp, spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, rgb.data, 3, static_cast<OIIO::stride_t>(rgb.step)) ||
        !out->close()) {
      std::remove(tmp.c_str());
      throw Error(path + ": cannot write PNG (" + out->geterror() + ")");
    }
  }
  commit_temporary(tmp, path);
}

}  // namespace handforge::render
