#include "render/raycast/quad_pairing.h"

#include <unordered_map>

namespace handforge::render {

namespace {

uint64_t edge_key(int32_t from, int32_t to) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(from)) << 32) | static_cast<uint32_t>(to);
}

}  // namespace

QuadMesh pair_into_quads(const TrianglesI& triangles, const std::vector<uint8_t>& labels) {
  const auto n = static_cast<int32_t>(triangles.rows());
  // Directed edge -> the first triangle that has it.
  std::unordered_map<uint64_t, int32_t> edges;
  edges.reserve(3 * static_cast<size_t>(n));
  for (int32_t t = 0; t < n; ++t)
    for (int e = 0; e < 3; ++e) edges.emplace(edge_key(triangles(t, e), triangles(t, (e + 1) % 3)), t);

  QuadMesh quads;
  quads.indices.reserve(4 * static_cast<size_t>(n));
  std::vector<bool> used(n, false);
  auto add = [&](int32_t a0, int32_t a1, int32_t x, int32_t a2, int32_t first, int32_t second) {
    quads.indices.insert(quads.indices.end(), {static_cast<uint32_t>(a0), static_cast<uint32_t>(a1),
                                               static_cast<uint32_t>(x), static_cast<uint32_t>(a2)});
    quads.triangles.insert(quads.triangles.end(), {first, second});
    quads.labels.push_back(labels[first]);
  };
  for (int32_t t = 0; t < n; ++t) {
    if (used[t]) continue;
    used[t] = true;
    bool paired = false;
    for (int e = 0; e < 3 && !paired; ++e) {
      // t as (a0 a1 a2) with the candidate edge a1 a2; its neighbour runs it as a2 -> a1.
      const int32_t a0 = triangles(t, e), a1 = triangles(t, (e + 1) % 3), a2 = triangles(t, (e + 2) % 3);
      const auto it = edges.find(edge_key(a2, a1));
      if (it == edges.end() || used[it->second] || labels[it->second] != labels[t]) continue;
      const int32_t s = it->second;
      int32_t x = -1;
      for (int c = 0; c < 3; ++c)
        if (triangles(s, c) != a1 && triangles(s, c) != a2) x = triangles(s, c);
      if (x < 0 || x == a0) continue;  // a degenerate neighbour, or the same triangle turned over
      used[s] = true;
      paired = true;
      add(a0, a1, x, a2, t, s);
    }
    if (!paired) add(triangles(t, 0), triangles(t, 1), triangles(t, 2), triangles(t, 2), t, -1);
  }
  return quads;
}

}  // namespace handforge::render
