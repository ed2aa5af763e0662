#include "render/noise/structured_light.h"

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/rounding.h"
#include "render/noise/apply_noise.h"

namespace handforge::render {

namespace {

// Random streams of this model (FrameRng "stream" argument); indices are raster pixel indices.
enum Stream : uint64_t { kJitterX = 0x5101, kJitterY = 0x5102, kAxial = 0x5103, kThinDrop = 0x5104 };

// The shadow ray starts this far from the surface point towards the emitter, so it does not hit
// the surface it starts on (depth is a float: its error at 4 m is ~0.5 um, far below this).
constexpr float kShadowRayOffsetM = 1e-3f;

// Offsets of a disc of the given diameter (pixels), centre included.
std::vector<cv::Point> disc_offsets(double diameter) {
  const double r2 = 0.25 * diameter * diameter;
  const int r = static_cast<int>(std::floor(0.5 * diameter));
  std::vector<cv::Point> offsets;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r2) offsets.emplace_back(dx, dy);
  return offsets;
}

template <typename F>
void for_rows(int rows, F&& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y < r.end(); ++y) body(y);
  });
}

}  // namespace

double structured_light_sigma(const StructuredLightParams& params, double z) {
  const double dz = z - params.sigma_z0_m;
  return params.sigma_base_m + params.sigma_quad_m * dz * dz;
}

double structured_light_depth_step(const StructuredLightParams& params, double z) {
  // dz/dd = -z^2 / (f b): one disparity step at depth z spans this much depth.
  return z * z * params.disparity_step_px / (params.disparity_focal_px * params.baseline_m);
}

double quantise_structured_light_depth(const StructuredLightParams& params, double z) {
  if (!(z > 0.0)) return 0.0;
  const double fb = params.disparity_focal_px * params.baseline_m;
  double d = fb / z;
  if (params.disparity_step_px > 0.0)
    d = round_half_away(d / params.disparity_step_px) * params.disparity_step_px;
  return d > 0.0 ? fb / d : 0.0;
}

cv::Mat1b emitter_shadow_mask(const StructuredLightParams& params, const CameraIntrinsics& camera,
                              const cv::Mat1f& depth, const SceneQuery& scene) {
  const Eigen::Vector3f emitter(static_cast<float>(params.baseline_m), 0.0f, 0.0f);
  std::vector<Eigen::Vector3f> origins, directions;
  std::vector<int> pixel;
  const double b = params.baseline_m;
  for (int y = 0; y < depth.rows; ++y) {
    // The segment from the point seen at (x, y), depth z, to the emitter (b, 0, 0) projects onto row
    // y: its point at depth z' lies at u = x + fx b (1/z' - 1/z). An occluder is nearer than z and no
    // nearer than the scene's nearest occluding depth z_min, so it lies on row y within
    // u in [x, x + fx b (1/z_min - 1/z)] (b > 0; mirrored for b < 0). Pixels whose interval misses
    // the occluders' extent on the row need no ray (exact: HandRenderer bounds every hand and
    // forearm triangle, and the background plane, the farthest surface, occludes nothing).
    float lo = -INFINITY, hi = INFINITY, z_min = 0.0f;
    const bool known = scene.occluder_row_extent(y, lo, hi, z_min);
    if (known && lo > hi) continue;
    for (int x = 0; x < depth.cols; ++x) {
      const float z = depth(y, x);
      if (!(z > 0.0f)) continue;
      if (known && z_min > 0.0f) {
        // One pixel of slack on each side covers the float rounding of u and of the reach.
        const double reach = camera.fx * std::abs(b) * std::max(0.0, 1.0 / z_min - 1.0 / z) + 1.0;
        const double near_u = b >= 0.0 ? x - 1.0 : x - reach, far_u = b >= 0.0 ? x + reach : x + 1.0;
        if (hi < near_u || lo > far_u) continue;
      }
      const Eigen::Vector3f p = camera.unproject(x, y, z).cast<float>();
      const Eigen::Vector3f to_emitter = emitter - p;
      const float length = to_emitter.norm();
      if (!(length > kShadowRayOffsetM)) continue;  // a point at the emitter sees it
      const Eigen::Vector3f origin = p + to_emitter * (kShadowRayOffsetM / length);
      origins.push_back(origin);
      // Unnormalised: t in (0, 1) is exactly the segment from the (offset) point to the emitter.
      directions.push_back(emitter - origin);
      pixel.push_back(y * depth.cols + x);
    }
  }
  cv::Mat1b shadow(depth.size(), uchar{0});
  if (origins.empty()) return shadow;
  std::vector<float> t;
  std::vector<uint8_t> label;
  scene.intersect(origins, directions, 0.0f, 1.0f, t, label);
  for (size_t k = 0; k < pixel.size(); ++k)
    if (k < t.size() && std::isfinite(t[k]) && t[k] < 1.0f) shadow(pixel[k] / depth.cols, pixel[k] % depth.cols) = 255;
  return shadow;
}

cv::Mat1b thin_structure_mask(const StructuredLightParams& params, const cv::Mat1f& depth) {
  cv::Mat1b thin(depth.size(), uchar{0});
  if (params.dot_spacing_px <= 0.0) return thin;
  const std::vector<cv::Point> disc = disc_offsets(params.dot_spacing_px);
  const int w = depth.cols, h = depth.rows;
  const double jump = params.edge_jump_m;
  auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  // Only pixels near an edge can fail the disc test below: a disc neighbour that is missing or more
  // than `jump` behind, at most r 8-connected steps away, forces a step that changes validity or
  // depth by more than jump / r on the way, and both pixels of such a step are in this mask. So the
  // candidates are that mask grown by r (a square), and every other valid pixel is core and kept.
  const int r = static_cast<int>(std::floor(0.5 * params.dot_spacing_px));
  cv::Mat1b candidate = depth_edge_mask(depth, jump / std::max(r, 1));
  if (r > 0) cv::dilate(candidate, candidate, cv::getStructuringElement(cv::MORPH_RECT, {2 * r + 1, 2 * r + 1}));
  // Erosion: a pixel is core if its whole disc is on its surface or in front of it. The image
  // border does not block: a structure cut by the border is not thin because of it.
  cv::Mat1b core(depth.size(), uchar{0});
  for_rows(h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const double z = depth(y, x);
      if (!(z > 0.0)) continue;
      bool blocked = false;
      if (candidate(y, x))
        for (const cv::Point& o : disc) {
          const int nx = x + o.x, ny = y + o.y;
          if (!inside(nx, ny)) continue;
          const double n = depth(ny, nx);
          if (!(n > 0.0) || n > z + jump) { blocked = true; break; }
        }
      core(y, x) = blocked ? 0 : 255;
    }
  });
  // Dilation restricted to the surface: a pixel is kept if a core pixel of its own surface lies
  // within its disc (a core pixel keeps itself); the rest of the valid pixels form the thin structures.
  for_rows(h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const double z = depth(y, x);
      if (!(z > 0.0) || core(y, x)) continue;
      bool supported = false;
      for (const cv::Point& o : disc) {
        const int nx = x + o.x, ny = y + o.y;
        if (!inside(nx, ny) || !core(ny, nx)) continue;
        if (std::abs(depth(ny, nx) - z) <= jump) { supported = true; break; }
      }
      thin(y, x) = supported ? 0 : 255;
    }
  });
  return thin;
}

namespace {

// Stage 2, thin structures (thesis §5.2 noise type 2, Fig. 5.1): one draw per connected structure
// of the clean depth, keyed by its first pixel in raster order, so the decision does not depend on
// label numbering. Dropped structures become missing in `seen`.
void drop_thin_structures(const StructuredLightParams& params, const cv::Mat1f& depth, const FrameRng& rng,
                          cv::Mat1f& seen) {
  if (!(params.dot_spacing_px > 0.0 && params.thin_dropout_probability > 0.0)) return;
  const int w = depth.cols, h = depth.rows;
  const cv::Mat1b thin = thin_structure_mask(params, depth);
  cv::Mat1i component;
  const int count = cv::connectedComponents(thin, component, 8, CV_32S);
  std::vector<int64_t> first(count, std::numeric_limits<int64_t>::max());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int c = component(y, x);
      if (c > 0) first[c] = std::min<int64_t>(first[c], int64_t{y} * w + x);
    }
  std::vector<uchar> drop(count, 0);
  for (int c = 1; c < count; ++c)
    drop[c] = rng.uniform(kThinDrop, static_cast<uint64_t>(first[c])) < params.thin_dropout_probability;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (drop[component(y, x)]) seen(y, x) = 0.0f;
}

// Stage 3, lateral jitter: the correlation window straddling an edge locks onto either side, so
// edge pixels take the value of a randomly displaced neighbour (Khoshelham & Elberink 2012).
cv::Mat1f jitter_edges(const StructuredLightParams& params, const cv::Mat1f& seen, const FrameRng& rng) {
  cv::Mat1f measured = seen.clone();
  if (!(params.lateral_jitter_px > 0.0)) return measured;
  const int w = seen.cols, h = seen.rows;
  const cv::Mat1b edge = depth_edge_mask(seen, params.edge_jump_m);
  const RngStream jitter_x = rng.stream(kJitterX), jitter_y = rng.stream(kJitterY);
  for_rows(h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      if (!edge(y, x)) continue;
      const uint64_t index = static_cast<uint64_t>(y) * w + x;
      const double dx = params.lateral_jitter_px * jitter_x.normal(index);
      const double dy = params.lateral_jitter_px * jitter_y.normal(index);
      const int sx = std::clamp(static_cast<int>(std::lround(x + dx)), 0, w - 1);
      const int sy = std::clamp(static_cast<int>(std::lround(y + dy)), 0, h - 1);
      measured(y, x) = seen(sy, sx);
    }
  });
  return measured;
}

// Stage 4, axial noise in disparity, then quantisation. sigma(z) of Nguyen et al. is the total
// spread of real Kinect depth, quantisation included, so the Gaussian gets the rest of the variance:
// sigma_g^2 = sigma^2 - q^2 / 12 (a rounding error uniform over one step q has variance q^2 / 12).
// Per pixel one division for 1 / z and one for the depth of the quantised disparity: with a
// background plane this loop runs on all 76,800 pixels of a 320x240 frame.
cv::Mat1f disparity_noise(const StructuredLightParams& params, const cv::Mat1f& measured, const FrameRng& rng) {
  const int w = measured.cols, h = measured.rows;
  const double fb = params.disparity_focal_px * params.baseline_m;
  const double step = params.disparity_step_px;
  const double per_step = step > 0.0 ? 1.0 / step : 0.0;
  const double step_per_fb = step / fb;  // structured_light_depth_step(z) = z^2 step / (f b)
  cv::Mat1f out(measured.size(), 0.0f);
  const RngStream axial = rng.stream(kAxial);
  for_rows(h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const double z = measured(y, x);
      if (!(z > 0.0)) continue;
      const double inverse_z = 1.0 / z;
      const double sigma = structured_light_sigma(params, z);
      const double q = z * z * step_per_fb;
      const double variance_g = sigma * sigma - q * q / 12.0;
      double d = fb * inverse_z;
      if (variance_g > 0.0) {
        const double sigma_d = std::sqrt(variance_g) * d * inverse_z;  // first order: |dd/dz| = f b / z^2
        d += sigma_d * axial.normal(static_cast<uint64_t>(y) * w + x);
      }
      if (step > 0.0) d = round_half_away(d * per_step) * step;
      const double zq = d > 0.0 ? fb / d : 0.0;
      out(y, x) = std::isfinite(zq) ? static_cast<float>(zq) : 0.0f;
    }
  });
  return out;
}

}  // namespace

cv::Mat1f apply_structured_light(const StructuredLightParams& params, const CameraIntrinsics& camera,
                                 const cv::Mat1f& depth, const SceneQuery& scene, const FrameRng& rng) {
  // What the correlation stage "sees" before noise: clean depth minus shadows and lost structures.
  cv::Mat1f seen = depth.clone();
  // 1. Emitter shadows (thesis §5.2 noise type 1: "shadow around boundaries").
  seen.setTo(0.0f, emitter_shadow_mask(params, camera, depth, scene));
  // 2. Thin-structure dropout, 3. lateral edge jitter, 4. axial noise and quantisation.
  drop_thin_structures(params, depth, rng, seen);
  cv::Mat1f out = disparity_noise(params, jitter_edges(params, seen, rng), rng);
  // 5. Working range of the sensor, on the measured value.
  apply_working_range(out, params.min_range_m, params.max_range_m);
  return out;
}

}  // namespace handforge::render
