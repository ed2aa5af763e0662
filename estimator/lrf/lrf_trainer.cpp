// Training of the Latent Regression Forest (thesis §6.5.1, Algorithm 6): topology, then the trees.
#include <algorithm>
#include <chrono>
#include <numeric>

#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/progress.h"
#include "estimator/forest/mean_shift.h"
#include "estimator/forest/node_key.h"
#include "estimator/forest/reservoir.h"
#include "estimator/hand_centroid.h"
#include "estimator/lrf/clnj.h"
#include "estimator/lrf/latent_regression_forest.h"
#include "estimator/lrf/lrf_objective.h"
#include "estimator/lrf/part_set.h"
#include "estimator/lrf/vertex_distance.h"
#include "estimator/training/segmented_hands.h"
#include "generator/frame_seed.h"

namespace handforge::estimator {

namespace {

// What training keeps of a frame while it streams by: the distances only until they are summed.
struct LrfFrame {
  DepthCrop crop;
  HandCentroid centroid;
  std::vector<Eigen::Vector3d> observable;  // centroid, then the parts
  Eigen::MatrixXd geodesic, euclidean;      // eq. 6.2's delta(I, x, y), at the topology points
};

// A node of the tree being grown, with the samples (frame at a current position) reaching it.
struct Work {
  uint32_t node = 0;
  int vertex = 0;       // LTM vertex of this stage
  uint64_t key = 1;     // path key: the node's random stream
  int depth = 0;        // split layers above it in this stage / in its error-regressor phase
  bool error_phase = false;
  std::vector<uint32_t> active;                // the stage's training samples (subsets 0..s)
  std::vector<std::vector<uint32_t>> pending;  // pending[j]: subset s + 1 + j, carried along
};

enum class Action { kSplit, kErrorPhase, kDivide };

struct Decision {
  Action action = Action::kDivide;
  DepthFeature feature;
  float threshold = 0;
  float offsets[6] = {};
};

class TreeGrower {
 public:
  TreeGrower(TrainingSet& data, const std::vector<float>& centroid_z, const render::CameraIntrinsics& camera,
             const LatentTree& ltm, const LrfOptions& o, uint64_t seed)
      : data_(data), centroid_z_(centroid_z), camera_(camera), ltm_(ltm), o_(o), seed_(seed) {}

  // frames: data image indices this tree learns from, split into the stage subsets.
  Tree grow(const std::vector<uint32_t>& frames) {
    data_.samples.clear();
    data_.sample_xyz.clear();
    const int stages = o_.stage_subsets ? height(0) : 1;
    Work root;
    root.pending.resize(stages - 1);
    for (size_t i = 0; i < frames.size(); ++i) {
      const uint32_t image = frames[i];
      const float* c = data_.image_points.data() + static_cast<size_t>(image) * data_.target_dims();  // vertex 0
      const uint32_t s = add_sample(image, Eigen::Vector3f(c[0], c[1], c[2]));
      const size_t subset = i % stages;
      (subset == 0 ? root.active : root.pending[subset - 1]).push_back(s);
    }
    Tree tree;
    tree.nodes.emplace_back();
    std::vector<Work> frontier;
    frontier.push_back(std::move(root));
    while (!frontier.empty()) {
      std::vector<Decision> decisions(frontier.size());
      tbb::parallel_for(tbb::blocked_range<size_t>(0, frontier.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) decisions[i] = decide(frontier[i]);
      });
      std::vector<Work> next;
      for (size_t i = 0; i < frontier.size(); ++i) apply(tree, std::move(frontier[i]), decisions[i], next);
      frontier = std::move(next);
    }
    return tree;
  }

 private:
  uint32_t add_sample(uint32_t image, const Eigen::Vector3f& x) {
    // Eq. 6.3: the probes are centred on the vertex, scaled by the centroid's depth.
    Eigen::Vector3d xd = x.cast<double>();
    xd.z() = std::max(xd.z(), 0.05);
    const Eigen::Vector2d p = camera_.project(xd);
    const uint32_t s = static_cast<uint32_t>(data_.samples.size());
    data_.samples.push_back({image, feature_point(p.x(), p.y(), centroid_z_[image], camera_)});
    data_.sample_xyz.insert(data_.sample_xyz.end(), {x.x(), x.y(), x.z()});
    return s;
  }

  Decision decide(const Work& w) const {
    Decision d;
    // A part's refinement stage regresses the part's own offset, entered twice in the 6-D objective:
    // the gain is twice the 3-D one, so --min-gain stops it at half the 3-D variance reduction.
    const bool part = ltm_.is_leaf(w.vertex);
    const LatentOffsetObjective objective(part ? w.vertex : ltm_.children[w.vertex][0],
                                          part ? w.vertex : ltm_.children[w.vertex][1]);
    const std::vector<uint32_t>& chooser = w.error_phase ? w.pending[0] : w.active;
    const int cap = w.error_phase ? o_.max_error_depth : o_.max_stage_depth;
    generator::Rng rng(generator::frame_seed(seed_, w.key, w.error_phase ? 5 : 1));
    if (w.depth < cap && chooser.size() >= 2 * static_cast<size_t>(o_.min_samples_leaf)) {
      std::span<const uint32_t> search = chooser;
      std::vector<uint32_t> subset;
      if (o_.node_reservoir > 0 && chooser.size() > static_cast<size_t>(o_.node_reservoir)) {
        subset = reservoir_sample(chooser, o_.node_reservoir, rng);
        std::sort(subset.begin(), subset.end());
        search = subset;
      }
      SplitSearchOptions so = o_.search;
      so.min_child_samples = std::max<int>(1, static_cast<int>(static_cast<double>(o_.min_samples_leaf) * search.size() / chooser.size()));
      const SplitCandidate best = find_best_split(data_, objective, search, so, rng);
      if (best.valid && best.gain > o_.min_gain_m2) {
        const size_t right = static_cast<size_t>(std::count_if(chooser.begin(), chooser.end(), [&](uint32_t s) {
          return data_.response(s, best.feature) > best.threshold;
        }));
        const size_t min = static_cast<size_t>(o_.min_samples_leaf);
        if (right >= min && chooser.size() - right >= min) {
          d.action = Action::kSplit;
          d.feature = best.feature;
          d.threshold = best.threshold;
          return d;
        }
      }
    }
    if (!part && !w.error_phase && o_.error_regressor && !w.pending.empty() &&
        w.pending[0].size() >= 2 * static_cast<size_t>(o_.min_samples_leaf)) {
      d.action = Action::kErrorPhase;
      return d;
    }
    // Division: the offsets' modes, from the error regressor's fresh samples when it ran.
    const std::vector<uint32_t>* source = &w.active;
    if (w.error_phase && !w.pending[0].empty()) source = &w.pending[0];
    if (source->empty() && !w.pending.empty()) source = &w.pending[0];
    MeanShiftOptions ms;
    ms.bandwidth_m = o_.division_bandwidth_m;
    ms.max_modes = 1;
    for (int c = 0; c < 2; ++c) {
      std::vector<WeightedPoint> points;
      points.reserve(source->size());
      for (uint32_t s : *source) {
        float t[6];
        objective.offsets(data_, s, t);
        points.push_back({Eigen::Vector3f(t[3 * c], t[3 * c + 1], t[3 * c + 2]), 1.0f});
      }
      const auto modes = mean_shift_modes(points, ms);
      for (int k = 0; k < 3; ++k) d.offsets[3 * c + k] = modes.empty() ? 0.0f : modes[0].xyz[k];
    }
    return d;
  }

  void apply(Tree& tree, Work w, const Decision& d, std::vector<Work>& next) {
    if (d.action == Action::kErrorPhase) {
      w.error_phase = true;
      w.depth = 0;
      next.push_back(std::move(w));
      return;
    }
    if (d.action == Action::kSplit) {
      TreeNode& n = tree.nodes[w.node];
      n.kind = NodeKind::kSplit;
      n.feature = d.feature;
      n.threshold = d.threshold;
      n.left = static_cast<uint32_t>(tree.nodes.size());
      n.right = n.left + 1;
      Work side[2];
      for (int c = 0; c < 2; ++c) {
        side[c].node = n.left + c;
        side[c].vertex = w.vertex;
        side[c].key = child_key(w.key, c);
        side[c].depth = w.depth + 1;
        side[c].error_phase = w.error_phase;
        side[c].pending.resize(w.pending.size());
      }
      auto route = [&](const std::vector<uint32_t>& from, std::vector<uint32_t>& l, std::vector<uint32_t>& r) {
        for (uint32_t s : from) (data_.response(s, d.feature) > d.threshold ? r : l).push_back(s);
      };
      route(w.active, side[0].active, side[1].active);
      for (size_t j = 0; j < w.pending.size(); ++j) route(w.pending[j], side[0].pending[j], side[1].pending[j]);
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
      next.push_back(std::move(side[0]));
      next.push_back(std::move(side[1]));
      return;
    }
    if (ltm_.is_leaf(w.vertex)) {  // end of a part's refinement stage: the leaf votes x + offset
      const float leaf[4] = {static_cast<float>(w.vertex), d.offsets[0], d.offsets[1], d.offsets[2]};
      tree.nodes[w.node].kind = NodeKind::kLeaf;
      tree.nodes[w.node].payload = tree.add_payload(std::span<const float>(leaf, 4));
      return;
    }
    // Division node (Algorithm 6 line 18): both children continue from the predicted positions,
    // with the next subset joining the training samples (line 19).
    TreeNode& n = tree.nodes[w.node];
    n.kind = NodeKind::kFork;
    n.payload = tree.add_payload(std::span<const float>(d.offsets, 6));
    n.left = static_cast<uint32_t>(tree.nodes.size());
    n.right = n.left + 1;
    const uint32_t first = n.left;
    tree.nodes.emplace_back();
    tree.nodes.emplace_back();
    for (int c = 0; c < 2; ++c) {
      const int vertex = ltm_.children[w.vertex][c];
      const uint32_t node = first + c;
      if (ltm_.is_leaf(vertex) && !o_.refine_parts) {
        const float id = static_cast<float>(vertex);
        tree.nodes[node].kind = NodeKind::kLeaf;
        tree.nodes[node].payload = tree.add_payload(std::span<const float>(&id, 1));
        continue;
      }
      const Eigen::Vector3f offset(d.offsets[3 * c], d.offsets[3 * c + 1], d.offsets[3 * c + 2]);
      auto moved = [&](const std::vector<uint32_t>& from, std::vector<uint32_t>& to) {
        for (uint32_t s : from) {
          const float* x = data_.sample_xyz.data() + 3 * static_cast<size_t>(s);
          to.push_back(add_sample(data_.samples[s].image, Eigen::Vector3f(x[0], x[1], x[2]) + offset));
        }
      };
      Work child;
      child.node = node;
      child.vertex = vertex;
      child.key = child_key(w.key, 2 + c);
      moved(w.active, child.active);
      if (!w.pending.empty()) moved(w.pending[0], child.active);
      child.pending.resize(w.pending.empty() ? 0 : w.pending.size() - 1);
      for (size_t j = 1; j < w.pending.size(); ++j) moved(w.pending[j], child.pending[j - 1]);
      // A branch with fewer stages below than subsets left takes the rest in earlier.
      const size_t allowed = static_cast<size_t>(std::max(0, height(vertex) - 1));
      while (child.pending.size() > allowed) {
        const std::vector<uint32_t> last = std::move(child.pending.back());
        child.pending.pop_back();
        auto& into = child.pending.empty() ? child.active : child.pending.back();
        into.insert(into.end(), last.begin(), last.end());
      }
      next.push_back(std::move(child));
    }
  }

  // Internal vertices on the longest path from v down to a part, v included.
  int height(int v) const {
    if (ltm_.is_leaf(v)) return 0;
    return 1 + std::max(height(ltm_.children[v][0]), height(ltm_.children[v][1]));
  }

  TrainingSet& data_;
  const std::vector<float>& centroid_z_;
  const render::CameraIntrinsics& camera_;
  const LatentTree& ltm_;
  const LrfOptions& o_;
  uint64_t seed_;
};

}  // namespace

std::unique_ptr<LatentRegressionForest> train_lrf(const TrainingFrames& frames, const LrfOptions& o, LrfSummary* summary) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  const render::CameraIntrinsics& camera = frames.camera();
  std::vector<std::string> names{"C"};
  for (auto& n : part_names(o.parts)) names.push_back(n);
  const int observable = static_cast<int>(names.size());

  // Eq. 6.2, summed in frame order as the frames stream by; the crops and the observable vertices
  // are kept (flat, `observable` per frame) until the LTM says which vertices the trees regress.
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  VertexDistanceAverage geodesic(observable), euclidean(observable);
  TrainingSet data;
  std::vector<float> centroid_z;
  std::vector<Eigen::Vector3d> observed;
  data.images.reserve(frames.size());
  centroid_z.reserve(frames.size());
  observed.reserve(frames.size() * static_cast<size_t>(observable));
  stream_segmented_hands<LrfFrame>(
      frames, threads,
      [&](const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid& c) {
        LrfFrame lf{DepthCrop::from_depth(hand), c, {c.xyz_m}, {}, {}};
        CanonicalXyz joints;
        std::copy(f.joints_xyz().begin(), f.joints_xyz().end(), joints.begin());
        for (const auto& p : parts_from_joints(o.parts, joints)) lf.observable.push_back(p);
        std::vector<Eigen::Vector3d> points = lf.observable;  // the centroid, then the topology points
        if (o.topology_points_used() == LrfTopologyPoints::kPhalanges) {
          const std::vector<Eigen::Vector3d> centres = phalanx_centres(joints);
          std::copy(centres.begin(), centres.end(), points.begin() + 1);
        }
        lf.geodesic = frame_vertex_distances(hand, camera, points, VertexDistance::kGeodesic);
        lf.euclidean = frame_vertex_distances(hand, camera, points, VertexDistance::kEuclidean);
        return lf;
      },
      [&](LrfFrame&& s) {
        geodesic.add(s.geodesic, s.euclidean);
        euclidean.add(s.euclidean, s.euclidean);
        data.images.push_back(std::move(s.crop));
        centroid_z.push_back(static_cast<float>(s.centroid.xyz_m.z()));
        observed.insert(observed.end(), s.observable.begin(), s.observable.end());
      });
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (geodesic.frames() == 0) throw Error(frames.dir() + ": no frame has hand pixels (labels 1..16) to train from");
  const Eigen::MatrixXd geodesic_mean = geodesic.mean();
  LatentTree ltm;
  if (o.topology == LrfTopology::kRandom) {
    generator::Rng rng(generator::frame_seed(o.topology_seed, 0, 7));
    ltm = random_latent_tree(names, rng);
  } else {
    const Eigen::MatrixXd d = o.topology == LrfTopology::kGeodesic ? geodesic_mean : euclidean.mean();
    ltm = from_unrooted(chow_liu_neighbour_joining(d, o.merge_tolerance_m), d, names);
  }

  // One sample per frame and stage; every LTM vertex's true position per frame.
  data.target_points = ltm.vertex_count();
  data.image_points.reserve(data.images.size() * static_cast<size_t>(data.target_dims()));
  for (size_t i = 0; i < data.images.size(); ++i) {
    const auto first = observed.begin() + static_cast<std::ptrdiff_t>(i * observable);
    for (const auto& x : vertex_positions(ltm, std::vector<Eigen::Vector3d>(first, first + observable)))
      for (int k = 0; k < 3; ++k) data.image_points.push_back(static_cast<float>(x[k]));
  }
  observed = {};
  const size_t n = data.images.size();
  const size_t per_tree = o.frames_per_tree == 0 || o.frames_per_tree >= n ? n : o.frames_per_tree;

  // Only this shard's trees (all by default): tree t depends on (seed, t) alone.
  const int first = static_cast<int>(o.shard.first(o.trees)), end = static_cast<int>(o.shard.end(o.trees));
  Forest forest;
  forest.trees.resize(end - first);
  Progress progress("train lrf", static_cast<uint64_t>(end - first), 0, o.progress);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    for (int t = first; t < end; ++t) {
      const uint64_t tree_seed = generator::frame_seed(o.seed, static_cast<uint64_t>(t), 3);
      std::vector<uint32_t> all(n);
      std::iota(all.begin(), all.end(), 0u);
      generator::Rng rng(generator::frame_seed(tree_seed, 0, 4));
      std::vector<uint32_t> mine = per_tree == n ? all : reservoir_sample(all, per_tree, rng);
      // A random order: the stage subsets are every stages-th frame of it (disjoint, random).
      for (size_t i = mine.size(); i > 1; --i) std::swap(mine[i - 1], mine[rng.below(i)]);
      forest.trees[t - first] = TreeGrower(data, centroid_z, camera, ltm, o, tree_seed).grow(mine).depth_first();
      progress.add();
    }
  });
  progress.finish();

  const nlohmann::json record = {{"data", frames.dir()},
                                 {"depth", depth_source_name(frames.depth_source())},
                                 {"frames", n},
                                 {"seed", o.seed},
                                 {"trees", o.trees},
                                 {"parts", o.parts},
                                 {"topology", lrf_topology_name(o.topology)},
                                 {"topology_points", lrf_topology_points_name(o.topology_points_used())},
                                 {"error_regressor", o.error_regressor},
                                 {"stage_subsets", o.stage_subsets},
                                 {"refine_parts", o.refine_parts},
                                 {"min_gain_m2", o.min_gain_m2}};
  if (summary) {
    summary->frames = n;
    summary->skipped = frames.size() - n;
    summary->threads = threads;
    summary->stages = ltm.stages();
    summary->shape = forest.shape();
    summary->read_seconds = read_seconds;
    summary->train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - read_seconds;
  }
  return std::make_unique<LatentRegressionForest>(o.parts, std::move(ltm), geodesic_mean, std::move(forest),
                                                  o.vote_bandwidth_m, record.dump());
}

}  // namespace handforge::estimator
