// The latent tree model of LRF (thesis §6.4): CLNJ recovers a known latent tree, the rooted binary
// shape LRF needs, random topologies, and the geodesic-like distance of §6.4.2.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "core/error.h"
#include "estimator/lrf/clnj.h"
#include "estimator/lrf/latent_tree.h"
#include "estimator/lrf/vertex_distance.h"
#include "generator/sampling/random.h"

namespace handforge::estimator {
namespace {

// Bipartitions of the observed nodes that the edges of a tree induce, each as the side without
// node 0 (a bit mask): two trees over the same observed nodes have the same topology exactly when
// these sets agree (latent nodes of degree >= 3 are then placed the same).
std::set<uint64_t> observed_splits(int observable, int vertices, const std::vector<std::pair<int, int>>& edges) {
  std::vector<std::vector<int>> adjacent(vertices);
  for (const auto& [a, b] : edges) adjacent[a].push_back(b), adjacent[b].push_back(a);
  std::set<uint64_t> out;
  for (const auto& [a, b] : edges) {
    // Observed nodes reachable from b without crossing the edge.
    uint64_t mask = 0;
    std::vector<int> stack{b};
    std::vector<bool> seen(vertices, false);
    seen[a] = seen[b] = true;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      if (v < observable) mask |= 1ull << v;
      for (int w : adjacent[v])
        if (!seen[w]) seen[w] = true, stack.push_back(w);
    }
    const uint64_t all = (1ull << observable) - 1;
    if (mask & 1ull) mask = all & ~mask;
    if (mask != 0) out.insert(mask);
  }
  return out;
}

// A Gaussian latent tree: observed 0..8, latent 9..11; node 6 is observed AND internal.
const std::vector<std::pair<int, int>> kTrueEdges = {{9, 0}, {9, 10}, {9, 11}, {10, 1}, {10, 2}, {10, 3},
                                                     {11, 4}, {11, 5}, {11, 6}, {6, 7}, {6, 8}};

Eigen::MatrixXd sample_true_tree(int samples, uint64_t seed) {
  generator::Rng rng(seed);
  // Parent before child, from the root 9; each edge's correlation in [0.7, 0.9].
  std::vector<std::pair<int, int>> order = {{9, 10}, {9, 11}, {9, 0}, {10, 1}, {10, 2}, {10, 3},
                                            {11, 4}, {11, 5}, {11, 6}, {6, 7}, {6, 8}};
  std::vector<double> rho(order.size());
  for (auto& r : rho) r = rng.uniform(0.7, 0.9);
  Eigen::MatrixXd x(samples, 9);
  std::vector<double> value(12);
  for (int s = 0; s < samples; ++s) {
    value[9] = rng.normal();
    for (size_t e = 0; e < order.size(); ++e)
      value[order[e].second] = rho[e] * value[order[e].first] + std::sqrt(1 - rho[e] * rho[e]) * rng.normal();
    for (int i = 0; i < 9; ++i) x(s, i) = value[i];
  }
  return x;
}

TEST(Clnj, RecoversAKnownLatentTreeFromSampledData) {
  const Eigen::MatrixXd d = information_distances(sample_true_tree(40000, 7));
  const UnrootedTree learnt = chow_liu_neighbour_joining(d, 0.05);
  EXPECT_EQ(learnt.vertex_count, 12);  // the three latent nodes, no redundant ones
  EXPECT_EQ(observed_splits(9, learnt.vertex_count, learnt.edges), observed_splits(9, 12, kTrueEdges));
}

TEST(Clnj, WithoutContractionEveryObservedNodeIsALeafOfABinaryTree) {
  const Eigen::MatrixXd d = information_distances(sample_true_tree(40000, 8));
  const UnrootedTree learnt = chow_liu_neighbour_joining(d, 0.0);
  std::vector<int> degree(learnt.vertex_count, 0);
  for (const auto& [a, b] : learnt.edges) ++degree[a], ++degree[b];
  for (int v = 0; v < learnt.vertex_count; ++v) EXPECT_EQ(degree[v], v < 9 ? 1 : 3) << "vertex " << v;
  // Every true split is still there; the extra ones resolve latent nodes of degree 4.
  const auto splits = observed_splits(9, learnt.vertex_count, learnt.edges);
  for (uint64_t s : observed_splits(9, 12, kTrueEdges)) EXPECT_TRUE(splits.count(s)) << s;
}

TEST(Clnj, ChowLiuTreeIsTheMinimumSpanningTree) {
  // Brute force over all spanning trees of 5 nodes (Pruefer sequences) on random distances.
  generator::Rng rng(3);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) d(i, j) = d(j, i) = rng.uniform(1, 2);
  double best = 1e9;
  for (int code = 0; code < 125; ++code) {
    std::vector<int> prufer{code % 5, code / 5 % 5, code / 25};
    std::vector<int> degree(5, 1);
    for (int p : prufer) ++degree[p];
    double w = 0;
    for (int p : prufer)
      for (int leaf = 0; leaf < 5; ++leaf)
        if (degree[leaf] == 1) {
          w += d(leaf, p);
          --degree[leaf];
          --degree[p];
          break;
        }
    std::vector<int> last;
    for (int v = 0; v < 5; ++v)
      if (degree[v] == 1) last.push_back(v);
    best = std::min(best, w + d(last[0], last[1]));
  }
  double mst = 0;
  const auto edges = chow_liu_tree(d);
  ASSERT_EQ(edges.size(), 4u);
  for (const auto& [a, b] : edges) mst += d(a, b);
  EXPECT_NEAR(mst, best, 1e-12);
}

TEST(Clnj, RejectsAnInvalidDistanceMatrix) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Ones(3, 3);
  d(0, 1) = std::nan("");
  EXPECT_THROW(chow_liu_neighbour_joining(d, 0), Error);
  d(0, 1) = -1;
  EXPECT_THROW(chow_liu_neighbour_joining(d, 0), Error);
}

std::vector<std::string> names(int parts) {
  std::vector<std::string> n{"C"};
  for (int p = 1; p <= parts; ++p) n.push_back(std::string("p").append(std::to_string(p)));  // not "p" + ...: GCC 12 -Wrestrict false positive
  return n;
}

TEST(LatentTree, RootsAtTheCentroidWithEveryPartALeaf) {
  // CLNJ with contraction on the true tree above: the observed internal node 6 must become a leaf
  // under a latent vertex, and node 0 (the "centroid", a leaf) the root.
  const Eigen::MatrixXd d = information_distances(sample_true_tree(40000, 7));
  const LatentTree t = from_unrooted(chow_liu_neighbour_joining(d, 0.05), d, names(8));
  EXPECT_NO_THROW(t.validate("test"));
  EXPECT_EQ(t.vertex_count(), 2 * 8 - 1);
  // Parts 7 and 8 stay grouped with 6; 1-3 together; 4-8 together.
  auto has_group = [&](std::vector<int> parts) {
    for (int v = t.observable; v < t.vertex_count(); ++v)
      if (t.parts_below(v) == parts) return true;
    return false;
  };
  EXPECT_TRUE(has_group({1, 2, 3}));
  EXPECT_TRUE(has_group({4, 5, 6, 7, 8}));
  EXPECT_TRUE(has_group({6, 7, 8}));
  // Positions: a latent vertex is the mean of its parts.
  std::vector<Eigen::Vector3d> obs(9);
  for (int i = 0; i < 9; ++i) obs[i] = Eigen::Vector3d(i, 2 * i, 0);
  const auto xyz = vertex_positions(t, obs);
  for (int v = t.observable; v < t.vertex_count(); ++v) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int p : t.parts_below(v)) mean += obs[p];
    EXPECT_TRUE(xyz[v].isApprox(mean / t.parts_below(v).size()));
  }
}

TEST(LatentTree, RandomTreesAreValidDeterministicAndDiffer) {
  generator::Rng a(5), b(5), c(6);
  const LatentTree ta = random_latent_tree(names(16), a), tb = random_latent_tree(names(16), b);
  const LatentTree tc = random_latent_tree(names(16), c);
  EXPECT_NO_THROW(ta.validate("random"));
  EXPECT_EQ(ta, tb);
  EXPECT_NE(ta, tc);
}

TEST(LatentTree, ValidateNamesTheProblem) {
  generator::Rng rng(1);
  LatentTree t = random_latent_tree(names(4), rng);
  t.children[0][1] = 1;  // a part below the root twice
  try {
    t.validate("model.lrf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model.lrf: latent tree"), std::string::npos) << e.what();
  }
}

TEST(LatentTree, DependencyOrderResolvesEachPartFromAResolvedNeighbour) {
  Eigen::MatrixXd d(4, 4);
  d << 0, 1, 5, 9,  //
      1, 0, 2, 8,   //
      5, 2, 0, 3,   //
      9, 8, 3, 0;
  const auto order = dependency_order(d);
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0], std::make_pair(1, 0));
  EXPECT_EQ(order[1], std::make_pair(2, 1));
  EXPECT_EQ(order[2], std::make_pair(3, 2));
}

TEST(VertexDistance, GeodesicGoesAroundBackgroundAndEuclideanDoesNot) {
  // A U-shaped "hand" 0.5 m away: two vertical bars joined at the bottom, a vertex at each bar's
  // top and bottom. Lines between the bars' tops, and the diagonals, cross background.
  render::CameraIntrinsics camera;
  camera.width = 100;
  camera.height = 100;
  camera.fx = camera.fy = 100;
  camera.cx = camera.cy = 50;
  cv::Mat1f depth(100, 100, 0.0f);
  depth(cv::Rect(20, 20, 10, 60)) = 0.5f;
  depth(cv::Rect(70, 20, 10, 60)) = 0.5f;
  depth(cv::Rect(20, 70, 60, 10)) = 0.5f;
  auto at = [&](double u, double v) { return camera.unproject(u, v, 0.5); };
  const std::vector<Eigen::Vector3d> xyz = {at(25, 22), at(75, 22), at(25, 75), at(75, 75)};
  const Eigen::MatrixXd e = frame_vertex_distances(depth, camera, xyz, VertexDistance::kEuclidean);
  const Eigen::MatrixXd g = frame_vertex_distances(depth, camera, xyz, VertexDistance::kGeodesic);
  EXPECT_NEAR(e(0, 1), 0.25, 1e-9);
  EXPECT_NEAR(g(0, 2), e(0, 2), 1e-12);  // down the bar: kept
  EXPECT_NEAR(g(2, 3), e(2, 3), 1e-12);  // along the bottom: kept
  EXPECT_NEAR(g(0, 1), e(0, 2) + e(2, 3) + e(3, 1), 1e-12);  // around the U
  EXPECT_NEAR(g(0, 3), e(0, 2) + e(2, 3), 1e-12);
  // Eq. 6.2: a pair disconnected in one frame is averaged over the frames where it is not.
  VertexDistanceAverage mean(4);
  Eigen::MatrixXd cut = g;
  cut(0, 1) = cut(1, 0) = std::numeric_limits<double>::infinity();
  mean.add(g, e);
  mean.add(cut, e);
  EXPECT_NEAR(mean.mean()(0, 1), g(0, 1), 1e-12);
  EXPECT_NEAR(mean.mean()(0, 2), g(0, 2), 1e-12);
}

}  // namespace
}  // namespace handforge::estimator
