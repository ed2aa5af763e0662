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

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x;
  return c / static_cast<double>(p.size());
}

// Largest principal axis of the points (unit; sign arbitrary).
Eigen::Vector3d principal_axis(const std::vector<Eigen::Vector3d>& p) {
  const Eigen::Vector3d mean = centroid(p);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : p) cov += (x - mean) * (x - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  return es.eigenvectors().col(2).normalized();
}

// Step 3's hand end (hand_segmentation.h): the slab at each end of the axis whose width is compared,
// about a palm's length, so that the hand end's slab holds the palm, the forearm end's the forearm
// alone; and how much wider the far end must be to be taken for the hand. A forearm is half as wide
// as the hand (render/raycast/forearm.h: radius 0.25 hand widths), so a hand end is ~2x as wide; 1.2
// leaves the nearest end where the two ends look alike (an edge-on palm, a fist).
constexpr double kEndSlabM = 0.08;
constexpr double kWiderEnd = 1.2;

bool in_depth_range(float z, const SegmentationOptions& o) { return z >= o.min_depth_m && z <= o.max_depth_m; }

// Step 1: the near edge d0 and the pixels of the hints inside the image.
struct NearEdge {
  double depth;
  std::vector<cv::Point> hint_pixels;  // none: unhinted
};

// nullopt when an unhinted frame has too few valid pixels to hold a hand.
std::optional<NearEdge> near_edge(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                  const SegmentationOptions& o, const SegmentationHints& hints) {
  NearEdge e{std::numeric_limits<double>::infinity(), {}};
  for (const auto& j : hints.joints) {
    if (!j || !(j->z() > 0.0)) continue;
    e.depth = std::min(e.depth, j->z() - o.hint_margin_m);
    const Eigen::Vector2d uv = camera.project(*j);
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (u >= 0 && v >= 0 && u < camera.width && v < camera.height) e.hint_pixels.emplace_back(u, v);
  }
  if (e.hint_pixels.empty()) {
    std::vector<float> valid;
    for (int y = 0; y < depth_m.rows; ++y)
      for (int x = 0; x < depth_m.cols; ++x)
        if (in_depth_range(depth_m(y, x), o)) valid.push_back(depth_m(y, x));
    if (valid.size() < static_cast<size_t>(std::max(o.seed_pixels, o.min_blob_pixels))) return std::nullopt;
    std::nth_element(valid.begin(), valid.begin() + (o.seed_pixels - 1), valid.end());
    e.depth = valid[o.seed_pixels - 1];
  }
  e.depth = std::max(e.depth, o.min_depth_m);
  return e;
}

// Step 2: the band's blobs and the one kept (label 0: none, or too small).
struct Blob {
  cv::Mat1i labels;
  int label = 0;
  int pixels = 0;
};

// The blob label at a hint pixel: a hint may fall just beside its finger (a click on the
// silhouette edge), so the nearest blob pixel within 3 px counts (0: none).
int blob_at_hint(const cv::Mat1i& labels, const cv::Point& p) {
  int best = 0;
  double best_d = 1e9;
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      const int x = p.x + dx, y = p.y + dy;
      if (x < 0 || y < 0 || x >= labels.cols || y >= labels.rows || !labels(y, x)) continue;
      const double d = dx * dx + dy * dy;
      if (d < best_d) best_d = d, best = labels(y, x);
    }
  return best;
}

// The blob of at least min_pixels holding most seeds, ties to the larger (0: none holds a seed).
// Smaller blobs do not compete: a fragment that holds the nearest pixels (a fingertip pointing at
// the camera, cut off by the sensor's dropout at grazing angles) is no hand, the blob behind it may be.
int most_seeded_blob(const std::vector<int>& seeds, const std::vector<int>& sizes, int min_pixels) {
  int best = 0;
  for (size_t k = 1; k < seeds.size(); ++k)
    if (sizes[k] >= min_pixels && seeds[k] > 0 &&
        (best == 0 || seeds[k] > seeds[best] || (seeds[k] == seeds[best] && sizes[k] > sizes[best])))
      best = static_cast<int>(k);
  return best;
}

// Unhinted: the most seeded blob, or when the seeds all lie in fragments, the blob of at least
// min_pixels with the nearest pixel (the next object behind the near edge; 0: none).
int nearest_blob_if_unseeded(const cv::Mat1f& depth_m, const cv::Mat1i& labels, const std::vector<int>& seeds,
                             const std::vector<int>& sizes, int min_pixels) {
  if (const int best = most_seeded_blob(seeds, sizes, min_pixels)) return best;
  std::vector<float> nearest(seeds.size(), std::numeric_limits<float>::infinity());
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      if (const int l = labels(y, x)) nearest[l] = std::min(nearest[l], depth_m(y, x));
  int best = 0;
  for (size_t k = 1; k < seeds.size(); ++k)
    if (sizes[k] >= min_pixels && (best == 0 || nearest[k] < nearest[best])) best = static_cast<int>(k);
  return best;
}

Blob kept_blob(const cv::Mat1f& depth_m, const SegmentationOptions& o, const NearEdge& edge) {
  const double near = edge.depth, far = near + o.band_m;
  const bool hinted = !edge.hint_pixels.empty();
  cv::Mat1b candidate(depth_m.size(), uint8_t{0});
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x) {
      const float z = depth_m(y, x);
      candidate(y, x) = in_depth_range(z, o) && z >= near && z <= far ? 255 : 0;
    }
  Blob blob;
  const int n = label_blobs(depth_m, candidate, o.max_step_m, blob.labels);
  std::vector<int> seeds(n + 1, 0), sizes(n + 1, 0);
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      if (const int l = blob.labels(y, x)) {
        ++sizes[l];
        if (!hinted && depth_m(y, x) <= near) ++seeds[l];
      }
  for (const auto& p : edge.hint_pixels)
    if (const int l = blob_at_hint(blob.labels, p)) ++seeds[l];
  const int best = hinted ? most_seeded_blob(seeds, sizes, o.min_blob_pixels)
                          : nearest_blob_if_unseeded(depth_m, blob.labels, seeds, sizes, o.min_blob_pixels);
  if (best == 0) return blob;
  blob.label = best;
  blob.pixels = sizes[best];
  return blob;
}

// Step 3: the wrist cut on the blob's 3D points.
struct BlobPoints {
  std::vector<cv::Point> pixels;
  std::vector<Eigen::Vector3d> points;  // camera frame, m
};

BlobPoints blob_points(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera, const Blob& blob) {
  BlobPoints b;
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      if (blob.labels(y, x) == blob.label) {
        b.pixels.emplace_back(x, y);
        b.points.push_back(camera.unproject(x, y, depth_m(y, x)));
      }
  return b;
}

struct CutPlane {
  Eigen::Vector3d wrist, direction;
  const char* cut;  // SegmentationResult::cut
};

// Width of the blob's end along a (unit): 4 standard deviations of the points within kEndSlabM of
// its end, across a (the largest spread perpendicular to the axis).
double end_width(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& a) {
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& p : points) top = std::max(top, p.dot(a));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d squares = Eigen::Matrix3d::Zero();
  int n = 0;
  for (const auto& p : points)
    if (p.dot(a) >= top - kEndSlabM) {
      const Eigen::Vector3d q = p - a * p.dot(a);
      sum += q, squares += q * q.transpose(), ++n;
    }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = squares / n - mean * mean.transpose();
  return 4.0 * std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(2)));
}

// The axis signed towards the hand end (hand_segmentation.h step 3): the blob's nearest end, unless
// its far end is clearly the wider one (a forearm pointing at the camera).
Eigen::Vector3d towards_the_hand(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d a) {
  size_t nearest = 0;
  for (size_t i = 1; i < points.size(); ++i)
    if (points[i].z() < points[nearest].z()) nearest = i;
  if ((points[nearest] - centroid(points)).dot(a) < 0.0) a = -a;
  return end_width(points, -a) > kWiderEnd * end_width(points, a) ? -a : a;
}

// The plane from the hints' wrist and MCPs, else the blob's principal axis (hand_segmentation.h
// step 3).
CutPlane cut_plane(const std::vector<Eigen::Vector3d>& points, const SegmentationHints& hints,
                   const SegmentationOptions& o) {
  const auto& wrist = hints.joints[render::kWrist];
  Eigen::Vector3d mcp = Eigen::Vector3d::Zero();
  int mcps = 0;
  for (int f = 0; f < render::kFingerCount; ++f) {
    const int j = f == render::kThumb ? render::kThumbCmc : render::finger_root_joint(f);
    if (f != render::kThumb && hints.joints[j]) mcp += *hints.joints[j], ++mcps;
  }
  if (wrist && mcps > 0 && (mcp / mcps - *wrist).norm() > 1e-3)
    return {*wrist, (mcp / mcps - *wrist).normalized(), "wrist+mcp"};
  const Eigen::Vector3d a = towards_the_hand(points, principal_axis(points));
  if (wrist) return {*wrist, a, "wrist+axis"};
  const Eigen::Vector3d centre = centroid(points);
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& p : points) top = std::max(top, p.dot(a));
  // The plane point on the axis line through the centre, hand_extent_m below the hand end.
  return {centre + a * (top - o.hand_extent_m - centre.dot(a) + o.forearm_keep_m), a, "axis"};
}

// Which points the cut keeps; records the cut in `r`.
std::vector<char> kept_by_wrist_cut(const std::vector<Eigen::Vector3d>& points, const SegmentationHints& hints,
                                    const SegmentationOptions& o, SegmentationResult& r) {
  std::vector<char> keep(points.size(), 1);
  if (o.wrist_cut == WristCut::kOff) {
    r.cut = "off";
    return keep;
  }
  const CutPlane plane = cut_plane(points, hints, o);
  r.cut = plane.cut;
  r.wrist = plane.wrist;
  r.direction = plane.direction;
  for (size_t i = 0; i < points.size(); ++i)
    keep[i] = (points[i] - plane.wrist).dot(plane.direction) >= -o.forearm_keep_m;
  return keep;
}

// Step 4: missing pixels inside the mask's closing get the mean depth of the mask's pixels in
// their window; returns how many were filled.
int fill_holes(const cv::Mat1f& depth_m, int k, SegmentationResult& r) {
  cv::Mat1b closed;
  cv::morphologyEx(r.mask, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * k + 1, 2 * k + 1}));
  int filled = 0;
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x) {
      if (!closed(y, x) || r.mask(y, x) || depth_m(y, x) > 0.0f) continue;
      double sum = 0.0;
      int n = 0;
      for (int yy = std::max(0, y - k); yy <= std::min(depth_m.rows - 1, y + k); ++yy)
        for (int xx = std::max(0, x - k); xx <= std::min(depth_m.cols - 1, x + k); ++xx)
          if (r.mask(yy, xx)) sum += r.depth(yy, xx), ++n;
      if (n) r.filled_depth(y, x) = static_cast<float>(sum / n), ++filled;
    }
  return filled;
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
  const std::optional<NearEdge> edge = near_edge(depth_m, camera, o, hints);
  if (!edge) return r;
  r.near_depth_m = edge->depth;
  const Blob blob = kept_blob(depth_m, o, *edge);
  if (blob.label == 0) return r;
  r.blob_pixels = blob.pixels;
  const BlobPoints b = blob_points(depth_m, camera, blob);
  const std::vector<char> keep = kept_by_wrist_cut(b.points, hints, o, r);
  int kept = 0;
  for (size_t i = 0; i < b.points.size(); ++i)
    if (keep[i]) {
      r.mask(b.pixels[i]) = 255;
      r.depth(b.pixels[i]) = depth_m(b.pixels[i]);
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
  if (o.fill_holes_px > 0) r.filled = fill_holes(depth_m, o.fill_holes_px, r);
  return r;
}

}  // namespace handforge::generator
