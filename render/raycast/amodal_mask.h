#pragma once
// Amodal part masks (docs/formats.md, "Amodal part masks"): per pixel, the set of hand parts whose
// triangles the camera ray through the pixel centre crosses, visible or hidden behind other parts.
// Bit k - 1 stands for hand part k = 1..16 (palm, then three per finger, thesis Fig. 5.4;
// render/hand/skeleton.h): the 16 parts fill a 16-bit image exactly, so the forearm (label 17) and
// scene objects (18), which are not hand parts, have no bit.
#include <cstdint>
#include <string>
#include <vector>

#include "render/hand/skeleton.h"

namespace handforge::render {

inline constexpr int kAmodalPartCount = kPartForearm - 1;  // hand parts 1..16
static_assert(kAmodalPartCount <= 16, "the amodal mask is a 16-bit image: one bit per hand part");

// The bit of hand part `part` (1..16).
constexpr uint16_t amodal_bit(int part) { return static_cast<uint16_t>(1u << (part - 1)); }

// The amodal mask value of a set of crossed labels (bit l - 1 for label l, RayCaster::trace_tile_labels).
constexpr uint16_t amodal_bits(uint32_t labels) {
  return static_cast<uint16_t>(labels & ((1u << kAmodalPartCount) - 1u));
}

// A mesh whose triangles carry labels beyond the hand parts and the forearm stub (1..17) has parts
// the 16 bits cannot hold: throws Error naming `source`, the triangle and its label.
void require_amodal_parts(const std::vector<uint8_t>& triangle_part, const std::string& source);

}  // namespace handforge::render
