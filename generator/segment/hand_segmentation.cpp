#include "generator/segment/hand_segmentation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace handforge::generator {

namespace {

void require(bool ok, const std::string& field, double value, const std::string& expected) {
  if (!ok) throw Error("segmentation " + field + " = " + std::to_string(value) + ": expected " + expected);
}

// Blob labels (1..n, 0 = not a candidate) by 8-connectivity with a depth-step limit: a breadth-first
// flood fill in raster order of the seeds, so labels are deterministic.
int label_blobs(const cv::Mat1f& depth, const cv::Mat1b& candidate, double max_step, cv::Mat1i& labels) {
  labels = cv::Mat1i(depth.size(), 0);
  const int w = depth.cols, h = depth.rows;
  std::vector<int> queue;
  int n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!candidate(y, x) || labels(y, x)) continue;
      labels(y, x) = ++n;
      queue.assign(1, y * w + x);
      for (size_t q = 0; q < queue.size(); ++q) {
        const int cy = queue[q] / w, cx = queue[q] % w;
        const float z = depth(cy, cx);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int ny = cy + dy, nx = cx + dx;
            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            if (!candidate(ny, nx) || labels(ny, nx)) continue;
            if (std::abs(depth(ny, nx) - z) > max_step) continue;
            labels(ny, nx) = n;
            queue.push_back(ny * w + nx);
          }
      }
    }
  return n;
}

// Largest principal axis of the points (unit; sign arbitrary).
Eigen::Vector3d principal_axis(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : p) mean += x;
  mean /= static_cast<double>(p.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : p) cov += (x - mean) * (x - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  return es.eigenvectors().col(2).normalized();
}

}  // namespace

void SegmentationOptions::validate() const {
  require(band_m > 0.0 && std::isfinite(band_m), "band_m", band_m, "> 0 m");
  require(min_depth_m >= 0.0 && std::isfinite(min_depth_m), "min_depth_m", min_depth_m, ">= 0 m");
  require(max_depth_m > min_depth_m && std::isfinite(max_depth_m), "max_depth_m", max_depth_m, "> min_depth_m, finite");
  require(seed_pixels >= 1, "seed_pixels", seed_pixels, ">= 1");
  require(min_blob_pixels >= 1, "min_blob_pixels", min_blob_pixels, ">= 1");
  require(max_step_m > 0.0, "max_step_m", max_step_m, "> 0 m (infinity: no depth-step limit)");
  require(hint_margin_m >= 0.0 && std::isfinite(hint_margin_m), "hint_margin_m", hint_margin_m, ">= 0 m");
  require(forearm_keep_m >= 0.0 && std::isfinite(forearm_keep_m), "forearm_keep_m", forearm_keep_m, ">= 0 m");
  require(hand_extent_m > 0.0 && std::isfinite(hand_extent_m), "hand_extent_m", hand_extent_m, "> 0 m");
  require(fill_holes_px >= 0 && fill_holes_px <= 20, "fill_holes_px", fill_holes_px, "0..20 pixels");
}

bool SegmentationHints::empty() const {
  return std::none_of(joints.begin(), joints.end(), [](const auto& j) { return j.has_value(); });
}

SegmentationResult segment_hand(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                const SegmentationOptions& o, const SegmentationHints& hints) {
  o.validate();
  if (depth_m.cols != camera.width || depth_m.rows != camera.height)
    throw Error("segmentation: depth is " + std::to_string(depth_m.cols) + "x" + std::to_string(depth_m.rows) +
                ", expected the camera's " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  SegmentationResult r;
  r.mask = cv::Mat1b(depth_m.size(), uint8_t{0});
  r.depth = cv::Mat1f(depth_m.size(), 0.0f);
  r.filled_depth = r.depth;
  auto in_range = [&](float z) { return z >= o.min_depth_m && z <= o.max_depth_m; };

  // 1. The near edge d0.
  std::vector<cv::Point> hint_pixels;
  double near = std::numeric_limits<double>::infinity();
  for (const auto& j : hints.joints) {
    if (!j || !(j->z() > 0.0)) continue;
    near = std::min(near, j->z() - o.hint_margin_m);
    const Eigen::Vector2d uv = camera.project(*j);
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (u >= 0 && v >= 0 && u < camera.width && v < camera.height) hint_pixels.emplace_back(u, v);
  }
  const bool hinted = !hint_pixels.empty();
  if (!hinted) {
    std::vector<float> valid;
    for (int y = 0; y < depth_m.rows; ++y)
      for (int x = 0; x < depth_m.cols; ++x)
        if (in_range(depth_m(y, x))) valid.push_back(depth_m(y, x));
    if (valid.size() < static_cast<size_t>(std::max(o.seed_pixels, o.min_blob_pixels))) return r;
    std::nth_element(valid.begin(), valid.begin() + (o.seed_pixels - 1), valid.end());
    near = valid[o.seed_pixels - 1];
  }
  near = std::max(near, o.min_depth_m);
  r.near_depth_m = near;
  const double far = near + o.band_m;

  // 2. Blobs in the band; the one with most seeds.
  cv::Mat1b candidate(depth_m.size(), uint8_t{0});
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x) {
      const float z = depth_m(y, x);
      candidate(y, x) = in_range(z) && z >= near && z <= far ? 255 : 0;
    }
  cv::Mat1i labels;
  const int n = label_blobs(depth_m, candidate, o.max_step_m, labels);
  std::vector<int> seeds(n + 1, 0), sizes(n + 1, 0);
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      if (const int l = labels(y, x)) {
        ++sizes[l];
        if (!hinted && depth_m(y, x) <= near) ++seeds[l];
      }
  if (hinted) {
    // A hint may fall just beside its finger (a click on the silhouette edge): the nearest blob
    // pixel within 3 px counts.
    for (const auto& p : hint_pixels) {
      int best = 0;
      double best_d = 1e9;
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx) {
          const int x = p.x + dx, y = p.y + dy;
          if (x < 0 || y < 0 || x >= depth_m.cols || y >= depth_m.rows || !labels(y, x)) continue;
          const double d = dx * dx + dy * dy;
          if (d < best_d) best_d = d, best = labels(y, x);
        }
      if (best) ++seeds[best];
    }
  }
  int best = 0;
  for (int k = 1; k <= n; ++k)
    if (seeds[k] > 0 && (best == 0 || seeds[k] > seeds[best] || (seeds[k] == seeds[best] && sizes[k] > sizes[best])))
      best = k;
  if (best == 0 || sizes[best] < o.min_blob_pixels) return r;
  r.blob_pixels = sizes[best];

  // 3. Wrist cut on the blob's 3D points.
  std::vector<cv::Point> pixels;
  std::vector<Eigen::Vector3d> points;
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      if (labels(y, x) == best) {
        pixels.emplace_back(x, y);
        points.push_back(camera.unproject(x, y, depth_m(y, x)));
      }
  std::vector<char> keep(points.size(), 1);
  if (o.wrist_cut == WristCut::kOff) {
    r.cut = "off";
  } else {
    const auto& wrist = hints.joints[render::kWrist];
    Eigen::Vector3d mcp = Eigen::Vector3d::Zero();
    int mcps = 0;
    for (int f = 0; f < render::kFingerCount; ++f) {
      const int j = f == render::kThumb ? render::kThumbCmc : render::finger_root_joint(f);
      if (f != render::kThumb && hints.joints[j]) mcp += *hints.joints[j], ++mcps;
    }
    Eigen::Vector3d a, w;
    if (wrist && mcps > 0 && (mcp / mcps - *wrist).norm() > 1e-3) {
      w = *wrist;
      a = (mcp / mcps - w).normalized();
      r.cut = "wrist+mcp";
    } else {
      a = principal_axis(points);
      // Sign: the blob's nearest point on the hand side.
      size_t nearest = 0;
      for (size_t i = 1; i < points.size(); ++i)
        if (points[i].z() < points[nearest].z()) nearest = i;
      const Eigen::Vector3d centre = [&] {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (const auto& p : points) c += p;
        return Eigen::Vector3d(c / static_cast<double>(points.size()));
      }();
      if ((points[nearest] - centre).dot(a) < 0.0) a = -a;
      if (wrist) {
        w = *wrist;
        r.cut = "wrist+axis";
      } else {
        double top = -std::numeric_limits<double>::infinity();
        for (const auto& p : points) top = std::max(top, p.dot(a));
        // The plane point on the axis line through the centre, hand_extent_m below the hand end.
        w = centre + a * (top - o.hand_extent_m - centre.dot(a) + o.forearm_keep_m);
        r.cut = "axis";
      }
    }
    r.wrist = w;
    r.direction = a;
    for (size_t i = 0; i < points.size(); ++i) keep[i] = (points[i] - w).dot(a) >= -o.forearm_keep_m;
  }
  int kept = 0;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) {
      r.mask(pixels[i]) = 255;
      r.depth(pixels[i]) = depth_m(pixels[i]);
      ++kept;
    }
  if (kept < o.min_blob_pixels) {
    r.mask.setTo(0);
    r.depth.setTo(0.0f);
    r.cut = "none";
    return r;
  }
  r.pixels = kept;
  r.filled_depth = r.depth.clone();
  if (o.fill_holes_px > 0) {
    const int k = o.fill_holes_px;
    cv::Mat1b closed;
    cv::morphologyEx(r.mask, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * k + 1, 2 * k + 1}));
    for (int y = 0; y < depth_m.rows; ++y)
      for (int x = 0; x < depth_m.cols; ++x) {
        if (!closed(y, x) || r.mask(y, x) || depth_m(y, x) > 0.0f) continue;
        double sum = 0.0;
        int n = 0;
        for (int yy = std::max(0, y - k); yy <= std::min(depth_m.rows - 1, y + k); ++yy)
          for (int xx = std::max(0, x - k); xx <= std::min(depth_m.cols - 1, x + k); ++xx)
            if (r.mask(yy, xx)) sum += r.depth(yy, xx), ++n;
        if (n) r.filled_depth(y, x) = static_cast<float>(sum / n), ++r.filled;
      }
  }
  return r;
}

}  // namespace handforge::generator
