#include "render/energy/golden_energy.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

namespace handforge::render {
namespace {

cv::Mat1f disc(int w, int h, int cx, int cy, int r, float depth) {
  cv::Mat1f m(h, w, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) m(y, x) = depth + 0.0001f * (x % 7);
  return m;
}

TEST(GoldenEnergy, ZeroForIdenticalImages) {
  const cv::Mat1f a = disc(64, 48, 30, 20, 10, 0.5f);
  EXPECT_EQ(golden_energy(a, a), 0.0);
}

TEST(GoldenEnergy, TauPerPixelForDisjointSilhouettes) {
  const cv::Mat1f a = disc(64, 48, 12, 12, 6, 0.5f), b = disc(64, 48, 48, 30, 8, 0.9f);
  const int pixels = cv::countNonZero(a) + cv::countNonZero(b);
  EXPECT_DOUBLE_EQ(golden_energy(a, b, 0.1), 0.1 * pixels);
}

TEST(GoldenEnergy, ClampsLargeDifferencesAtTau) {
  const cv::Mat1f a = disc(32, 32, 16, 16, 8, 0.5f);
  cv::Mat1f near = a + 0.01f, far = a.clone();
  far.setTo(0.0f, a == 0.0f);
  near.setTo(0.0f, a == 0.0f);
  far.setTo(1.5f, a > 0.0f);
  const int n = cv::countNonZero(a);
  EXPECT_NEAR(golden_energy(a, near), 0.01 * n, 1e-5);
  EXPECT_DOUBLE_EQ(golden_energy(a, far, 0.1), 0.1 * n);
}

TEST(GoldenEnergy, FastPathEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pos(5, 70), rad(2, 15);
  for (int trial = 0; trial < 50; ++trial) {
    cv::Mat1f obs = disc(80, 60, pos(rng), pos(rng) % 60, rad(rng), 0.6f);
    obs(3, 3) = 0.7f;  // a stray observed pixel far from everything
    const cv::Mat1f hyp = disc(80, 60, pos(rng), pos(rng) % 60, rad(rng), 0.62f);
    // The hypothesis as the fast path sees it: rendered only inside a region that contains it.
    cv::Rect region = cv::boundingRect(hyp > 0.0f);
    region.x = std::max(0, region.x - 3), region.y = std::max(0, region.y - 2);
    region.width += 5, region.height += 4;
    cv::Mat1f only_region(hyp.size(), 0.0f);
    hyp(region & cv::Rect(0, 0, 80, 60)).copyTo(only_region(region & cv::Rect(0, 0, 80, 60)));
    const ObservedDepth prepared(obs);
    EXPECT_NEAR(golden_energy(prepared, only_region, region), golden_energy(obs, hyp), 1e-9) << trial;
  }
}

}  // namespace
}  // namespace handforge::render
