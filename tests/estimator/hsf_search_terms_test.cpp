// The optional terms of HSO's search against hand-computed cases: the points inside a node's bones
// the silver energy also scores (bone_points.h), the finger-level golden energy of capsule bones on
// the coarse grid (finger_golden_energy.h), and the blend of the hypotheses (hypothesis_blend.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimator/hsf/bone_points.h"
#include "estimator/hsf/finger_golden_energy.h"
#include "estimator/hsf/hypothesis_blend.h"
#include "generator/sampling/random.h"
#include "render/hand/shape.h"

namespace handforge::estimator {
namespace {

using V = Eigen::Vector3d;

void expect_points(const std::vector<V>& got, const std::vector<V>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_LT((got[i] - want[i]).norm(), 1e-12) << i << ": " << got[i].transpose();
}

TEST(HsfBonePoints, SpaceEachBoneOfTheNodeEvenly) {
  std::vector<V> out{V(9, 9, 9)};  // replaced, not appended to
  // Layer 4 (index finger's last two joints): x -> DIP -> tip, two points strictly inside each bone.
  const std::vector<V> last_two{V(0, 3, 0), V(0, 3, 3)};
  bone_points(hsf_nodes()[8], V(0, 0, 0), last_two, 2, out);
  expect_points(out, {V(0, 1, 0), V(0, 2, 0), V(0, 3, 1), V(0, 3, 2)});
  // Layer 3: the root to its next joint only.
  const std::vector<V> next{V(4, 0, 0)};
  bone_points(hsf_nodes()[3], V(0, 0, 0), next, 3, out);
  expect_points(out, {V(1, 0, 0), V(2, 0, 0), V(3, 0, 0)});
  // Layer 2: the wrist to each of the five roots (not root to root).
  const std::vector<V> roots{V(2, 0, 0), V(0, 2, 0), V(0, 0, 2), V(-2, 0, 0), V(0, -2, 0)};
  bone_points(hsf_nodes()[1], V(0, 0, 0), roots, 1, out);
  expect_points(out, {V(1, 0, 0), V(0, 1, 0), V(0, 0, 1), V(-1, 0, 0), V(0, -1, 0)});
  // Layer 1 starts at the centroid, which is no joint: no bone.
  const std::vector<V> wrist{V(0, 0, 1)};
  bone_points(hsf_nodes()[0], V(0, 0, 0.5), wrist, 4, out);
  EXPECT_TRUE(out.empty());
}

class FingerGoldenEnergyTest : public ::testing::Test {
 protected:
  FingerGoldenEnergyTest() {
    camera_.width = 40, camera_.height = 30, camera_.fx = camera_.fy = 100, camera_.cx = camera_.cy = 0;
  }
  // One bone parallel to the image from pixel (10, 10) to (20, 10) at 1 m, radius 1.5 px there
  // (15 mm): it covers rows 9-11 of u = 10..20 (33 pixels), the end pixels (9, 10) and (21, 10)
  // (1 px from the segment) and the four corners (9, 9), (9, 11), (21, 9), (21, 11) (sqrt 2 px);
  // (8, 10) and (10, 8) are 2 px away: 39 pixels.
  CapsuleBone bone() const { return {camera_.unproject(10, 10, kZ), camera_.unproject(20, 10, kZ), kRadius}; }
  double energy(const cv::Mat1f& observed, std::vector<CapsuleBone> bones) const {
    return FingerGoldenEnergy(observed, camera_).energy(bones);
  }
  cv::Mat1f observed(float depth) const { return cv::Mat1f(camera_.height, camera_.width, depth); }

  static constexpr double kZ = 1.0, kRadius = 0.015;
  render::CameraIntrinsics camera_;
};

TEST_F(FingerGoldenEnergyTest, CoveringBackgroundCostsOnePerPixel) { EXPECT_DOUBLE_EQ(energy(observed(0), {bone()}), 39.0); }

TEST_F(FingerGoldenEnergyTest, CoveringFarHandCostsWhatLeavingItUncoveredCosts) {
  // Observed 4 m behind the bone: every covered pixel costs tau with the finger and tau without.
  EXPECT_NEAR(energy(observed(5.0f), {bone()}), 0.0, 1e-12);
  // Nothing covered: nothing to compare.
  EXPECT_EQ(energy(observed(0), {}), 0.0);
}

TEST_F(FingerGoldenEnergyTest, ExplainingTheObservedSurfaceEarnsAlmostMinusOnePerPixel) {
  // Observed: a wall at the bone's nearest surface, 1 m - 15 mm. A pixel at lateral distance d
  // (0, 10 mm or 14.1 mm at 1 m) sees the capsule at 1 - sqrt(r^2 - d^2) and costs
  // (|wall - that| - tau) / tau, tau = 0.1 m.
  const double wall = static_cast<float>(kZ - kRadius);  // as the observation stores it
  auto cost = [&](double d) { return (std::abs(wall - (kZ - std::sqrt(kRadius * kRadius - d * d))) - 0.1) / 0.1; };
  const double expected = 11 * cost(0.0) + 24 * cost(0.01) + 4 * cost(std::sqrt(2.0) * 0.01);
  EXPECT_NEAR(energy(observed(static_cast<float>(wall)), {bone()}), expected, 1e-9);
  EXPECT_NEAR(expected, -11 - 24 * 0.961803 - 4 * 0.9, 1e-4);
}

TEST_F(FingerGoldenEnergyTest, EachPixelSeesTheNearestBone) {
  // A second, identical bone 30 cm nearer hides the first: the wall at the near bone's surface is
  // matched as if the far bone were absent; the far bone alone is 30 cm off everywhere (tau).
  CapsuleBone near = bone();
  near.from.z() -= 0.3, near.to.z() -= 0.3;
  near.from.x() *= 0.7, near.to.x() *= 0.7, near.from.y() *= 0.7, near.to.y() *= 0.7;  // same pixels at 0.7 m
  near.radius = kRadius * 0.7;                                                         // same pixel radius
  const cv::Mat1f wall = observed(static_cast<float>(0.7 - near.radius));
  EXPECT_NEAR(energy(wall, {bone(), near}), energy(wall, {near}), 1e-9);
  EXPECT_NEAR(energy(wall, {bone()}), 0.0, 1e-9);
}


// The finger-level golden energy as first written: every pixel of the bones' box asks every bone
// (finger_golden_energy.cpp visits only the columns a bone can cover, which must sum the same).
double box_wide_energy(std::span<const CapsuleBone> bones, const cv::Mat1f& depth, const render::CameraIntrinsics& camera,
                       double tau) {
  struct Projected {
    Eigen::Vector2d a, b;
    double za, zb, r;
  };
  std::vector<Projected> projected;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const CapsuleBone& bone : bones) {
    if (!(bone.from.z() > 1e-3) || !(bone.to.z() > 1e-3)) continue;
    const Projected p{camera.project(bone.from), camera.project(bone.to), bone.from.z(), bone.to.z(), bone.radius};
    if (!p.a.allFinite() || !p.b.allFinite()) continue;
    projected.push_back(p);
    const double reach = p.r * camera.fx / std::min(p.za, p.zb);
    lo = lo.cwiseMin(p.a.cwiseMin(p.b) - Eigen::Vector2d(reach, reach));
    hi = hi.cwiseMax(p.a.cwiseMax(p.b) + Eigen::Vector2d(reach, reach));
  }
  auto surface = [&](const Projected& bone, const Eigen::Vector2d& p) {
    const Eigen::Vector2d ab = bone.b - bone.a;
    const double length2 = ab.squaredNorm();
    const double t = length2 > 0 ? std::clamp((p - bone.a).dot(ab) / length2, 0.0, 1.0) : 0.0;
    const double z = bone.za + t * (bone.zb - bone.za);
    const double lateral2_m = (p - (bone.a + t * ab)).squaredNorm() * (z * z) / (camera.fx * camera.fx);
    if (lateral2_m >= bone.r * bone.r) return std::numeric_limits<double>::infinity();
    return z - std::sqrt(bone.r * bone.r - lateral2_m);
  };
  const int u0 = std::max(0, static_cast<int>(std::floor(lo.x()))), v0 = std::max(0, static_cast<int>(std::floor(lo.y())));
  const int u1 = std::min(depth.cols - 1, static_cast<int>(std::ceil(hi.x())));
  const int v1 = std::min(depth.rows - 1, static_cast<int>(std::ceil(hi.y())));
  double e = 0.0;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const Projected& bone : projected) nearest = std::min(nearest, surface(bone, Eigen::Vector2d(u, v)));
      if (!std::isfinite(nearest)) continue;
      const double observed = depth(v, u);
      e += observed > 0 ? (std::min(std::abs(observed - nearest), tau) - tau) / tau : 1.0;
    }
  return e;
}

TEST_F(FingerGoldenEnergyTest, EqualsTheBoxWideSumOnRandomFingers) {
  // A coarse 80 x 60 grid (the HSO golden grid of a 320 x 240 camera) over a random observed hand:
  // chained bones of every direction, length and depth, some crossing the image border, some
  // degenerate (one point), some behind the camera; the sum must be the same bit for bit.
  render::CameraIntrinsics coarse;
  coarse.width = 80, coarse.height = 60, coarse.fx = coarse.fy = 60, coarse.cx = 40, coarse.cy = 30;
  generator::Rng rng(11);
  cv::Mat1f depth(coarse.height, coarse.width);
  for (float& d : depth) d = rng.uniform01() < 0.4 ? 0.0f : static_cast<float>(rng.uniform(0.3, 0.6));
  const FingerGoldenEnergy golden(depth, coarse);
  int covering = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<CapsuleBone> bones(1 + trial % 2);
    V from(rng.uniform(-0.3, 0.3), rng.uniform(-0.25, 0.25), rng.uniform(trial % 50 == 0 ? -0.1 : 0.2, 0.7));
    for (CapsuleBone& bone : bones) {
      const double length = trial % 17 == 0 ? 0.0 : rng.uniform(0.0, trial % 5 == 0 ? 0.3 : 0.05);
      const V to = from + length * V(rng.normal(), rng.normal(), rng.normal()).normalized();
      bone = {from, to, rng.uniform(0.004, 0.012)};
      from = to;
    }
    const double want = box_wide_energy(bones, depth, coarse, render::kGoldenTau);
    EXPECT_EQ(golden.energy(bones), want) << "trial " << trial;
    covering += want != 0.0;
  }
  EXPECT_GT(covering, 1000);  // the cases cover pixels, not only the image's outside
}

// Weights exp(-(E - E_min) / (blend E_min)): at E_min = 10 and blend 0.1 an excess of ln 2 weighs
// 1/2, so two hypotheses 1 : 1/2 put every joint at 2/3 of the first's and 1/3 of the second's; a
// hypothesis 40 scales above the best weighs e^-40 < 1e-9 and is left out; a tie at E_min = 0
// weighs 1 each and everything above it 0.
TEST(HsoBlend, WeighsHypothesesByTheirGoldenEnergyAboveTheBest) {
  const render::RestSkeleton skeleton = render::make_rest_skeleton(render::HandShape{});
  render::HandPose a, b, far;
  a.translation = V(0, 0, 0.4), b.translation = V(0.03, -0.01, 0.45), far.translation = V(1, 1, 1);
  b.angles[3] = 0.6, b.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, V(0, 1, 0)));
  const auto ja = render::forward_kinematics(skeleton, a).joints, jb = render::forward_kinematics(skeleton, b).joints;
  const double best = 10, scale = 0.1 * best;
  const std::vector<ScoredHypothesis> two{{best + scale * std::log(2.0), b}, {best, a}, {best + 40 * scale, far}};
  const auto blended = blended_joints(two, 0.1, skeleton);
  for (int j = 0; j < render::kJointCount; ++j)
    EXPECT_LT((blended[j] - (2 * ja[j] + jb[j]) / 3).norm(), 1e-12) << j;
  const std::vector<ScoredHypothesis> ties{{0, a}, {0, b}, {1e-6, far}};
  const auto tied = blended_joints(ties, 0.1, skeleton);
  for (int j = 0; j < render::kJointCount; ++j) EXPECT_LT((tied[j] - (ja[j] + jb[j]) / 2).norm(), 1e-12) << j;
  const std::vector<ScoredHypothesis> one{{5, b}};
  EXPECT_EQ(blended_joints(one, 10, skeleton)[7], jb[7]);
}

}  // namespace
}  // namespace handforge::estimator
