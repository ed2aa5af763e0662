// round_half_away against std::round: halfway cases, signs, zeros, the 2^52 boundary, non-finite.
#include "core/rounding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace handforge {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Rounding, EqualsStdRoundBitForBit) {
  std::vector<double> xs = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, 0.49999999999999994, -0.49999999999999994,
                            1.0 - 1e-16, 4503599627370495.5, -4503599627370495.5, 4503599627370496.0,
                            9007199254740993.0, 1e300, -1e300, std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> wide(-70000.0, 70000.0);
  for (int i = 0; i < 200000; ++i) xs.push_back(wide(gen));
  for (int i = -4000; i <= 4000; ++i) xs.push_back(i * 0.25);  // every quarter: exact halves included
  for (double x : xs) ASSERT_TRUE(same_bits(round_half_away(x), std::round(x))) << x;
  EXPECT_TRUE(std::isnan(round_half_away(std::numeric_limits<double>::quiet_NaN())));
}

// Pixel-index floor / ceil: std::floor / std::ceil within +-1e6 (integers, halves, negatives, just
// below an integer), clamped beyond it, for float and double.
TEST(Rounding, ClampedFloorAndCeilEqualStdWithinTheirRange) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> wide(-2000.0, 2000.0);
  std::vector<double> xs = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0 - 1e-12, -2.0 + 1e-12, 999999.5, -999999.5};
  for (int i = 0; i < 100000; ++i) xs.push_back(wide(gen));
  for (double x : xs) {
    ASSERT_EQ(clamped_floor(x), static_cast<int>(std::floor(x))) << x;
    ASSERT_EQ(clamped_ceil(x), static_cast<int>(std::ceil(x))) << x;
    const auto f = static_cast<float>(x);
    ASSERT_EQ(clamped_floor(f), static_cast<int>(std::floor(f))) << f;
    ASSERT_EQ(clamped_ceil(f), static_cast<int>(std::ceil(f))) << f;
  }
  EXPECT_EQ(clamped_floor(1e30), 1000000);
  EXPECT_EQ(clamped_ceil(-std::numeric_limits<double>::infinity()), -1000000);
}

}  // namespace
}  // namespace handforge
