// Triangles paired into Embree quads: every triangle traced exactly once, as itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>

#include "render/raycast/primitive_meshes.h"
#include "render/raycast/quad_pairing.h"

namespace handforge::render {
namespace {

// The corners of Embree's two triangles of quad q, (v0 v1 v3) and (v2 v3 v1).
std::array<std::array<uint32_t, 3>, 2> quad_triangles(const QuadMesh& m, size_t q) {
  const uint32_t* c = &m.indices[4 * q];
  return {{{c[0], c[1], c[3]}, {c[2], c[3], c[1]}}};
}

// The same triangle up to a rotation of its corners (winding kept).
bool same_cycle(const std::array<uint32_t, 3>& a, const TrianglesI& f, int t) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == static_cast<uint32_t>(f(t, r)) && a[1] == static_cast<uint32_t>(f(t, (r + 1) % 3)) &&
        a[2] == static_cast<uint32_t>(f(t, (r + 2) % 3)))
      return true;
  return false;
}

TEST(QuadPairing, EveryTriangleOnceAsItselfWithItsLabel) {
  VerticesF v;
  TrianglesI f;
  make_icosphere(Eigen::Vector3f(0, 0, 0.3f), 0.04f, 2, v, f);
  std::vector<uint8_t> labels(f.rows());
  for (int t = 0; t < f.rows(); ++t) labels[t] = static_cast<uint8_t>(1 + (v(f(t, 0), 0) > 0) + 2 * (v(f(t, 0), 1) > 0));
  const QuadMesh m = pair_into_quads(f, labels);
  ASSERT_EQ(m.indices.size(), 4 * m.quad_count());
  ASSERT_EQ(m.triangles.size(), 2 * m.quad_count());
  std::multiset<int> seen;
  int pairs = 0, kept_order = 0;
  for (size_t q = 0; q < m.quad_count(); ++q) {
    const auto tris = quad_triangles(m, q);
    const int first = m.triangles[2 * q], second = m.triangles[2 * q + 1];
    ASSERT_GE(first, 0);
    seen.insert(first);
    EXPECT_TRUE(same_cycle(tris[0], f, first)) << "quad " << q;
    kept_order += tris[0][0] == static_cast<uint32_t>(f(first, 0)) && tris[0][1] == static_cast<uint32_t>(f(first, 1));
    EXPECT_EQ(m.labels[q], labels[first]);
    if (second < 0) {
      EXPECT_EQ(tris[1][0], tris[1][1]) << "an unpaired triangle's second is degenerate";
      continue;
    }
    ++pairs;
    seen.insert(second);
    EXPECT_TRUE(same_cycle(tris[1], f, second)) << "quad " << q;
    EXPECT_EQ(labels[second], labels[first]) << "only triangles of one label are paired";
  }
  EXPECT_EQ(seen.size(), static_cast<size_t>(f.rows()));
  EXPECT_EQ(std::set<int>(seen.begin(), seen.end()).size(), seen.size()) << "a triangle in two quads";
  // A closed mesh of a few labels pairs nearly everything; most first triangles keep their order.
  EXPECT_GT(pairs, 0.8 * f.rows() / 2);
  EXPECT_GT(kept_order, static_cast<int>(m.quad_count()) / 2);
}

TEST(QuadPairing, TriangleAtPicksTheHalfOfTheQuad) {
  TrianglesI f(2, 3);
  f << 0, 1, 2, 2, 1, 3;  // share the edge 1-2
  const QuadMesh m = pair_into_quads(f, {5, 5});
  ASSERT_EQ(m.quad_count(), 1u);
  EXPECT_EQ(m.triangle_at(0, 0.2f, 0.3f), 0);
  EXPECT_EQ(m.triangle_at(0, 0.7f, 0.6f), 1);
  const QuadMesh apart = pair_into_quads(f, {5, 6});
  ASSERT_EQ(apart.quad_count(), 2u);
  EXPECT_EQ(apart.triangle_at(1, 0.2f, 0.3f), 1);
}

}  // namespace
}  // namespace handforge::render
