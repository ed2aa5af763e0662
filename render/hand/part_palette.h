#pragma once
// Colours of the part labels, in the spirit of thesis Fig. 5.4 (one hue family per finger, lighter
// towards the tip). Used for label previews and as the default model's COLOR_0 vertex attribute, from
// which the loader decodes part ids exactly.
#include <array>
#include <cstdint>

#include "render/hand/skeleton.h"

namespace handforge::render {

struct Rgb8 {
  uint8_t r, g, b;
  bool operator==(const Rgb8&) const = default;
};

// Index = part label 0..17 (0 background, 1 palm, 2-16 fingers, 17 forearm).
inline constexpr std::array<Rgb8, kPartCount + 1> kPartPalette = {{
    {0, 0, 0},        // background
    {200, 200, 200},  // P  palm
    {150, 0, 0},   {210, 40, 40},  {255, 110, 110},   // T1-T3 thumb: reds
    {150, 90, 0},  {220, 150, 0},  {255, 210, 90},    // I1-I3 index: ambers
    {0, 120, 0},   {40, 190, 40},  {140, 255, 140},   // M1-M3 middle: greens
    {0, 60, 160},  {30, 120, 230}, {120, 190, 255},   // R1-R3 ring: blues
    {110, 0, 140}, {170, 50, 210}, {225, 150, 255},   // L1-L3 little: purples
    {120, 80, 50},    // F  forearm
}};

// Part label of an exact palette colour, or -1.
inline int part_from_colour(Rgb8 c) {
  for (int p = 0; p <= kPartCount; ++p)
    if (kPartPalette[p] == c) return p;
  return -1;
}

}  // namespace handforge::render
