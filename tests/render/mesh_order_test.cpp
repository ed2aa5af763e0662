// spatially_ordered (render/hand/mesh_order.h): the same surface, bone influences and parts, in an
// order whose triangles index nearby vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>
#include <tuple>
#include <vector>

#include "render/hand/mesh_order.h"
#include "render/raycast/primitive_meshes.h"

namespace handforge::render {
namespace {

// The mesh with vertices and triangles in a random order (a mesher's order has no locality either).
HandMesh shuffled(const HandMesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<int> vo(m.vertex_count()), fo(m.triangle_count());
  std::iota(vo.begin(), vo.end(), 0);
  std::iota(fo.begin(), fo.end(), 0);
  std::shuffle(vo.begin(), vo.end(), rng);
  std::shuffle(fo.begin(), fo.end(), rng);
  HandMesh out = m;
  std::vector<int> new_index(vo.size());
  for (size_t i = 0; i < vo.size(); ++i) {
    new_index[vo[i]] = static_cast<int>(i);
    out.vertices.row(i) = m.vertices.row(vo[i]);
    out.bone_index.row(i) = m.bone_index.row(vo[i]);
    out.bone_weight.row(i) = m.bone_weight.row(vo[i]);
    out.vertex_part[i] = m.vertex_part[vo[i]];
  }
  for (size_t t = 0; t < fo.size(); ++t) {
    for (int k = 0; k < 3; ++k) out.triangles(t, k) = new_index[m.triangles(fo[t], k)];
    out.triangle_part[t] = m.triangle_part[fo[t]];
  }
  return out;
}

// Every triangle as its corners' data (position, influences, part) in corner order, plus its part:
// equal lists mean the same surface, winding, skinning and labels whatever the indices.
using Corner = std::tuple<std::array<float, 3>, std::array<int, 4>, std::array<float, 4>, int>;
std::vector<std::tuple<Corner, Corner, Corner, int>> triangle_soup(const HandMesh& m) {
  auto corner = [&](int v) {
    Corner c;
    for (int a = 0; a < 3; ++a) std::get<0>(c)[a] = m.vertices(v, a);
    for (int k = 0; k < kMaxInfluences; ++k) {
      std::get<1>(c)[k] = m.bone_index(v, k);
      std::get<2>(c)[k] = m.bone_weight(v, k);
    }
    std::get<3>(c) = m.vertex_part[v];
    return c;
  };
  std::vector<std::tuple<Corner, Corner, Corner, int>> soup;
  for (int t = 0; t < m.triangle_count(); ++t)
    soup.emplace_back(corner(m.triangles(t, 0)), corner(m.triangles(t, 1)), corner(m.triangles(t, 2)),
                      m.triangle_part[t]);
  std::sort(soup.begin(), soup.end());
  return soup;
}

// Mean over triangles of the span of their corner indices.
double mean_index_span(const HandMesh& m) {
  double sum = 0.0;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const auto row = m.triangles.row(t);
    sum += row.maxCoeff() - row.minCoeff();
  }
  return sum / m.triangle_count();
}

TEST(SpatialOrder, KeepsTheSurfaceAndMakesTrianglesIndexNearbyVertices) {
  const HandMesh mesh = shuffled(make_capsule_hand_model({}, 16).mesh, 7);
  const HandMesh ordered = spatially_ordered(mesh);
  ASSERT_EQ(ordered.vertex_count(), mesh.vertex_count());
  ASSERT_EQ(ordered.triangle_count(), mesh.triangle_count());
  EXPECT_TRUE(triangle_soup(ordered) == triangle_soup(mesh));
  // A random order spans about a third of the vertices per triangle; Z-order a small fraction.
  EXPECT_GT(mean_index_span(mesh), mesh.vertex_count() / 4.0);
  EXPECT_LT(mean_index_span(ordered), mesh.vertex_count() / 20.0);
  // Already ordered: nothing moves.
  const HandMesh twice = spatially_ordered(ordered);
  EXPECT_TRUE(twice.vertices == ordered.vertices);
  EXPECT_TRUE(twice.triangles == ordered.triangles);
}

}  // namespace
}  // namespace handforge::render
