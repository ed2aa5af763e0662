#include <gtest/gtest.h>

#include "tests/support/error_of.h"

#include <cmath>
#include <functional>
#include <set>

#include "core/error.h"
#include "render/camera/camera.h"
#include "render/camera/pixel_rays.h"
#include "tests/support/cli.h"
#include "render/sensor/camera_presets.h"

namespace handforge::render {
namespace {

using handforge::testing::error_of;

TEST(CameraValidate, AcceptsTheDefaultAndRejectsBadFields) {
  EXPECT_NO_THROW(CameraIntrinsics{}.validate());
  CameraIntrinsics k;
  k.fx = 0.0;
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.fx: 0"), std::string::npos);
  k = {};
  k.fy = -240.0;
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.fy"), std::string::npos);
  k = {};
  k.fx = NAN;
  EXPECT_THROW(k.validate(), Error);
  k = {};
  k.width = 0;
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.width: 0"), std::string::npos);
  k = {};
  k.height = 0;
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.height"), std::string::npos);
  k = {};
  k.cx = 1e6;  // far outside any image: a unit mistake
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.cx"), std::string::npos);
  k = {};
  k.cy = INFINITY;
  EXPECT_THROW(k.validate(), Error);
}

// Focal lengths are bounded relative to the image size: a near-zero one gives ray directions beyond
// float range, on which the ray caster asserts.
TEST(CameraValidate, FocalLengthsOutsideASaneRangeAreRefused) {
  CameraIntrinsics k;
  k.fx = 1e-20;
  EXPECT_EQ(error_of([&] { k.validate(); }),
            "camera.fx: 1e-20, expected a finite focal length in [16, 320000] pixels for width 320 (0.05 to 1000 image widths)");
  k = {};
  k.fy = 1e-300;
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.fy: 1e-300, expected a finite focal length in [12, 240000]"),
            std::string::npos);
  k = {};
  k.fx = 1e9;
  EXPECT_NE(error_of([&] { k.validate(); }).find("camera.fx: 1e+09"), std::string::npos);
  // The ray tables check every direction themselves, for intrinsics that skipped validate().
  k = {};
  k.fy = 1e-20;
  EXPECT_NE(error_of([&] { PixelRays rays(k); }).find("camera.fy: 1e-20 gives a ray direction of"), std::string::npos);
  EXPECT_NO_THROW(PixelRays(CameraIntrinsics{}, 4, {-0.25, 0.25}));
}

TEST(CameraValidate, RenderRefusesATinyFocalLengthWithOneLine) {
  for (const char* option : {"--fx 1e-20", "--fy 1e-300"}) {
    const handforge::testing::CliResult r = handforge::testing::run_cli(
        std::string("render --posture open --out ") + ::testing::TempDir() + "tiny_focal " + option);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(r.error_is_one_line()) << r.err;
    EXPECT_NE(r.err.find(std::string("camera.f") + option[3]), std::string::npos) << r.err;
  }
}

TEST(CameraValidate, ProjectAndRayAreInverse) {
  const CameraIntrinsics k;
  const Eigen::Vector3d p(0.03, -0.02, 0.45);
  const Eigen::Vector2d uv = k.project(p);
  EXPECT_NEAR((k.unproject(uv.x(), uv.y(), p.z()) - p).norm(), 0.0, 1e-12);
  EXPECT_EQ(k.ray(k.cx, k.cy), Eigen::Vector3d(0, 0, 1));
}

TEST(CameraPresets, AllValidUniqueAndWithARange) {
  std::set<std::string> names;
  for (const CameraPreset& p : camera_presets()) {
    EXPECT_NO_THROW(p.intrinsics.validate()) << p.name;
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate " << p.name;
    EXPECT_GT(p.min_range_m, 0.0) << p.name;
    EXPECT_GT(p.max_range_m, p.min_range_m) << p.name;
    EXPECT_NE(p.noise.kind, NoiseKind::kNone) << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
  for (const char* n : {"icvl", "nyu", "msra", "primesense", "kinect-v1", "xtion", "kinect-v2",
                        "sr300", "d415", "d435", "senz3d", "azure-kinect-nfov"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST(CameraPresets, DatasetIntrinsicsAreThePublishedOnes) {
  const CameraIntrinsics icvl{320, 240, 240.99, 240.96, 160.0, 120.0};
  EXPECT_EQ(camera_preset("icvl").intrinsics, icvl);
  const CameraIntrinsics nyu{640, 480, 588.03, 587.07, 320.0, 240.0};
  EXPECT_EQ(camera_preset("nyu").intrinsics, nyu);
  const CameraIntrinsics msra{320, 240, 241.42, 241.42, 160.0, 120.0};
  EXPECT_EQ(camera_preset("msra").intrinsics, msra);
  EXPECT_EQ(camera_preset("msra").noise.kind, NoiseKind::kTimeOfFlight);
  EXPECT_EQ(camera_preset("kinect-v2").noise.kind, NoiseKind::kTimeOfFlight);
  EXPECT_EQ(camera_preset("kinect-v1").noise.kind, NoiseKind::kStructuredLight);
  EXPECT_DOUBLE_EQ(camera_preset("d415").noise.structured_light.baseline_m, 0.055);
  EXPECT_DOUBLE_EQ(camera_preset("d435").noise.structured_light.baseline_m, 0.050);
  // The working range is the noise model's range.
  const CameraPreset& v2 = camera_preset("kinect-v2");
  EXPECT_DOUBLE_EQ(v2.min_range_m, v2.noise.tof.min_range_m);
  EXPECT_DOUBLE_EQ(v2.max_range_m, v2.noise.tof.max_range_m);
}

TEST(CameraPresets, UnknownNameListsTheKnownOnes) {
  const std::string e = error_of([] { camera_preset("kinect-v9"); });
  EXPECT_NE(e.find("kinect-v9"), std::string::npos);
  EXPECT_NE(e.find("icvl"), std::string::npos);
  EXPECT_NE(e.find("azure-kinect-nfov"), std::string::npos);
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(CameraPresets, OverridesReplaceOnlyTheGivenFields) {
  IntrinsicsOverrides o;
  EXPECT_FALSE(o.any());
  o.fx = 500.0;
  o.cy = 100.0;
  const CameraIntrinsics k = apply_overrides(camera_preset("nyu").intrinsics, o);
  EXPECT_EQ(k.fx, 500.0);
  EXPECT_EQ(k.fy, 587.07);
  EXPECT_EQ(k.cx, 320.0);
  EXPECT_EQ(k.cy, 100.0);
  o.fy = -1.0;
  EXPECT_THROW(apply_overrides(k, o), Error);
}

}  // namespace
}  // namespace handforge::render
