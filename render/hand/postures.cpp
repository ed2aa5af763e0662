#include "render/hand/postures.h"

#include <array>
#include <numbers>

#include "core/error.h"

namespace handforge::render {
namespace {

// Degrees per finger in the order of pose.h: thumb {CMC flex, CMC abd, MCP flex, IP flex},
// long fingers {MCP flex, MCP abd, PIP flex, DIP flex}. DIPs follow the 2/3 PIP coupling.
using FingerDeg = std::array<double, 4>;
struct PostureDef {
  std::string_view name;
  std::array<FingerDeg, kFingerCount> fingers;
};

constexpr FingerDeg kStraight{0, 0, 0, 0};
constexpr FingerDeg kCurled{80, 0, 100, 66.67};
// Thumb postures were fitted on the reference skeleton so that the thumb touches, but does not
// enter, the fingers it rests on (tip-to-target search over the four thumb angles).
constexpr FingerDeg kThumbOverFingers{5, 27.5, 55, 55};
constexpr FingerDeg kThumbTucked{22.5, 32.5, 50, 55};

constexpr std::array<PostureDef, 14> kPostures = {{
    {"open", {kStraight, kStraight, kStraight, kStraight, kStraight}},
    {"relaxed", {{{10, 15, 10, 10}, {15, 3, 25, 16.67}, {18, 0, 28, 18.67}, {20, 2, 30, 20},
                  {22, 5, 32, 21.33}}}},
    {"fist", {{kThumbOverFingers, kCurled, kCurled, kCurled, kCurled}}},
    {"point", {{kThumbOverFingers, kStraight, kCurled, kCurled, kCurled}}},
    {"pinch", {{{22.5, 22.5, -5, 50}, {40, 0, 45, 30}, kStraight, kStraight, kStraight}}},
    {"ok", {{{22.5, 22.5, -5, 50}, {40, 0, 45, 30}, {5, 5, 5, 3.33}, {5, 6, 5, 3.33},
             {5, 10, 5, 3.33}}}},
    {"victory", {{kThumbTucked, {0, 12, 0, 0}, {0, -10, 0, 0}, kCurled, kCurled}}},
    {"thumbs_up", {{{5, -10, 5, 0}, kCurled, kCurled, kCurled, kCurled}}},
    {"claw", {{{10, 25, 30, 40}, {-5, 5, 80, 53.33}, {-5, 0, 80, 53.33}, {-5, 5, 80, 53.33},
               {-5, 8, 80, 53.33}}}},
    {"spread", {{{-15, 0, 0, 0}, {0, 15, 0, 0}, {0, 0, 0, 0}, {0, 12, 0, 0}, {0, 15, 0, 0}}}},
    {"grasp", {{{22.5, 35, 10, 20}, {45, 0, 50, 33.33}, {45, 0, 50, 33.33}, {45, 0, 50, 33.33},
                {45, 0, 50, 33.33}}}},
    {"rock", {{kThumbOverFingers, kStraight, kCurled, kCurled, {0, 8, 0, 0}}}},
    {"call", {{{-15, 10, 0, 0}, kCurled, kCurled, kCurled, {0, 12, 0, 0}}}},
    {"three", {{kThumbTucked, {0, 8, 0, 0}, kStraight, {0, 6, 0, 0}, kCurled}}},
}};

}  // namespace

std::vector<std::string> posture_names() {
  std::vector<std::string> names;
  for (const auto& p : kPostures) names.emplace_back(p.name);
  return names;
}

HandPose posture(std::string_view name) {
  for (const auto& p : kPostures) {
    if (p.name != name) continue;
    HandPose pose;
    for (int f = 0; f < kFingerCount; ++f)
      for (int k = 0; k < 4; ++k)
        pose.angles[finger_angle(f, k)] = p.fingers[f][k] * std::numbers::pi / 180.0;
    return pose;
  }
  std::string known;
  for (const auto& p : kPostures) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw Error("posture '" + std::string(name) + "': unknown, expected one of " + known);
}

}  // namespace handforge::render
