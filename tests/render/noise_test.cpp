// Sensor noise models (render/noise/): analytic fixtures only (planes and boxes with a tiny
// ray-casting SceneQuery), no Embree. Each test checks a property a wrong model breaks.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "core/error.h"
#include "render/noise/apply_noise.h"
#include "render/noise/frame_rng.h"
#include "render/noise/noise_model.h"
#include "render/noise/structured_light.h"
#include "render/noise/time_of_flight.h"
#include "render/raycast/hand_renderer.h"
#include "render/raycast/primitive_meshes.h"

namespace handforge::render {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------------------
// Fixture: a fronto-parallel background plane and axis-aligned boxes, ray cast analytically.
struct Box {
  Eigen::Vector3f lo, hi;
  uint8_t label = 2;
};

class AnalyticScene : public SceneQuery {
 public:
  std::optional<float> plane_z;  // background plane z = plane_z, label 1
  std::vector<Box> boxes;

  // First hit: t and the normal of the hit face (facing the ray origin side).
  float hit(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_near, float t_far,
            uint8_t& label, Eigen::Vector3f& normal) const {
    float best = kInf;
    label = 0;
    if (plane_z && d.z() != 0.0f) {
      const float t = (*plane_z - o.z()) / d.z();
      if (t > t_near && t < t_far) {
        best = t;
        label = 1;
        normal = Eigen::Vector3f(0, 0, d.z() > 0 ? -1.0f : 1.0f);
      }
    }
    for (const Box& b : boxes) {
      float t0 = -kInf, t1 = kInf;
      int axis = -1;
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a) {
        if (d[a] == 0.0f) {
          if (o[a] < b.lo[a] || o[a] > b.hi[a]) miss = true;
          continue;
        }
        float ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        if (ta > t0) { t0 = ta; axis = a; }
        t1 = std::min(t1, tb);
      }
      if (miss || t0 > t1) continue;
      // Entry hit, or the exit hit when the origin is inside the box.
      const float t = t0 > t_near ? t0 : t1;
      if (t > t_near && t < t_far && t < best) {
        best = t;
        label = b.label;
        normal = Eigen::Vector3f::Zero();
        if (axis >= 0) normal[axis] = d[axis] > 0 ? -1.0f : 1.0f;
      }
    }
    return best;
  }

  void intersect(const std::vector<Eigen::Vector3f>& origins,
                 const std::vector<Eigen::Vector3f>& directions, float t_near, float t_far,
                 std::vector<float>& t, std::vector<uint8_t>& label) const override {
    t.resize(origins.size());
    label.resize(origins.size());
    Eigen::Vector3f n;
    for (size_t i = 0; i < origins.size(); ++i) t[i] = hit(origins[i], directions[i], t_near, t_far, label[i], n);
  }
};

// A scene without geometry: the rays beyond the image hit nothing, so the ray-based stages leave a
// synthetic depth image to the other stages (no emitter shadows; no sub-rays on a uniform plane).
const AnalyticScene kNoGeometry{};

struct Clean {
  cv::Mat1f depth;
  cv::Mat1b labels;
  cv::Mat3f normals;
};

// Rays through pixel centres with z = 1: the hit distance is depth (docs/design.md §5).
Clean render(const AnalyticScene& scene, const CameraIntrinsics& cam) {
  Clean c{cv::Mat1f(cam.height, cam.width, 0.0f), cv::Mat1b(cam.height, cam.width, uchar{0}),
          cv::Mat3f(cam.height, cam.width, cv::Vec3f(0, 0, 0))};
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      uint8_t label;
      Eigen::Vector3f n;
      const float t = scene.hit(Eigen::Vector3f::Zero(), cam.ray(x, y).cast<float>(), 0.0f, kInf, label, n);
      if (!std::isfinite(t)) continue;
      c.depth(y, x) = t;
      c.labels(y, x) = label;
      c.normals(y, x) = cv::Vec3f(n.x(), n.y(), n.z());
    }
  return c;
}

cv::Mat1f plane_depth(const CameraIntrinsics& cam, double z) {
  return cv::Mat1f(cam.height, cam.width, static_cast<float>(z));
}

// A structured-light model with every stage off; tests switch on the one they check.
NoiseModel quiet_structured_light() {
  NoiseModel m;
  m.kind = NoiseKind::kStructuredLight;
  auto& p = m.structured_light;
  p.disparity_step_px = 0.0;
  p.sigma_base_m = p.sigma_quad_m = 0.0;
  p.lateral_jitter_px = 0.0;
  p.dot_spacing_px = 0.0;
  return m;
}

NoiseModel quiet_tof() {
  NoiseModel m;
  m.kind = NoiseKind::kTimeOfFlight;
  m.tof.sigma_base_m = m.tof.sigma_lin_m = m.tof.sigma_quad_m = 0.0;
  m.tof.min_return_fraction = 0.0;
  return m;
}

// Noise on a depth image with the inputs every model may need: the scene (default: no geometry) and
// normals (default: zero everywhere, which never drop out at grazing angles).
cv::Mat1f noisy(const NoiseModel& m, const CameraIntrinsics& cam, const cv::Mat1f& depth,
                const SceneQuery& scene = kNoGeometry, uint64_t seed = 1, uint64_t frame = 0,
                const cv::Mat3f& normals = cv::Mat3f()) {
  const cv::Mat3f n = normals.empty() ? cv::Mat3f(depth.size(), cv::Vec3f(0, 0, 0)) : normals;
  return apply_noise(m, cam, depth, cv::Mat1b(), n, &scene, seed, frame);
}

void mean_std(const cv::Mat1f& img, double& mean, double& stddev, int& count) {
  double s = 0, s2 = 0;
  count = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (img(y, x) > 0) { s += img(y, x); ++count; }
  mean = s / count;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (img(y, x) > 0) s2 += (img(y, x) - mean) * (img(y, x) - mean);
  stddev = std::sqrt(s2 / (count - 1));
}

bool same_bytes(const cv::Mat1f& a, const cv::Mat1f& b) {
  return a.size() == b.size() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * sizeof(float)) == 0;
}

void expect_finite_nonnegative(const cv::Mat1f& img) {
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      ASSERT_TRUE(std::isfinite(img(y, x))) << x << "," << y;
      ASSERT_GE(img(y, x), 0.0f) << x << "," << y;
    }
}

// ---------------------------------------------------------------------------------------------
TEST(NoiseModel, KindNamesRoundTripAndUnknownNameThrows) {
  for (NoiseKind k : {NoiseKind::kNone, NoiseKind::kStructuredLight, NoiseKind::kTimeOfFlight})
    EXPECT_EQ(noise_kind_from_name(noise_kind_name(k)), k);
  EXPECT_EQ(noise_kind_name(NoiseKind::kStructuredLight), "structured-light");
  EXPECT_EQ(noise_kind_name(NoiseKind::kTimeOfFlight), "tof");
  try {
    noise_kind_from_name("kinect");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kinect"), std::string::npos) << e.what();
  }
}

TEST(NoiseModel, ValidateNamesTheField) {
  NoiseModel m;
  m.kind = NoiseKind::kStructuredLight;
  m.structured_light.max_range_m = 0.2;  // below min_range_m
  try {
    m.validate();
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("structured_light.max_range_m"), std::string::npos) << e.what();
  }
  m.kind = NoiseKind::kTimeOfFlight;
  m.tof.supersample = 0;
  EXPECT_THROW(m.validate(), Error);
  m.tof.supersample = 3;
  m.tof.sigma_quad_m = std::nan("");
  EXPECT_THROW(m.validate(), Error);
}

TEST(NoiseInputs, MismatchedShapesThrow) {
  const CameraIntrinsics cam;
  NoiseModel m;
  m.kind = NoiseKind::kStructuredLight;
  EXPECT_THROW(noisy(m, cam, cv::Mat1f(10, 10, 0.5f)), Error);
  const cv::Mat1f d = plane_depth(cam, 0.5);
  EXPECT_THROW(apply_noise(m, cam, d, cv::Mat1b(3, 3), cv::Mat3f(), &kNoGeometry, 1, 0), Error);
  EXPECT_THROW(apply_noise(m, cam, d, cv::Mat1b(), cv::Mat3f(3, 3), &kNoGeometry, 1, 0), Error);
}

TEST(NoiseModel, NeedsFollowTheKindAndTheSubRays) {
  NoiseModel m;
  EXPECT_FALSE(m.needs().normals || m.needs().scene || m.needs().occluder_extents);
  m.kind = NoiseKind::kStructuredLight;
  EXPECT_FALSE(m.needs().normals);
  EXPECT_TRUE(m.needs().scene && m.needs().occluder_extents);
  m.kind = NoiseKind::kTimeOfFlight;
  EXPECT_TRUE(m.needs().normals && m.needs().scene);
  EXPECT_FALSE(m.needs().occluder_extents);
  m.tof.supersample = 1;  // no sub-rays beyond the pixel's own
  EXPECT_TRUE(m.needs().normals);
  EXPECT_FALSE(m.needs().scene);
}

// apply_noise refuses a frame without an input the model needs, naming it, instead of leaving out
// the stage that would read it.
TEST(NoiseInputs, MissingNeededInputThrowsNamingIt) {
  const CameraIntrinsics cam;
  const cv::Mat1f d = plane_depth(cam, 0.5);
  const cv::Mat3f normals(d.size(), cv::Vec3f(0, 0, -1));
  auto message = [&](const NoiseModel& m, const cv::Mat3f& n, const SceneQuery* scene) -> std::string {
    try {
      apply_noise(m, cam, d, cv::Mat1b(), n, scene, 1, 0);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  NoiseModel m;
  EXPECT_EQ(message(m, cv::Mat3f(), nullptr), "");  // none needs nothing
  m.kind = NoiseKind::kStructuredLight;
  EXPECT_NE(message(m, cv::Mat3f(), nullptr).find("structured-light: scene"), std::string::npos);
  EXPECT_EQ(message(m, cv::Mat3f(), &kNoGeometry), "");
  m.kind = NoiseKind::kTimeOfFlight;
  EXPECT_NE(message(m, cv::Mat3f(), &kNoGeometry).find("tof: normals"), std::string::npos);
  EXPECT_NE(message(m, normals, nullptr).find("tof: scene"), std::string::npos);
  EXPECT_EQ(message(m, normals, &kNoGeometry), "");
  m.tof.supersample = 1;
  EXPECT_EQ(message(m, normals, nullptr), "");
}

// ---------------------------------------------------------------------------------------------
TEST(FrameRng, PureFunctionOfSeedFrameStreamIndex) {
  const FrameRng a(42, 7), b(42, 7), c(43, 7), d(42, 8);
  EXPECT_EQ(a.bits(1, 5), b.bits(1, 5));
  EXPECT_NE(a.bits(1, 5), c.bits(1, 5));
  EXPECT_NE(a.bits(1, 5), d.bits(1, 5));
  EXPECT_NE(a.bits(1, 5), a.bits(2, 5));
  EXPECT_NE(a.bits(1, 5), a.bits(1, 6));
  // Seed and frame are not interchangeable.
  EXPECT_NE(FrameRng(1, 2).key(), FrameRng(2, 1).key());
}

TEST(FrameRng, UniformAndNormalMoments) {
  const FrameRng rng(3, 0);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(9, i);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = rng.normal(9, i);
    ASSERT_TRUE(std::isfinite(z));
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.015);
  EXPECT_NEAR(sn4 / n, 3.0, 0.1);  // Gaussian kurtosis, not just any unit-variance law
}

TEST(FrameRng, NormalTailsMatchTheGaussian) {
  // The ziggurat's three paths: rectangles, wedges (|z| up to r = 3.44) and the tail beyond r.
  const FrameRng rng(5, 1);
  const int n = 400000;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0, beyond35 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = std::abs(rng.normal(11, i));
    beyond1 += z > 1.0, beyond2 += z > 2.0, beyond3 += z > 3.0, beyond35 += z > 3.5;
  }
  EXPECT_NEAR(beyond1 / double(n), 0.31731, 0.004);
  EXPECT_NEAR(beyond2 / double(n), 0.04550, 0.0015);
  EXPECT_NEAR(beyond3 / double(n), 0.0026998, 0.0004);
  EXPECT_NEAR(beyond35 / double(n), 0.00046527, 0.00015);
}

// ---------------------------------------------------------------------------------------------
// Emitter at +x: the background behind an occluder is shadowed on the side away from the emitter
// (-x, smaller u), over exactly the pixels whose segment to the emitter crosses the bar. For a bar
// wider than b (1 - zf / zb) the shadow touches the bar's image and is f b (1/zf - 1/zb) pixels wide;
// a finger-wide bar casts a detached band (the segment from the pixel next to it passes beside it).
TEST(StructuredLight, EmitterShadowLiesOnTheSideAwayFromTheEmitter) {
  const CameraIntrinsics cam;  // 320x240, f = 241
  const NoiseModel m = quiet_structured_light();
  const double b = m.structured_light.baseline_m;
  const float zb = 0.8f, zf = 0.5f, depth_extent = 0.02f;
  for (const float width : {0.016f, 0.06f}) {
    AnalyticScene scene;
    const float x0 = -0.01f, x1 = x0 + width;
    scene.plane_z = zb;
    scene.boxes.push_back({{x0, -1.0f, zf}, {x1, 1.0f, zf + depth_extent}});
    const Clean clean = render(scene, cam);
    const cv::Mat1f out = noisy(m, cam, clean.depth, scene);
    // Central projection from the emitter onto the background of the bar's x-z rectangle: an
    // interval between the images of its corners (x0, zf) and (x1, zf + depth_extent).
    auto from_emitter = [&](double x, double z) { return b + (x - b) * zb / z; };
    const double xs_lo = from_emitter(x0, zf), xs_hi = from_emitter(x1, zf + depth_extent);
    const double u_lo = cam.cx + cam.fx * xs_lo / zb;
    const double u_bar = cam.cx + cam.fx * x0 / zf;  // left image edge of the bar
    const double u_hi = std::min(cam.cx + cam.fx * xs_hi / zb, u_bar);
    ASSERT_LT(u_hi, u_bar + 1e-9);  // the band is left of the bar: away from the emitter
    if (width > b * (1 - zf / zb)) {
      EXPECT_NEAR(u_hi, u_bar, 1e-9);
      EXPECT_NEAR(u_hi - u_lo, cam.fx * b * (1.0 / zf - 1.0 / zb), 1e-6);
    } else {
      EXPECT_LT(u_hi, u_bar - 1.0);  // detached: a lit gap of at least a pixel
    }
    int shadowed = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        if (std::abs(x - u_lo) < 0.01 || std::abs(x - u_hi) < 0.01) continue;  // on the boundary
        ASSERT_GT(clean.depth(y, x), 0.0f);
        if (x > u_lo && x < u_hi) {
          ASSERT_EQ(out(y, x), 0.0f) << x << "," << y << " width " << width;
          ++shadowed;
        } else {
          ASSERT_EQ(out(y, x), clean.depth(y, x)) << x << "," << y << " width " << width;
        }
      }
    EXPECT_GT(shadowed, 8 * cam.height);
  }
}

// Self-shadowing: a surface facing away from the emitter is not lit.
TEST(StructuredLight, SurfacesFacingAwayFromTheEmitterAreShadowed) {
  const CameraIntrinsics cam;
  AnalyticScene scene;
  // A box right of the camera: the camera (x = 0) sees its left face (x = 0.02, normal -x), while
  // the emitter (x = 0.075) lies behind that face's plane, so the face is turned away from it.
  scene.boxes.push_back({{0.02f, -1.0f, 0.5f}, {0.2f, 1.0f, 0.6f}});
  const Clean clean = render(scene, cam);
  const cv::Mat1b shadow = emitter_shadow_mask(quiet_structured_light().structured_light, cam, clean.depth, scene);
  int side = 0, side_shadowed = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      if (clean.normals(y, x)[0] != -1.0f) continue;  // the left side face, seen by the camera
      ++side;
      side_shadowed += shadow(y, x) != 0;
    }
  ASSERT_GT(side, 0);
  EXPECT_EQ(side_shadowed, side);
}

TEST(StructuredLight, QuantisationStepsMatchDisparityLevels) {
  const CameraIntrinsics cam;
  NoiseModel m = quiet_structured_light();
  m.structured_light.disparity_step_px = 1.0 / 8;
  const auto& p = m.structured_light;
  const double fb = p.disparity_focal_px * p.baseline_m;
  for (double z : {0.5, 1.0}) {
    // Fronto-parallel plane: a single level, the nearest disparity level in 1/8 px.
    const cv::Mat1f out = noisy(m, cam, plane_depth(cam, z));
    const double level = std::round(fb / z * 8.0) / 8.0;
    const double expected = fb / level;
    EXPECT_NEAR(std::abs(expected - z), 0.0, 0.5 * structured_light_depth_step(p, z) + 1e-9);
    for (int y = 0; y < cam.height; y += 7)
      for (int x = 0; x < cam.width; x += 7) ASSERT_NEAR(out(y, x), expected, 1e-6 * z);
    // Tilted plane around z: every value is f b / (k / 8), and successive levels are one step apart.
    cv::Mat1f tilted(cam.height, cam.width);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x)
        tilted(y, x) = static_cast<float>(z / (1.0 - 0.3 * (x - cam.cx) / cam.fx));  // z = z0 + 0.3 X
    const cv::Mat1f q = noisy(m, cam, tilted);
    std::set<long> levels;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const double k = fb / q(y, x) * 8.0;
        ASSERT_NEAR(k, std::round(k), 2e-3) << x << "," << y;
        ASSERT_LE(std::abs(q(y, x) - tilted(y, x)), 0.5 * structured_light_depth_step(p, tilted(y, x)) * 1.01);
        levels.insert(std::lround(k));
      }
    EXPECT_GT(levels.size(), 10u);
    EXPECT_EQ(static_cast<long>(levels.size()), *levels.rbegin() - *levels.begin() + 1);  // no gaps
  }
}

// Nguyen et al. 2012: sigma(z) = 1.2 mm + 1.9 mm (z - 0.4)^2, measured as the spread of depth on a
// fronto-parallel plane; our output, quantisation included, must reproduce it.
TEST(StructuredLight, AxialSigmaOnAPlaneMatchesNguyen) {
  const CameraIntrinsics cam;
  NoiseModel m;
  m.kind = NoiseKind::kStructuredLight;
  for (double z : {0.6, 1.0, 2.0}) {
    const cv::Mat1f out = noisy(m, cam, plane_depth(cam, z), kNoGeometry, 11, 3);
    double mean, sd;
    int n;
    mean_std(out, mean, sd, n);
    EXPECT_EQ(n, cam.width * cam.height);
    const double expected = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    EXPECT_NEAR(structured_light_sigma(m.structured_light, z), expected, 1e-12);
    EXPECT_NEAR(sd, expected, 0.1 * expected) << "z = " << z;  // brief: 20 %; measured: within 3 %
    EXPECT_NEAR(mean, z, 0.25 * expected) << "z = " << z;
  }
}

TEST(StructuredLight, ThinStructuresDropWholeAndWideOnesStay) {
  const CameraIntrinsics cam;
  NoiseModel m = quiet_structured_light();
  m.structured_light.dot_spacing_px = 2.5;
  m.structured_light.thin_dropout_probability = 1.0;
  // Bars at 0.7 m over a plane at 1.0 m, widths 1..6 px, 30 px apart.
  cv::Mat1f depth = plane_depth(cam, 1.0);
  for (int wbar = 1; wbar <= 6; ++wbar)
    for (int y = 40; y < 200; ++y)
      for (int x = 30 * wbar; x < 30 * wbar + wbar; ++x) depth(y, x) = 0.7f;
  const cv::Mat1f out = noisy(m, cam, depth);
  for (int wbar = 1; wbar <= 6; ++wbar)
    for (int y = 40; y < 200; ++y)
      for (int x = 30 * wbar; x < 30 * wbar + wbar; ++x) {
        const bool end_corner = (y == 40 || y == 199) && (x == 30 * wbar || x == 31 * wbar - 1);
        if (wbar < 3) {
          ASSERT_EQ(out(y, x), 0.0f) << "width " << wbar;  // no 2.5 px disc fits anywhere
        } else if (end_corner) {
          // The opening rounds square corners off: the disc cannot reach into them.
          ASSERT_TRUE(out(y, x) == 0.0f || out(y, x) == 0.7f);
        } else {
          ASSERT_EQ(out(y, x), 0.7f) << "width " << wbar << " at " << x << "," << y;
        }
      }
  // The background around the bars is a wide surface: kept.
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if (depth(y, x) == 1.0f) {
        ASSERT_EQ(out(y, x), 1.0f) << x << "," << y;
      }
  // Probability 0.5 over many separate 2-px bars: each bar is lost or kept as a whole.
  m.structured_light.thin_dropout_probability = 0.5;
  cv::Mat1f many = plane_depth(cam, 1.0);
  for (int bar = 0; bar < 60; ++bar)
    for (int y = 20; y < 220; ++y)
      for (int x = 5 + 5 * bar; x < 7 + 5 * bar; ++x) many(y, x) = 0.6f;
  const cv::Mat1f out2 = noisy(m, cam, many, kNoGeometry, 5);
  int lost = 0;
  for (int bar = 0; bar < 60; ++bar) {
    int missing = 0;
    for (int y = 20; y < 220; ++y)
      for (int x = 5 + 5 * bar; x < 7 + 5 * bar; ++x) missing += out2(y, x) == 0.0f;
    EXPECT_TRUE(missing == 0 || missing == 400) << "bar " << bar << " partly lost: " << missing;
    lost += missing == 400;
  }
  EXPECT_GT(lost, 15);
  EXPECT_LT(lost, 45);
}

TEST(StructuredLight, LateralJitterOnlyMovesEdgePixelsBetweenTheTwoSides) {
  const CameraIntrinsics cam;
  NoiseModel m = quiet_structured_light();
  m.structured_light.lateral_jitter_px = 0.5;
  cv::Mat1f depth = plane_depth(cam, 0.8);
  const int edge = 160;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < edge; ++x) depth(y, x) = 0.5f;
  const cv::Mat1f out = noisy(m, cam, depth, kNoGeometry, 9);
  int changed = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      ASSERT_TRUE(out(y, x) == 0.5f || out(y, x) == 0.8f) << out(y, x);
      if (out(y, x) == depth(y, x)) continue;
      ASSERT_TRUE(x == edge - 1 || x == edge) << "non-edge pixel moved at " << x;
      ++changed;
    }
  // A pixel next to the edge crosses it when its shift rounds over: P(N(0, 0.5^2) >= 0.5) = 0.16.
  const double fraction = changed / (2.0 * cam.height);
  EXPECT_GT(fraction, 0.10);
  EXPECT_LT(fraction, 0.23);
}

TEST(StructuredLight, OutsideTheWorkingRangeIsMissing) {
  const CameraIntrinsics cam;
  NoiseModel m;
  m.kind = NoiseKind::kStructuredLight;
  for (double z : {0.3, 5.0}) {
    const cv::Mat1f out = noisy(m, cam, plane_depth(cam, z));
    EXPECT_EQ(cv::countNonZero(out), 0) << "z = " << z;
  }
  EXPECT_EQ(cv::countNonZero(noisy(m, cam, plane_depth(cam, 1.0))), cam.width * cam.height);
}

// ---------------------------------------------------------------------------------------------
TEST(TimeOfFlight, FlyingPixelsLieStrictlyBetweenForegroundAndBackground) {
  const CameraIntrinsics cam;
  AnalyticScene scene;
  const float zb = 1.0f, zf = 0.6f;
  scene.plane_z = zb;
  // Left edge of the bar at u = 150.1: the sub-ray columns of pixel 150, at u = 149.67, 150 and
  // 150.33, are background, background, foreground.
  const float x0 = static_cast<float>((150.1 - cam.cx) * zf / cam.fx);
  scene.boxes.push_back({{x0, -1.0f, zf}, {0.05f, 1.0f, zf + 0.05f}});
  const Clean clean = render(scene, cam);
  const NoiseModel m = quiet_tof();
  const cv::Mat1f out = noisy(m, cam, clean.depth, scene);
  int flying = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float z = out(y, x);
      if (std::abs(z - zb) < 1e-5f || std::abs(z - zf) < 1e-5f) continue;
      ASSERT_GT(z, zf) << x << "," << y;
      ASSERT_LT(z, zb) << x << "," << y;
      ++flying;
    }
  EXPECT_GE(flying, cam.height);  // at least the left edge pixel of every row
  // Pixel 150: 6 background and 3 foreground sub-returns, weighted by 1 / t^2.
  const double wb = 6.0 / (zb * zb), wf = 3.0 / (zf * zf);
  EXPECT_NEAR(out(120, 150), (wb * zb + wf * zf) / (wb + wf), 1e-5);
}

// Flying pixels against casting all S x S sub-rays of every edge pixel, for odd and even S: both with
// every sub-ray cast (the centre one is taken from the clean depth) and with only the sub-rays that
// face an edge cast, the others interpolated from the neighbours' 1 / z -- exact here, since every
// surface of the scene is a plane and every edge a straight line. (Interpolation across a crease,
// where two planes meet without a depth step, is not exact: NoiseOnHandRender measures that error.)
TEST(TimeOfFlight, FlyingPixelsEqualCastingEverySubRay) {
  const CameraIntrinsics cam;
  AnalyticScene scene;
  scene.plane_z = 1.1f;
  scene.boxes.push_back({{-0.13f, -0.07f, 0.55f}, {0.021f, 0.093f, 0.6f}});
  scene.boxes.push_back({{0.0123f, -0.2f, 0.7f}, {0.05f, 0.031f, 0.75f}});
  const Clean clean = render(scene, cam);
  NoiseModel m = quiet_tof();
  m.tof.min_return_fraction = 0.4;
  for (bool all : {true, false})
    for (int s : {1, 2, 3, 4, 5}) {
      m.tof.supersample = s;
      m.tof.cast_all_subrays = all;
      const cv::Mat1f out = tof_flying_pixels(m.tof, cam, clean.depth, scene);
      const cv::Mat1b edge = depth_edge_mask(clean.depth, m.tof.edge_jump_m);
      int checked = 0;
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
          if (!edge(y, x)) {
            ASSERT_EQ(out(y, x), clean.depth(y, x));
            continue;
          }
          double weight_sum = 0, weighted = 0;
          int hits = 0;
          for (int b = 0; b < s; ++b)
            for (int a = 0; a < s; ++a) {
              uint8_t label;
              Eigen::Vector3f n;
              const Eigen::Vector3f dir = cam.ray(x + (a + 0.5) / s - 0.5, y + (b + 0.5) / s - 0.5).cast<float>();
              const float t = scene.hit(Eigen::Vector3f::Zero(), dir, 0.0f, kInf, label, n);
              if (!std::isfinite(t)) continue;
              weight_sum += 1.0 / (double(t) * t);
              weighted += 1.0 / t;
              ++hits;
            }
          const double expected = hits > 0 && hits >= 0.4 * s * s ? weighted / weight_sum : 0.0;
          ASSERT_NEAR(out(y, x), expected, 2e-6) << "S " << s << " all " << all << " at " << x << "," << y;
          ++checked;
        }
      EXPECT_GT(checked, 500) << s;
    }
}

// Only the sub-rays that face an edge are cast: a counting scene query sees fewer rays than
// casting all, and a scene with no edge near a sub-ray's side is never asked about it.
TEST(TimeOfFlight, OnlySubRaysFacingAnEdgeAreCast) {
  struct Counting : SceneQuery {
    const SceneQuery& inner;
    mutable size_t rays = 0;
    explicit Counting(const SceneQuery& q) : inner(q) {}
    void intersect(const std::vector<Eigen::Vector3f>& o, const std::vector<Eigen::Vector3f>& d, float t0,
                   float t1, std::vector<float>& t, std::vector<uint8_t>& label) const override {
      rays += o.size();
      inner.intersect(o, d, t0, t1, t, label);
    }
  };
  const CameraIntrinsics cam;
  AnalyticScene scene;
  scene.plane_z = 1.0f;
  // A vertical bar edge: each edge pixel has its edge neighbours on one side only.
  const float x0 = static_cast<float>((150.1 - cam.cx) * 0.6 / cam.fx);
  scene.boxes.push_back({{x0, -1.0f, 0.6f}, {0.05f, 1.0f, 0.65f}});
  const Clean clean = render(scene, cam);
  NoiseModel m = quiet_tof();
  Counting all(scene), facing(scene);
  m.tof.cast_all_subrays = true;
  const cv::Mat1f reference = tof_flying_pixels(m.tof, cam, clean.depth, all);
  m.tof.cast_all_subrays = false;
  const cv::Mat1f out = tof_flying_pixels(m.tof, cam, clean.depth, facing);
  const int edge_pixels = cv::countNonZero(depth_edge_mask(clean.depth, m.tof.edge_jump_m));
  EXPECT_EQ(all.rays, static_cast<size_t>(edge_pixels) * 8);
  // Interior rows: the three sub-rays facing the bar's edge, of eight.
  EXPECT_LE(facing.rays, static_cast<size_t>(edge_pixels) * 3 + 4 * 8 * 4);
  EXPECT_GT(facing.rays, 0u);
  double worst = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) worst = std::max(worst, double(std::abs(out(y, x) - reference(y, x))));
  EXPECT_LT(worst, 2e-6);
}

// The squared-cosine test of grazing_mask against the angle itself, on random normals.
TEST(TimeOfFlight, GrazingMaskEqualsTheAngleDefinition) {
  const CameraIntrinsics cam;
  TofParams p;
  std::mt19937 gen(9);
  std::normal_distribution<float> g(0.0f, 1.0f);
  cv::Mat3f normals(cam.height, cam.width);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float scale = (x + y) % 7 == 0 ? 0.0f : 0.5f + std::abs(g(gen));  // some zero normals
      normals(y, x) = cv::Vec3f(g(gen), g(gen), g(gen)) * scale;
    }
  normals(3, 4) = cv::Vec3f(NAN, 0, 1);
  normals(5, 6) = cv::Vec3f(INFINITY, 0, 1);
  for (double limit : {60.0, 78.0, 89.0}) {
    p.grazing_dropout_deg = limit;
    const cv::Mat1b mask = grazing_mask(p, cam, normals);
    int dropped = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const cv::Vec3f& v = normals(y, x);
        const Eigen::Vector3d n(v[0], v[1], v[2]);
        if (!(n.allFinite() && n.norm() > 1e-6)) {
          ASSERT_EQ(mask(y, x), 0) << x << "," << y;
          continue;
        }
        const double incidence =
            std::acos(std::min(1.0, std::abs(n.normalized().dot(cam.ray(x, y).normalized())))) * 180 / std::numbers::pi;
        if (std::abs(incidence - limit) < 1e-6) continue;
        ASSERT_EQ(mask(y, x) == 255, incidence > limit) << x << "," << y << " incidence " << incidence;
        dropped += mask(y, x) == 255;
      }
    EXPECT_GT(dropped, 100) << limit;
  }
}

TEST(TimeOfFlight, NoReturnDoesNotPullTowardsTheRangeLimit) {
  const CameraIntrinsics cam;
  AnalyticScene scene;  // a bar and nothing behind it; its image spans u in (150.1, 169.9)
  const float z = 0.5f, x0 = static_cast<float>((150.1 - cam.cx) * z / cam.fx);
  scene.boxes.push_back({{x0, -0.05f, z}, {-x0, 0.05f, z + 0.05f}});
  const Clean clean = render(scene, cam);
  NoiseModel m = quiet_tof();
  const cv::Mat1f out = noisy(m, cam, clean.depth, scene);
  // Pixels 150 and 170 have a third of their footprint on the bar but a missing centre: they gain
  // the bar's depth when every return counts.
  EXPECT_EQ(clean.depth(120, 150), 0.0f);
  EXPECT_NEAR(out(120, 150), z, 1e-5f);
  EXPECT_NEAR(out(120, 170), z, 1e-5f);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if (out(y, x) != 0.0f) {
        ASSERT_NEAR(out(y, x), z, 1e-5f);
      }
  // With an amplitude threshold, pixels with too little of their footprint on the bar vanish.
  m.tof.min_return_fraction = 0.5;
  const cv::Mat1f thresholded = noisy(m, cam, clean.depth, scene);
  EXPECT_LT(cv::countNonZero(thresholded), cv::countNonZero(out));
  EXPECT_EQ(thresholded(120, 150), 0.0f);
  EXPECT_NEAR(thresholded(120, 151), z, 1e-5f);
}

TEST(TimeOfFlight, GrazingAnglesDropOut) {
  const CameraIntrinsics cam;
  NoiseModel m = quiet_tof();
  const double limit = m.tof.grazing_dropout_deg;
  for (double tilt : {60.0, 85.0}) {
    const double a = tilt * std::numbers::pi / 180.0;
    const cv::Vec3f n(static_cast<float>(std::sin(a)), 0.0f, static_cast<float>(-std::cos(a)));
    const cv::Mat3f normals(cam.height, cam.width, n);
    const cv::Mat1f out = noisy(m, cam, plane_depth(cam, 1.0), kNoGeometry, 1, 0, normals);
    for (int y = 0; y < cam.height; y += 3)
      for (int x = 0; x < cam.width; x += 3) {
        const Eigen::Vector3d r = cam.ray(x, y).normalized();
        const double incidence = std::acos(std::abs(r.dot(Eigen::Vector3d(n[0], n[1], n[2])))) * 180 / std::numbers::pi;
        if (std::abs(incidence - limit) < 0.1) continue;
        ASSERT_EQ(out(y, x) == 0.0f, incidence > limit) << x << "," << y << " incidence " << incidence;
      }
  }
}

TEST(TimeOfFlight, AxialSigmaGrowsWithDepthAsParametrised) {
  const CameraIntrinsics cam;
  NoiseModel m;
  m.kind = NoiseKind::kTimeOfFlight;
  for (double z : {0.5, 1.0, 3.0}) {
    const cv::Mat1f out = noisy(m, cam, plane_depth(cam, z), kNoGeometry, 2, 1);
    double mean, sd;
    int n;
    mean_std(out, mean, sd, n);
    EXPECT_NEAR(sd, tof_sigma(m.tof, z), 0.03 * tof_sigma(m.tof, z)) << "z = " << z;
    EXPECT_NEAR(mean, z, 0.05 * tof_sigma(m.tof, z));
  }
}

TEST(TimeOfFlight, OutsideTheWorkingRangeIsMissing) {
  const CameraIntrinsics cam;
  NoiseModel m;
  m.kind = NoiseKind::kTimeOfFlight;
  for (double z : {0.1, 5.0}) EXPECT_EQ(cv::countNonZero(noisy(m, cam, plane_depth(cam, z))), 0) << z;
}

// ---------------------------------------------------------------------------------------------
// A scene with every effect at once, for determinism and sanity across both models.
struct FullScene {
  AnalyticScene scene;
  Clean clean;
  CameraIntrinsics cam;
  FullScene() {
    scene.plane_z = 0.9f;
    for (int k = 0; k < 5; ++k) {
      const float x = -0.06f + 0.025f * k, w = 0.004f + 0.003f * k;  // finger-like bars
      scene.boxes.push_back({{x, -0.12f, 0.55f}, {x + w, 0.04f, 0.57f}, static_cast<uint8_t>(2 + k)});
    }
    scene.boxes.push_back({{-0.07f, 0.04f, 0.56f}, {0.07f, 0.2f, 0.6f}, 10});  // "palm"
    clean = render(scene, cam);
  }
};

// The vectorised edge mask against its definition, on images with holes, steps and slopes.
TEST(ApplyNoise, DepthEdgeMaskEqualsTheNeighbourDefinition) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> depth(0.3f, 1.2f), slope(-0.004f, 0.004f);
  for (int trial = 0; trial < 6; ++trial) {
    const int w = 7 + trial * 9, h = 5 + trial * 7;
    cv::Mat1f d(h, w, 0.0f);
    const float base = depth(gen), sx = slope(gen), sy = slope(gen);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) d(y, x) = base + sx * x + sy * y;
    // Random blocks nearer or missing.
    std::uniform_int_distribution<int> px(0, w - 1), py(0, h - 1);
    for (int b = 0; b < 4; ++b) {
      const int x0 = px(gen), y0 = py(gen), x1 = std::min(w, x0 + 1 + px(gen) / 2), y1 = std::min(h, y0 + 1 + py(gen) / 2);
      const float z = b % 2 == 0 ? 0.0f : depth(gen);
      d(cv::Range(y0, y1), cv::Range(x0, x1)).setTo(z);
    }
    // Odd trials: nothing valid outside a random rectangle (the mask works in the valid pixels'
    // bounding box), which touches the image border in some of them.
    if (trial % 2 == 1) {
      const int x0 = px(gen) / 2, y0 = py(gen) / 2, x1 = std::min(w, x0 + 2 + px(gen)), y1 = std::min(h, y0 + 2 + py(gen));
      cv::Mat1f kept(h, w, 0.0f);
      d(cv::Range(y0, y1), cv::Range(x0, x1)).copyTo(kept(cv::Range(y0, y1), cv::Range(x0, x1)));
      d = kept;
      cv::Rect expected;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (d(y, x) > 0.0f) expected |= cv::Rect(x, y, 1, 1);
      ASSERT_EQ(valid_bounds(d), expected) << "trial " << trial;
    }
    for (double jump : {0.002, 0.015, 0.3}) {
      const cv::Mat1b mask = depth_edge_mask(d, jump);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          bool edge = false;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = x + dx, ny = y + dy;
              if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
              const float a = d(y, x), b = d(ny, nx);
              if ((a > 0) != (b > 0) || (a > 0 && std::abs(double(a) - double(b)) > jump)) edge = true;
            }
          ASSERT_EQ(mask(y, x), edge ? 255 : 0) << "trial " << trial << " jump " << jump << " at " << x << "," << y;
        }
    }
  }
}

TEST(ApplyNoise, SameSeedSameBytesOtherSeedOrFrameDiffers) {
  const FullScene f;
  for (NoiseKind kind : {NoiseKind::kStructuredLight, NoiseKind::kTimeOfFlight}) {
    NoiseModel m;
    m.kind = kind;
    const cv::Mat1f a = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 7, 3);
    const cv::Mat1f b = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 7, 3);
    const cv::Mat1f c = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 8, 3);
    const cv::Mat1f d = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 7, 4);
    EXPECT_TRUE(same_bytes(a, b)) << noise_kind_name(kind);
    EXPECT_FALSE(same_bytes(a, c)) << noise_kind_name(kind);
    EXPECT_FALSE(same_bytes(a, d)) << noise_kind_name(kind);
    cv::Mat1f single;
    {
      const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      single = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 7, 3);
    }
    EXPECT_TRUE(same_bytes(a, single)) << noise_kind_name(kind) << ": thread count changed the bytes";
    expect_finite_nonnegative(a);
  }
}

TEST(ApplyNoise, NonFiniteInputBecomesMissingNeverNaN) {
  FullScene f;
  cv::Mat1f depth = f.clean.depth.clone();
  depth(10, 10) = std::numeric_limits<float>::quiet_NaN();
  depth(100, 150) = kInf;
  depth(101, 150) = -kInf;
  depth(102, 150) = -0.5f;
  cv::Mat3f normals = f.clean.normals.clone();
  normals(100, 160) = cv::Vec3f(std::nanf(""), 0, 0);
  for (NoiseKind kind : {NoiseKind::kNone, NoiseKind::kStructuredLight, NoiseKind::kTimeOfFlight}) {
    NoiseModel m;
    m.kind = kind;
    const cv::Mat1f out = apply_noise(m, f.cam, depth, f.clean.labels, normals, &f.scene, 1, 0);
    expect_finite_nonnegative(out);
    if (kind == NoiseKind::kNone) {
      EXPECT_EQ(out(10, 10), 0.0f);
      EXPECT_EQ(out(100, 150), 0.0f);
      EXPECT_EQ(out(102, 150), 0.0f);
    }
  }
}

TEST(ApplyNoise, NoneKeepsTheCleanDepth) {
  const FullScene f;
  const cv::Mat1f out = apply_noise(NoiseModel{}, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 1, 0);
  EXPECT_TRUE(same_bytes(out, f.clean.depth));
}

TEST(ApplyNoise, StructuredLightOnFingersGivesShadowsAndKeepsMostOfTheHand) {
  const FullScene f;
  NoiseModel m;
  m.kind = NoiseKind::kStructuredLight;
  const cv::Mat1f out = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 1, 0);
  int fg = 0, fg_kept = 0, shadow_left = 0, shadow_right = 0;
  for (int y = 0; y < f.cam.height; ++y)
    for (int x = 1; x + 1 < f.cam.width; ++x) {
      if (f.clean.labels(y, x) >= 2) {
        ++fg;
        fg_kept += out(y, x) > 0;
      }
      // Background pixels lost right next to a finger: on which side of it?
      if (f.clean.labels(y, x) == 1 && out(y, x) == 0.0f) {
        shadow_left += f.clean.labels(y, x + 1) >= 2;   // finger to the right: shadow on its left
        shadow_right += f.clean.labels(y, x - 1) >= 2;  // finger to the left
      }
    }
  EXPECT_GT(fg_kept, 0.8 * fg);
  EXPECT_GT(shadow_left, 50);
  EXPECT_LT(shadow_right, shadow_left / 5);  // only jitter puts holes on the emitter side
}

// ---------------------------------------------------------------------------------------------
// The same properties through the real Embree scene of HandRenderer (capsule hand, wall behind).
struct HandFixture {
  CameraIntrinsics cam;
  HandRenderer renderer{make_capsule_hand_model({}, 12)};
  HandRenderResult result;
  static constexpr double kWall = 0.8;
  HandFixture() {
    HandPose pose;
    pose.translation = {0.0, 0.08, 0.5};
    HandRenderOptions options;
    options.render.normals = true;
    options.background_depth_m = kWall;
    result = renderer.render(pose, std::nullopt, cam, options);
  }
  bool hand(int y, int x) const { return result.image.mask(y, x) != 0; }
};

TEST(NoiseOnHandRender, StructuredLightShadowsLieLeftOfTheHand) {
  const HandFixture f;
  const cv::Mat1f& clean = f.result.image.depth;
  const NoiseModel m = quiet_structured_light();
  const cv::Mat1f out = apply_noise(m, f.cam, clean, f.result.image.labels, f.result.image.normals,
                                    &f.renderer.scene(), 1, 0);
  // Widest possible shadow: from the nearest hand depth to the wall.
  double z_near = kInf;
  for (int y = 0; y < clean.rows; ++y)
    for (int x = 0; x < clean.cols; ++x)
      if (f.hand(y, x)) z_near = std::min<double>(z_near, clean(y, x));
  const int reach = static_cast<int>(std::ceil(f.cam.fx * m.structured_light.baseline_m *
                                               (1.0 / z_near - 1.0 / HandFixture::kWall))) + 2;
  int wall_lost = 0, hand_px = 0, hand_lost = 0;
  for (int y = 0; y < clean.rows; ++y)
    for (int x = 0; x < clean.cols; ++x) {
      ASSERT_GT(clean(y, x), 0.0f);  // hand or wall everywhere
      if (f.hand(y, x)) {
        ++hand_px;
        hand_lost += out(y, x) == 0.0f;
        continue;
      }
      if (out(y, x) != 0.0f) {
        ASSERT_EQ(out(y, x), clean(y, x));
        continue;
      }
      ++wall_lost;
      // A shadow on the wall has the occluding hand to its right (towards the emitter), within reach.
      bool hand_to_the_right = false;
      for (int k = 1; k <= reach && x + k < clean.cols && !hand_to_the_right; ++k) hand_to_the_right = f.hand(y, x + k);
      ASSERT_TRUE(hand_to_the_right) << "wall pixel " << x << "," << y << " lost without a hand to its right";
    }
  EXPECT_GT(wall_lost, 500);
  // Only the flanks turned away from the emitter and the parts hidden behind other fingers go dark.
  EXPECT_GT(hand_lost, 0);
  EXPECT_LT(hand_lost, 0.3 * hand_px);
}

// The same scene without its knowledge of the occluders' row extents: every pixel gets a shadow ray.
class UncheckedScene : public SceneQuery {
 public:
  explicit UncheckedScene(const SceneQuery& scene) : scene_(scene) {}
  void intersect(const std::vector<Eigen::Vector3f>& o, const std::vector<Eigen::Vector3f>& d, float t0,
                 float t1, std::vector<float>& t, std::vector<uint8_t>& label) const override {
    scene_.intersect(o, d, t0, t1, t, label);
  }

 private:
  const SceneQuery& scene_;
};

TEST(NoiseOnHandRender, ShadowRaysSkippedByRowExtentChangeNothing) {
  const HandFixture f;
  const UncheckedScene unchecked(f.renderer.scene());
  for (double baseline : {0.075, -0.075}) {
    StructuredLightParams p = quiet_structured_light().structured_light;
    p.baseline_m = baseline;
    const cv::Mat1b a = emitter_shadow_mask(p, f.cam, f.result.image.depth, f.renderer.scene());
    const cv::Mat1b b = emitter_shadow_mask(p, f.cam, f.result.image.depth, unchecked);
    EXPECT_GT(cv::countNonZero(b), 100);
    EXPECT_EQ(cv::countNonZero(a != b), 0) << "baseline " << baseline;
  }
}

// The opening of thin_structure_mask() evaluated at every pixel, without its edge pre-filter.
cv::Mat1b thin_structures_brute_force(double diameter, double jump, const cv::Mat1f& depth) {
  const int r = static_cast<int>(std::floor(0.5 * diameter));
  std::vector<cv::Point> disc;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= 0.25 * diameter * diameter) disc.emplace_back(dx, dy);
  const cv::Rect image(0, 0, depth.cols, depth.rows);
  cv::Mat1b core(depth.size(), uchar{0}), thin(depth.size(), uchar{0});
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      const double z = depth(y, x);
      bool blocked = !(z > 0.0);
      for (const cv::Point& o : disc)
        if (image.contains({x + o.x, y + o.y})) {
          const double n = depth(y + o.y, x + o.x);
          blocked |= !(n > 0.0) || n > z + jump;
        }
      core(y, x) = blocked ? 0 : 255;
    }
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x) {
      if (!(depth(y, x) > 0.0f)) continue;
      bool supported = false;
      for (const cv::Point& o : disc)
        if (image.contains({x + o.x, y + o.y}) && core(y + o.y, x + o.x))
          supported |= std::abs(depth(y + o.y, x + o.x) - depth(y, x)) <= jump;
      thin(y, x) = supported ? 0 : 255;
    }
  return thin;
}

TEST(NoiseOnHandRender, ThinStructureMaskEqualsTheOpeningAtEveryPixel) {
  const HandFixture f;
  for (double diameter : {2.5, 4.0, 7.0}) {
    StructuredLightParams p = quiet_structured_light().structured_light;
    p.dot_spacing_px = diameter;
    // Slanted surfaces too: a depth ramp along x added to the hand and wall.
    cv::Mat1f depth = f.result.image.depth.clone();
    for (int y = 0; y < depth.rows; ++y)
      for (int x = 0; x < depth.cols; ++x)
        if (depth(y, x) > 0.0f) depth(y, x) += 0.004f * x;
    const cv::Mat1b fast = thin_structure_mask(p, depth);
    const cv::Mat1b brute = thin_structures_brute_force(diameter, p.edge_jump_m, depth);
    EXPECT_GT(cv::countNonZero(brute), 0) << diameter;
    EXPECT_EQ(cv::countNonZero(fast != brute), 0) << "disc diameter " << diameter;
  }
}

// Sub-rays that face no edge are interpolated, not cast: exact on planes (TimeOfFlight tests), and on
// the curved capsules of a hand in front of a wall within a fraction of the mixing itself.
TEST(NoiseOnHandRender, InterpolatedSubRaysStayCloseToCastingThemAll) {
  const HandFixture f;
  const cv::Mat1f& clean = f.result.image.depth;
  TofParams p = quiet_tof().tof;
  p.cast_all_subrays = true;
  const cv::Mat1f all = tof_flying_pixels(p, f.cam, clean, f.renderer.scene());
  p.cast_all_subrays = false;
  const cv::Mat1f facing = tof_flying_pixels(p, f.cam, clean, f.renderer.scene());
  const cv::Mat1b edge = depth_edge_mask(clean, p.edge_jump_m);
  std::vector<double> error;
  int mixed = 0;
  for (int y = 0; y < clean.rows; ++y)
    for (int x = 0; x < clean.cols; ++x) {
      if (!edge(y, x)) {
        ASSERT_EQ(facing(y, x), clean(y, x));
        continue;
      }
      ASSERT_EQ(facing(y, x) > 0.0f, all(y, x) > 0.0f) << x << "," << y;
      error.push_back(std::abs(double(facing(y, x)) - all(y, x)));
      mixed += std::abs(all(y, x) - clean(y, x)) > 0.02f;
    }
  ASSERT_GT(error.size(), 300u);
  std::sort(error.begin(), error.end());
  const double mean = std::accumulate(error.begin(), error.end(), 0.0) / error.size();
  const long beyond_5mm = error.end() - std::upper_bound(error.begin(), error.end(), 0.005);
  // Measured: mean 0.15 mm, p99 0.73 mm, 4 of 1,452 pixels beyond 5 mm (a sub-pixel gap that only a
  // cast sub-ray sees), against 444 pixels the mixing moves by more than 20 mm.
  EXPECT_LT(mean, 0.0003);
  EXPECT_LT(error[error.size() * 99 / 100], 0.0015);
  EXPECT_LT(beyond_5mm, static_cast<long>(error.size() / 100));
  EXPECT_GT(mixed, 300);
}

TEST(NoiseOnHandRender, TimeOfFlightMixesOnlyDepthsOfThePixelFootprint) {
  const HandFixture f;
  const cv::Mat1f& clean = f.result.image.depth;
  NoiseModel m = quiet_tof();
  // Zero normals keep every pixel (no grazing dropout): this test is about the mixing.
  const cv::Mat3f no_normals(clean.size(), cv::Vec3f(0, 0, 0));
  const cv::Mat1f out = apply_noise(m, f.cam, clean, f.result.image.labels, no_normals, &f.renderer.scene(), 1, 0);
  int flying = 0;
  for (int y = 1; y + 1 < clean.rows; ++y)
    for (int x = 1; x + 1 < clean.cols; ++x) {
      if (out(y, x) == clean(y, x)) continue;
      double lo = kInf, hi = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          lo = std::min<double>(lo, clean(y + dy, x + dx));
          hi = std::max<double>(hi, clean(y + dy, x + dx));
        }
      // Sub-rays lie within a third of a pixel of the centre: their depths are those of the 3x3
      // neighbourhood, up to the curvature of the capsules.
      ASSERT_GE(out(y, x), lo - 0.005) << x << "," << y;
      ASSERT_LE(out(y, x), hi + 0.005) << x << "," << y;
      flying += out(y, x) > clean(y, x) + 0.02 || out(y, x) < clean(y, x) - 0.02;
    }
  EXPECT_GT(flying, 100);
  // With the grazing-angle dropout, the capsules' silhouettes (seen edge-on) lose pixels.
  NoiseModel g = quiet_tof();
  const cv::Mat1f grazed = apply_noise(g, f.cam, clean, f.result.image.labels, f.result.image.normals,
                                       &f.renderer.scene(), 1, 0);
  EXPECT_LT(cv::countNonZero(grazed), cv::countNonZero(out));
}

// supersample 1 has no flying pixels: it needs no scene, the frame is the same without one, and it
// differs from supersample 3's at the edges.
TEST(TimeOfFlight, SupersampleOneHasNoFlyingPixels) {
  const FullScene f;
  NoiseModel m;
  m.kind = NoiseKind::kTimeOfFlight;
  m.tof.supersample = 1;
  const cv::Mat1f one = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 7, 3);
  const cv::Mat1f sceneless = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, nullptr, 7, 3);
  EXPECT_TRUE(same_bytes(one, sceneless));
  m.tof.supersample = 3;
  const cv::Mat1f three = apply_noise(m, f.cam, f.clean.depth, f.clean.labels, f.clean.normals, &f.scene, 7, 3);
  EXPECT_FALSE(same_bytes(one, three));
}

}  // namespace
}  // namespace handforge::render
