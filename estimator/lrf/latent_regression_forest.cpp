#include "estimator/lrf/latent_regression_forest.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "estimator/forest/depth_image.h"
#include "estimator/forest/mean_shift.h"
#include "estimator/hand_centroid.h"
#include "estimator/lrf/part_set.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kLrfVersion = 1;

// Checks that a tree's forks and leaves follow the LTM: descending from the root at vertex 0,
// a fork sits at an internal vertex and carries two offsets, its branches continue at the
// vertex's children, and a leaf sits at a part and names it.
void check_against_tree(const Tree& t, const LatentTree& ltm, const std::string& what) {
  std::vector<std::pair<uint32_t, int>> stack{{0, 0}};
  size_t visited = 0;
  while (!stack.empty()) {
    const auto [i, k] = stack.back();
    stack.pop_back();
    if (++visited > t.nodes.size()) throw Error(what + ": node graph revisits nodes");
    const TreeNode& n = t.nodes[i];
    if (n.kind == NodeKind::kSplit) {  // also below a part: its refinement stage
      stack.push_back({n.left, k});
      stack.push_back({n.right, k});
    } else if (n.kind == NodeKind::kFork) {
      if (ltm.is_leaf(k) || n.payload == kNoPayload || t.payload(n.payload).size() != 6)
        throw Error(what + ": division node " + std::to_string(i) + " does not match the latent tree");
      stack.push_back({n.left, ltm.children[k][0]});
      stack.push_back({n.right, ltm.children[k][1]});
    } else {
      const auto p = t.payload(n.payload);
      if (!ltm.is_leaf(k) || (p.size() != 1 && p.size() != 4) || static_cast<int>(p[0]) != k)
        throw Error(what + ": leaf node " + std::to_string(i) + " does not match the latent tree");
    }
  }
}

void write_latent_tree(BinaryWriter& w, const LatentTree& t) {
  w.u32(static_cast<uint32_t>(t.observable));
  w.u32(static_cast<uint32_t>(t.vertex_count()));
  for (int v = 0; v < t.vertex_count(); ++v) {
    w.u32(static_cast<uint32_t>(t.parent[v] + 1));
    w.u32(static_cast<uint32_t>(t.children[v][0] + 1));
    w.u32(static_cast<uint32_t>(t.children[v][1] + 1));
    w.str(t.names[v]);
  }
}

LatentTree read_latent_tree(BinaryReader& r) {
  LatentTree t;
  t.observable = static_cast<int>(r.in_range(r.u32("LTM observable vertices"), 3, 64, "LTM observable vertices"));
  const int n = static_cast<int>(r.in_range(r.u32("LTM vertices"), 3, 128, "LTM vertices"));
  for (int v = 0; v < n; ++v) {
    t.parent.push_back(static_cast<int>(r.in_range(r.u32("LTM parent"), 0, n, "LTM parent")) - 1);
    const int a = static_cast<int>(r.in_range(r.u32("LTM child"), 0, n, "LTM child")) - 1;
    const int b = static_cast<int>(r.in_range(r.u32("LTM child"), 0, n, "LTM child")) - 1;
    t.children.push_back({a, b});
    t.names.push_back(r.str("LTM vertex name"));
  }
  t.validate(r.what());
  return t;
}

}  // namespace

LrfTopology parse_lrf_topology(const std::string& name) {
  if (name == "geodesic") return LrfTopology::kGeodesic;
  if (name == "euclidean") return LrfTopology::kEuclidean;
  if (name == "random") return LrfTopology::kRandom;
  throw Error("topology '" + name + "': expected geodesic, euclidean or random");
}

const char* lrf_topology_name(LrfTopology t) {
  return t == LrfTopology::kGeodesic ? "geodesic" : t == LrfTopology::kEuclidean ? "euclidean" : "random";
}

LrfTopologyPoints parse_lrf_topology_points(const std::string& name) {
  if (name == "parts") return LrfTopologyPoints::kParts;
  if (name == "phalanges") return LrfTopologyPoints::kPhalanges;
  throw Error("topology points '" + name + "': expected parts or phalanges");
}

const char* lrf_topology_points_name(LrfTopologyPoints p) {
  return p == LrfTopologyPoints::kParts ? "parts" : "phalanges";
}

LrfTopologyPoints LrfOptions::topology_points_used() const {
  if (topology_points) return *topology_points;
  return parts == "thesis16" ? LrfTopologyPoints::kPhalanges : LrfTopologyPoints::kParts;
}

void LrfOptions::validate() const {
  if (trees < 1 || trees > 1024) throw Error("trees " + std::to_string(trees) + ", expected 1..1024");
  shard.validate(static_cast<uint64_t>(trees), "tree");
  if (threads < 0) throw Error("threads " + std::to_string(threads) + ", expected >= 0 (0 = all cores)");
  check_part_set(parts);
  if (topology_points_used() == LrfTopologyPoints::kPhalanges && parts != "thesis16")
    throw Error("topology points phalanges: defined for the thesis16 parts, expected parts with " + parts);
  search.validate();
  if (!(min_gain_m2 >= 0)) throw Error("min gain " + std::to_string(min_gain_m2) + " m^2, expected >= 0");
  if (max_stage_depth < 0 || max_stage_depth > 32) throw Error("max stage depth " + std::to_string(max_stage_depth) + ", expected 0..32");
  if (max_error_depth < 0 || max_error_depth > 32) throw Error("max error depth " + std::to_string(max_error_depth) + ", expected 0..32");
  if (min_samples_leaf < 1) throw Error("min leaf " + std::to_string(min_samples_leaf) + ", expected >= 1");
  if (node_reservoir < 0) throw Error("node reservoir " + std::to_string(node_reservoir) + ", expected >= 0");
  if (!(merge_tolerance_m >= 0)) throw Error("merge tolerance " + std::to_string(merge_tolerance_m) + " m, expected >= 0");
  if (!(division_bandwidth_m > 0)) throw Error("division bandwidth " + std::to_string(division_bandwidth_m) + " m, expected > 0");
  if (!(vote_bandwidth_m > 0)) throw Error("vote bandwidth " + std::to_string(vote_bandwidth_m) + " m, expected > 0");
}

LatentRegressionForest::LatentRegressionForest(std::string parts, LatentTree tree, Eigen::MatrixXd geodesic,
                                               Forest forest, float vote_bandwidth_m, std::string training_json)
    : parts_(std::move(parts)), tree_(std::move(tree)), geodesic_(std::move(geodesic)),
      order_(dependency_order(geodesic_)), forest_(std::move(forest)), vote_bandwidth_m_(vote_bandwidth_m),
      training_json_(std::move(training_json)) {}

std::vector<Eigen::Vector3d> LatentRegressionForest::search_parts(const cv::Mat1f& depth_m,
                                                                  const render::CameraIntrinsics& camera) const {
  const auto c = hand_centroid(depth_m, camera);
  if (!c) return {};
  const DepthMatView image(depth_m);
  // Eq. 6.3: every probe offset is scaled by the centroid's depth, wherever the vertex is.
  const float px_u = static_cast<float>(camera.fx / c->xyz_m.z()), px_v = static_cast<float>(camera.fy / c->xyz_m.z());
  auto point_at = [&](const Eigen::Vector3f& x) {
    const Eigen::Vector2d p = camera.project(x.cast<double>());
    return FeaturePoint{static_cast<float>(p.x()), static_cast<float>(p.y()), px_u, px_v};
  };
  std::vector<std::vector<WeightedPoint>> votes(tree_.observable);
  struct Visit {
    uint32_t node;
    int vertex;
    Eigen::Vector3f x;
  };
  std::vector<Visit> stack;
  for (const Tree& tree : forest_.trees) {
    stack.assign(1, {0, 0, c->xyz_m.cast<float>()});
    while (!stack.empty()) {
      Visit v = stack.back();
      stack.pop_back();
      const FeaturePoint p = point_at(v.x);
      const TreeNode* n = &tree.nodes[v.node];
      while (n->kind == NodeKind::kSplit) n = &tree.nodes[feature_response(image, n->feature, p) > n->threshold ? n->right : n->left];
      if (n->kind == NodeKind::kLeaf) {  // [part] or, refined, [part, offset]
        const auto leaf = tree.payload(n->payload);
        votes[v.vertex].push_back({leaf.size() == 4 ? v.x + Eigen::Vector3f(leaf[1], leaf[2], leaf[3]) : v.x, 1.0f});
        continue;
      }
      const float* o = tree.payload(n->payload).data();  // Algorithm 7 line 14
      stack.push_back({n->right, tree_.children[v.vertex][1], v.x + Eigen::Vector3f(o[3], o[4], o[5])});
      stack.push_back({n->left, tree_.children[v.vertex][0], v.x + Eigen::Vector3f(o[0], o[1], o[2])});
    }
  }
  // §6.5.2: per part, the vote maximum closest to its dependent vertex: mean shift climbs from the
  // dependent vertex's position to the mode whose basin holds it (one climb instead of a search
  // over all modes: T votes are few, 16 seeds cost 16 climbs). A dependent vertex out of every
  // vote's reach falls back to the densest mode.
  std::vector<Eigen::Vector3d> resolved(tree_.observable, c->xyz_m);
  MeanShiftOptions ms;
  ms.bandwidth_m = vote_bandwidth_m_;
  ms.max_seeds = static_cast<int>(forest_.trees.size());
  ms.max_modes = 1;
  for (const auto& [part, dependent] : order_) {
    float density = 0;
    const Eigen::Vector3f y = mean_shift_climb(votes[part], resolved[dependent].cast<float>(), ms, &density);
    if (density > 1e-6f) {
      resolved[part] = y.cast<double>();
    } else {
      const auto modes = mean_shift_modes(votes[part], ms);
      if (!modes.empty()) resolved[part] = modes[0].xyz.cast<double>();
    }
  }
  return {resolved.begin() + 1, resolved.end()};
}

JointEstimate LatentRegressionForest::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  const std::vector<Eigen::Vector3d> parts = search_parts(depth_m, camera);
  JointEstimate e;
  if (parts.empty()) return e;
  e.found = true;
  e.xyz_m = joints_from_parts(parts_, parts);
  e.confidence.fill(1.0);
  return e;
}

std::unique_ptr<LatentRegressionForest> LatentRegressionForest::first_trees(int trees) const {
  Forest f;
  f.trees.assign(forest_.trees.begin(), forest_.trees.begin() + std::min<size_t>(trees, forest_.trees.size()));
  return std::make_unique<LatentRegressionForest>(parts_, tree_, geodesic_, std::move(f), vote_bandwidth_m_, training_json_);
}

std::vector<uint8_t> LatentRegressionForest::encode() const {
  BinaryWriter w;
  w.u32(kLrfVersion);
  w.str(training_json_);
  w.str(parts_);
  write_latent_tree(w, tree_);
  for (int i = 0; i < tree_.observable; ++i)
    for (int j = 0; j < tree_.observable; ++j) w.f64(geodesic_(i, j));
  w.f32(vote_bandwidth_m_);
  write_forest(w, forest_);
  return std::move(w.bytes());
}

std::unique_ptr<LatentRegressionForest> LatentRegressionForest::decode(BinaryReader& r) {
  const uint32_t version = r.u32("lrf version");
  if (version != kLrfVersion)
    r.fail("lrf model version " + std::to_string(version) + ", this build reads " + std::to_string(kLrfVersion));
  std::string training = r.str("training record");
  std::string parts = r.str("part set");
  try {
    check_part_set(parts);
  } catch (const Error& e) {
    r.fail(e.what());
  }
  LatentTree tree = read_latent_tree(r);
  if (tree.parts() != static_cast<int>(part_names(parts).size()))
    r.fail("latent tree has " + std::to_string(tree.parts()) + " parts, part set " + parts + " has " +
           std::to_string(part_names(parts).size()));
  Eigen::MatrixXd geodesic(tree.observable, tree.observable);
  for (int i = 0; i < tree.observable; ++i)
    for (int j = 0; j < tree.observable; ++j) {
      geodesic(i, j) = r.f64("geodesic distance");
      if (!std::isfinite(geodesic(i, j)) || geodesic(i, j) < 0) r.fail("geodesic distance is not finite and >= 0");
    }
  const float bandwidth = r.f32("vote bandwidth");
  if (!(bandwidth > 0)) r.fail("vote bandwidth " + std::to_string(bandwidth) + ", expected > 0");
  Forest forest = read_forest(r);
  r.expect_end();
  for (size_t t = 0; t < forest.trees.size(); ++t) check_against_tree(forest.trees[t], tree, r.what() + " tree " + std::to_string(t));
  return std::make_unique<LatentRegressionForest>(std::move(parts), std::move(tree), std::move(geodesic), std::move(forest),
                                                  bandwidth, std::move(training));
}

void LatentRegressionForest::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

}  // namespace handforge::estimator
