// The silver energy (thesis eq. 7.4-7.6) against hand-computed values on a square silhouette of
// constant depth: the truncated, normalised distance transform outside it and the safe-zone ramps
// in front of and behind the surface.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "render/energy/silver_energy.h"

namespace handforge::render {
namespace {

constexpr float kSurface = 0.5f;  // m

class SilverEnergyTest : public ::testing::Test {
 protected:
  // Silhouette: pixels u, v in [100, 139], depth 0.5 m.
  SilverEnergyTest() : depth_(camera_.height, camera_.width, 0.0f) { depth_(cv::Rect(100, 100, 40, 40)).setTo(kSurface); }
  Eigen::Vector3d at(double u, double v, double z) const { return camera_.unproject(u, v, z); }

  CameraIntrinsics camera_;
  cv::Mat1f depth_;
};

TEST_F(SilverEnergyTest, SilhouetteTermIsTheTruncatedNormalisedDistanceTransform) {
  const SilverEnergy e(depth_, camera_);
  EXPECT_DOUBLE_EQ(e.silhouette_term(at(120, 120, 0.5)), 0.0);            // inside
  EXPECT_NEAR(e.silhouette_term(at(95, 120, 0.5)), 0.5, 1e-6);            // 5 px left of column 100
  EXPECT_NEAR(e.silhouette_term(at(97, 97, 0.5)), std::sqrt(18.0) / 10.0, 1e-5);  // diagonal to (100, 100)
  EXPECT_DOUBLE_EQ(e.silhouette_term(at(80, 120, 0.5)), 1.0);             // 20 px: truncated at t0 = 10
  EXPECT_DOUBLE_EQ(e.silhouette_term(at(5, 5, 0.5)), 1.0);                // far outside the transform's box
  EXPECT_DOUBLE_EQ(e.silhouette_term(at(-30, 120, 0.5)), 1.0);            // outside the image
  EXPECT_DOUBLE_EQ(e.silhouette_term(Eigen::Vector3d(0, 0, -0.3)), 1.0);  // behind the camera
}

TEST_F(SilverEnergyTest, DepthTermIsZeroInTheSafeZoneAndRampsOverTheSoftnessOutsideIt) {
  const SilverEnergy e(depth_, camera_);
  const double t1 = 0.005, wrist_t1 = 0.015;
  EXPECT_DOUBLE_EQ(e.depth_term(at(120, 120, kSurface + 0.01), t1), 0.0);   // 10 mm behind the surface
  EXPECT_DOUBLE_EQ(e.depth_term(at(120, 120, kSurface - 0.004), t1), 0.0);  // 4 mm in front: within t1
  EXPECT_NEAR(e.depth_term(at(120, 120, kSurface - 0.010), t1), 0.5, 1e-6); // (10 - 5) / 10 mm
  EXPECT_NEAR(e.depth_term(at(120, 120, kSurface - 0.020), t1), 1.0, 1e-9); // ramp saturates at 1
  EXPECT_NEAR(e.depth_term(at(120, 120, kSurface - 0.020), wrist_t1), 0.5, 1e-6);  // the wrist's 15 mm
  EXPECT_DOUBLE_EQ(e.depth_term(at(120, 120, kSurface + 0.24), t1), 0.0);   // self-occluded, within t2
  EXPECT_NEAR(e.depth_term(at(120, 120, kSurface + 0.255), t1), 0.5, 1e-5); // (255 - 250) / 10 mm
  EXPECT_NEAR(e.depth_term(at(120, 120, kSurface + 0.4), t1), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.depth_term(at(90, 120, kSurface - 0.1), t1), 0.0);     // outside: B carries it
}

TEST_F(SilverEnergyTest, EnergySumsBothTermsOverThePoints) {
  const SilverEnergy e(depth_, camera_);
  const std::vector<Eigen::Vector3d> points = {at(120, 120, kSurface + 0.01), at(95, 120, kSurface),
                                               at(130, 130, kSurface - 0.010)};
  EXPECT_NEAR(e.energy(points, 0.005), 0.0 + 0.5 + 0.5, 1e-5);
}

TEST_F(SilverEnergyTest, AnEmptySilhouetteCostsOnePerPointAndBadInputIsRefused) {
  const cv::Mat1f empty(camera_.height, camera_.width, 0.0f);
  const SilverEnergy e(empty, camera_);
  EXPECT_DOUBLE_EQ(e.energy(std::vector<Eigen::Vector3d>{at(120, 120, 0.5), at(10, 10, 0.3)}, 0.005), 2.0);
  EXPECT_THROW(SilverEnergy(cv::Mat1f(10, 10, 0.0f), camera_), Error);
  SilverEnergyOptions o;
  o.softness_m = 0;
  EXPECT_THROW(SilverEnergy(depth_, camera_, o), Error);
}

}  // namespace
}  // namespace handforge::render
