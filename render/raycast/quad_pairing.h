#pragma once
// A triangle mesh as Embree quads: two triangles that share an edge (in opposite directions, as a
// consistently wound mesh has them) and carry the same label become one quad, every other triangle
// a quad whose last two corners are equal. Embree traces a quad as its two triangles (v0 v1 v3) and
// (v2 v3 v1), so the hit surfaces are the mesh's own; the BVH holds half the primitives, which made
// the hand's camera rays plus refit 9 % cheaper than as triangles (docs/PERFORMANCE.md, "The renderer
// against the Embree limit probe").
#include <cstdint>
#include <vector>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

struct QuadMesh {
  std::vector<uint32_t> indices;   // 4 per quad: v0 v1 v2 v3
  std::vector<int32_t> triangles;  // 2 per quad: the mesh triangles (v0 v1 v3) and (v2 v3 v1), -1 = none
  std::vector<uint8_t> labels;     // 1 per quad: its triangles' label

  size_t quad_count() const { return labels.size(); }
  // The mesh triangle of a hit on `quad` at Embree's quad coordinates (u, v): the first triangle
  // where u + v <= 1 (on the shared edge both hold the point).
  int32_t triangle_at(uint32_t quad, float u, float v) const {
    return triangles[2 * static_cast<size_t>(quad) + (u + v > 1.0f ? 1 : 0)];
  }
};

// Pairs `triangles` (labels: one per triangle) greedily in triangle order, each first across the
// edge opposite its corner 0 so that it keeps its corner order as (v0 v1 v3); deterministic.
QuadMesh pair_into_quads(const TrianglesI& triangles, const std::vector<uint8_t>& labels);

}  // namespace handforge::render
