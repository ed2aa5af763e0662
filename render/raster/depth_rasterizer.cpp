#include "render/raster/depth_rasterizer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/error.h"
#include "render/hand/mesh_checks.h"
#include "render/hand/skeleton.h"

namespace handforge::render {
namespace {

// Nearer than this the projection blows up; the coverage and the ray caster's box use the same.
constexpr double kNearZ = 1e-3;


using Corner = DepthRasterizer::Corner;
using VertexBox = DepthRasterizer::VertexBox;
static_assert(CameraIntrinsics::kMaxSide < INT16_MAX, "pixel ranges are 16-bit (VertexBox)");

// floor / ceil of x clamped to [-1, limit]: pixel indices, where one beyond the image is as far as
// any, in 16 bits (CameraIntrinsics::kMaxSide); no libm call.
inline int16_t floor_within(double x, int limit) {
  x = std::clamp(x, -1.0, static_cast<double>(limit));
  const int i = static_cast<int>(x);
  return static_cast<int16_t>(i - (x < static_cast<double>(i)));
}
inline int16_t ceil_within(double x, int limit) {
  x = std::clamp(x, -1.0, static_cast<double>(limit));
  const int i = static_cast<int>(x);
  return static_cast<int16_t>(i + (x > static_cast<double>(i)));
}

inline Corner project(const Eigen::Vector3d& p, const CameraIntrinsics& camera) {
  const double inverse_z = 1.0 / p.z();
  return {camera.fx * p.x() * inverse_z + camera.cx, camera.fy * p.y() * inverse_z + camera.cy, inverse_z};
}

inline VertexBox vertex_box(const Corner& q, const CameraIntrinsics& camera) {
  return {ceil_within(q.u, camera.width), ceil_within(q.v, camera.height),
          static_cast<int16_t>(-floor_within(q.u, camera.width)),
          static_cast<int16_t>(-floor_within(q.v, camera.height))};
}

inline VertexBox min(const VertexBox& a, const VertexBox& b) {
  return {std::min(a.first_column, b.first_column), std::min(a.first_row, b.first_row),
          std::min(a.negated_last_column, b.negated_last_column), std::min(a.negated_last_row, b.negated_last_row)};
}

// min(a, min(b, c)), in one SSE2 register where there is one (every x86-64 CPU): the triangle loop
// runs once per triangle of every hypothesis.
inline VertexBox min(const VertexBox& a, const VertexBox& b, const VertexBox& c) {
#if defined(__SSE2__)
  static_assert(sizeof(VertexBox) == 8);
  const auto load = [](const VertexBox& x) { return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&x)); };
  VertexBox m;
  _mm_storel_epi64(reinterpret_cast<__m128i*>(&m), _mm_min_epi16(load(a), _mm_min_epi16(load(b), load(c))));
  return m;
#else
  return min(a, min(b, c));
#endif
}

// Pixel box [x0, x1] x [y0, y1] (inclusive) of the pixel centres in a triangle's projected bounding
// rectangle, clipped to the image.
struct PixelBox {
  int x0, x1, y0, y1;
  bool empty() const { return x0 > x1 || y0 > y1; }
};

// Whether the minimum of a triangle's vertex boxes holds no pixel centre of the image, whose
// `limits` are {0, 0, 1 - width, 1 - height}: pixel_box(m, width, height).empty().
inline bool holds_no_centre(const VertexBox& m, const VertexBox& limits) {
#if defined(__SSE2__)
  // {x0, y0, -x1, -y1} clipped, then x0 - x1 and y0 - y1 in the first two lanes.
  const __m128i c = _mm_max_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&m)),
                                  _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&limits)));
  const __m128i extent = _mm_add_epi16(c, _mm_shufflelo_epi16(c, _MM_SHUFFLE(1, 0, 3, 2)));
  return (_mm_movemask_epi8(_mm_cmpgt_epi16(extent, _mm_setzero_si128())) & 0xF) != 0;
#else
  return (std::max(m.first_column, limits.first_column) > -std::max(m.negated_last_column, limits.negated_last_column)) |
         (std::max(m.first_row, limits.first_row) > -std::max(m.negated_last_row, limits.negated_last_row));
#endif
}

// Of the minimum of a triangle's vertex boxes.
inline PixelBox pixel_box(const VertexBox& m, int width, int height) {
  return {std::max(0, static_cast<int>(m.first_column)), std::min(width - 1, -static_cast<int>(m.negated_last_column)),
          std::max(0, static_cast<int>(m.first_row)), std::min(height - 1, -static_cast<int>(m.negated_last_row))};
}

// The union of pixel boxes (empty at first).
struct PixelBounds {
  int x0 = std::numeric_limits<int>::max(), x1 = -1, y0 = std::numeric_limits<int>::max(), y1 = -1;
  void grow(const PixelBox& b) {
    x0 = std::min(x0, b.x0), x1 = std::max(x1, b.x1), y0 = std::min(y0, b.y0), y1 = std::max(y1, b.y1);
  }
  cv::Rect rect() const { return x1 < x0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1); }
};

// Writes triangle (a, b, c) into the pixel centres of `box` it contains, as inverse depth in
// `out.depth`, where nearer than what is there; returns the centres tested. A triangle is drawn only
// when not edge-on and, on a closed mesh, facing the camera.
//
// Facing: with n = (b - a) x (c - a) in the camera frame, n . a = z_a z_b z_c s / (fx fy), s the
// signed area of the projected triangle; so on a mesh wound counter-clockwise seen from outside a
// triangle faces the camera (n . a < 0) exactly when s < 0, and on one wound inward when s > 0.
// Depth: along the rays of a plane's pixel centres 1 / z is affine in (u, v) (the header's
// z = (n . a) / (n . r) with n . r affine), so it is interpolated from the corners' 1 / z with
// screen-space barycentrics, and the z-buffer keeps the largest (the nearest), no division a pixel.
// Edge functions in double, stepped along each row; a centre on an edge counts as in.
inline double signed_area(const Corner& a, const Corner& b, const Corner& c) {
#if defined(__SSE2__)
  // The same products and difference, (u, v) in one register.
  const __m128d pa = _mm_loadu_pd(&a.u);
  const __m128d ab = _mm_sub_pd(_mm_loadu_pd(&b.u), pa), ac = _mm_sub_pd(_mm_loadu_pd(&c.u), pa);
  const __m128d p = _mm_mul_pd(ab, _mm_shuffle_pd(ac, ac, 1));
  return _mm_cvtsd_f64(p) - _mm_cvtsd_f64(_mm_unpackhi_pd(p, p));
#else
  return (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
#endif
}

// Whether the triangle of signed area `area` can be seen: not edge-on, and on a closed mesh facing
// the camera (above).
inline bool drawable(double area, MeshWinding winding) {
  return (area != 0.0) & !(winding == MeshWinding::kOutward && area > 0.0) &
         !(winding == MeshWinding::kInward && area < 0.0);
}

// For a drawable triangle of signed area `area`.
int fill(const Corner& a, const Corner& b_in, const Corner& c_in, double area, const PixelBox& box, uint8_t part,
         const DepthImages& out) {
  // Counter-clockwise on screen, so that inside is where every edge function is >= 0.
  const Corner& b = area < 0.0 ? c_in : b_in;
  const Corner& c = area < 0.0 ? b_in : c_in;
  const double inverse_area = 1.0 / std::abs(area);
  // 1 / z = A u + B v + C through the three corners.
  const double A = ((b.inverse_z - a.inverse_z) * (c.v - a.v) - (c.inverse_z - a.inverse_z) * (b.v - a.v)) * inverse_area;
  const double B = ((c.inverse_z - a.inverse_z) * (b.u - a.u) - (b.inverse_z - a.inverse_z) * (c.u - a.u)) * inverse_area;
  const double C = a.inverse_z - A * a.u - B * a.v;
  const uint8_t mask = part >= 1 && part < kPartForearm ? 255 : 0;
  // Edge function of (p, q) at (x, y): (q.u - p.u) (y - p.v) - (q.v - p.v) (x - p.u), >= 0 inside;
  // it changes by -(q.v - p.v) a column.
  const double dab = -(b.v - a.v), dbc = -(c.v - b.v), dca = -(a.v - c.v);
  for (int y = box.y0; y <= box.y1; ++y) {
    const int x = box.x0;
    double ab = (b.u - a.u) * (y - a.v) + dab * (x - a.u);
    double bc = (c.u - b.u) * (y - b.v) + dbc * (x - b.u);
    double ca = (a.u - c.u) * (y - c.v) + dca * (x - c.u);
    double w = A * x + B * y + C;
    float* inverse_depth = out.depth[y];
    uint8_t* labels = out.labels[y];
    uint8_t* masks = out.mask[y];
    // Branch-free: whether a centre is inside is as good as random on a fine mesh's small
    // triangles, so a branch would mispredict on half of them.
    for (int u = box.x0; u <= box.x1; ++u, ab += dab, bc += dbc, ca += dca, w += A) {
      const auto wf = static_cast<float>(w);
      // Inside and nearer than what is there; ties keep the first.
      const bool nearer = (ab >= 0.0) & (bc >= 0.0) & (ca >= 0.0) & (wf > inverse_depth[u]);
      // As masks: the compiler turns a select of a stored value back into a branch.
      const uint32_t keep = nearer - 1u;  // all ones where the pixel keeps what it has
      inverse_depth[u] = std::bit_cast<float>((std::bit_cast<uint32_t>(inverse_depth[u]) & keep) |
                                              (std::bit_cast<uint32_t>(wf) & ~keep));
      labels[u] = static_cast<uint8_t>((labels[u] & keep) | (part & ~keep));
      masks[u] = static_cast<uint8_t>((masks[u] & keep) | (mask & ~keep));
    }
  }
  return (box.x1 - box.x0 + 1) * (box.y1 - box.y0 + 1);
}

// The inverse depths of the region as depths (0 stays 0: no return).
void invert_depths(const cv::Rect& region, cv::Mat1f& depth) {
  for (int y = region.y; y < region.y + region.height; ++y) {
    float* d = depth[y];
    for (int x = region.x; x < region.x + region.width; ++x)
      if (d[x] > 0.0f) d[x] = 1.0f / d[x];
  }
}

// The part of triangle p with z >= kNearZ (Sutherland-Hodgman against one plane): 0, 3 or 4 vertices.
int clip_to_near_plane(const std::array<Eigen::Vector3d, 3>& p, std::array<Eigen::Vector3d, 4>& out) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& s = p[i];
    const Eigen::Vector3d& e = p[(i + 1) % 3];
    const bool s_in = s.z() >= kNearZ, e_in = e.z() >= kNearZ;
    if (s_in) out[n++] = s;
    if (s_in != e_in) out[n++] = s + (e - s) * ((kNearZ - s.z()) / (e.z() - s.z()));
  }
  return n;
}

}  // namespace

MeshWinding mesh_winding(const HandMesh& mesh) {
  const MeshTopologyReport r = check_topology(mesh);
  if (!r.watertight) return MeshWinding::kUnknown;
  return r.outward_orientation ? MeshWinding::kOutward : MeshWinding::kInward;
}

DrawnArea DepthRasterizer::draw(const VerticesF& vertices, const TrianglesI& triangles,
                                const std::vector<uint8_t>& parts, MeshWinding winding,
                                const CameraIntrinsics& camera, const DepthImages& out) {
  camera.validate();
  if (parts.size() != static_cast<size_t>(triangles.rows()))
    throw Error("rasterizer: " + std::to_string(parts.size()) + " part labels for " +
                std::to_string(triangles.rows()) + " triangles, expected one each");
  const cv::Size size(camera.width, camera.height);
  if (out.depth.size() != size || out.labels.size() != size || out.mask.size() != size)
    throw Error("rasterizer: images of another size than the camera's " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height));
  const Eigen::Index n = vertices.rows();
  if (!vertices.allFinite())
    for (Eigen::Index i = 0; i < n; ++i)
      if (!vertices.row(i).allFinite())
        throw Error("rasterizer: vertex " + std::to_string(i) + " is not finite, expected finite coordinates in m");
  corners_.resize(static_cast<size_t>(n));
  boxes_.resize(static_cast<size_t>(n));
  auto vertex = [&](int i) -> Eigen::Vector3d {
    const float* p = vertices.data() + 3 * static_cast<Eigen::Index>(i);
    return {p[0], p[1], p[2]};
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Vector3d p = vertex(static_cast<int>(i));
    const bool in_front = p.z() > kNearZ;
    p.z() = in_front ? p.z() : 1.0;  // projected but never read: its triangles are clipped
    corners_[i] = project(p, camera);
    boxes_[i] = vertex_box(corners_[i], camera);
    boxes_[i].first_column = in_front ? boxes_[i].first_column : kBehind;
  }
  PixelBounds drawn;
  const VertexBox limits{0, 0, static_cast<int16_t>(1 - camera.width), static_cast<int16_t>(1 - camera.height)};
  int cast = 0;
  const int32_t* triangle = triangles.data();
  for (Eigen::Index t = 0; t < triangles.rows(); ++t, triangle += 3) {
    const int i0 = triangle[0], i1 = triangle[1], i2 = triangle[2];
    const VertexBox m = min(boxes_[i0], boxes_[i1], boxes_[i2]);
    if (m.first_column != kBehind) {
      const Corner &a = corners_[i0], &b = corners_[i1], &c = corners_[i2];
      const double area = signed_area(a, b, c);
      // One branch for both tests: on a fine mesh about half the boxes hold no pixel centre and half
      // the triangles face away, each as good as random from one triangle to the next (the bools
      // as ints: a bitwise or of both, no short circuit).
      if (static_cast<int>(holds_no_centre(m, limits)) | static_cast<int>(!drawable(area, winding))) continue;
      const PixelBox box = pixel_box(m, camera.width, camera.height);
      drawn.grow(box);
      cast += fill(a, b, c, area, box, parts[t], out);
      continue;
    }
    // Crossing the near plane: draw what lies beyond it, as a fan of sub-triangles (of the same
    // plane and winding).
    std::array<Eigen::Vector3d, 4> clipped;
    const int k_count = clip_to_near_plane({vertex(i0), vertex(i1), vertex(i2)}, clipped);
    std::array<Corner, 4> q;
    std::array<VertexBox, 4> q_box;
    for (int k = 0; k < k_count; ++k) q[k] = project(clipped[k], camera), q_box[k] = vertex_box(q[k], camera);
    for (int k = 1; k + 1 < k_count; ++k) {
      const PixelBox box = pixel_box(min(q_box[0], q_box[k], q_box[k + 1]), camera.width, camera.height);
      const double area = signed_area(q[0], q[k], q[k + 1]);
      if (box.empty() || !drawable(area, winding)) continue;
      drawn.grow(box);
      cast += fill(q[0], q[k], q[k + 1], area, box, parts[t], out);
    }
  }
  const cv::Rect region = drawn.rect();
  invert_depths(region, out.depth);
  return {region, cast};
}

}  // namespace handforge::render
