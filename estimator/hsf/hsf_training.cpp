// train_hsf (thesis §7.6.4, Algorithm 10): one forest per kinematic node, grown from the frames'
// exact pose parameters. Each frame gives every node `jitters` samples at the node's ground-truth
// evaluation position x_l (the hand centroid, or the node's input joint) moved by up to
// `jitter_px` in u and v (so the forest tolerates the error of the parent's estimate), labelled
// with (j_l, q_l): the offsets from that point to the node's child joints, which the splits
// minimise (eq. 3.3), and the partial pose, which the leaves model (partial_pose_leaf.h). Layers 3
// and 4 read both the offsets and the probes in their parent bone's true frame (NodeFrame,
// kinematic_nodes.h), as HSO reads them in the frame of the parent's chosen sample.
#include <algorithm>
#include <chrono>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/mix64.h"
#include "estimator/hsf/hsf_corpus.h"
#include "estimator/training/segmented_hands.h"
#include "render/hand/default_model.h"

namespace handforge::estimator {

namespace {

// The frames' records must carry what HSF learns from: exact pose and shape, one side, no
// optional thumb DoF (Algorithm 8 has no node for it).
void check_records(const TrainingFrames& frames) {
  const auto& records = frames.records();
  for (const generator::DatasetFrame& r : records) {
    const std::string where = frames.dir() + ": frame " + r.id;
    if (!r.pose || !r.shape)
      throw Error(where + " has no pose or shape parameters; hsf trains on generated frames (frames.jsonl pose, shape)");
    if (r.shape->side != records.front().shape->side)
      throw Error(where + " is a " + (r.shape->side == render::Side::kLeft ? "left" : "right") +
                  " hand and the first frame is not; an hsf model learns one side");
    if (r.pose->angles[render::kThumbMcpAbd] != 0.0)
      throw Error(where + ": thumb_mcp_abd = " + std::to_string(r.pose->angles[render::kThumbMcpAbd]) +
                  " rad; the 12 nodes of thesis Algorithm 8 have no place for that optional DoF (expected 0)");
  }
}

// The shape the model renders and poses with: the training shapes' mean.
render::HandShape mean_shape(const TrainingFrames& frames) {
  render::HandShape m;
  m.hand_length = m.hand_width = m.palm_width_delta = m.palm_height_delta = 0;
  const auto& records = frames.records();
  for (const generator::DatasetFrame& r : records) {
    const render::HandShape& s = *r.shape;
    m.hand_length += s.hand_length, m.hand_width += s.hand_width;
    for (int f = 0; f < render::kFingerCount; ++f) m.finger_length_delta[f] += s.finger_length_delta[f];
    m.palm_width_delta += s.palm_width_delta, m.palm_height_delta += s.palm_height_delta;
  }
  const double n = static_cast<double>(records.size());
  m.hand_length /= n, m.hand_width /= n, m.palm_width_delta /= n, m.palm_height_delta /= n;
  for (double& d : m.finger_length_delta) d /= n;
  m.side = records.front().shape->side;
  return m;
}

// Replaces data's samples and targets with node `node`'s, and returns the partial poses (one row
// of q_l per sample).
std::vector<float> node_samples(int node, const std::vector<HsfFrame>& frames, const HsfOptions& o,
                                const render::CameraIntrinsics& camera, TrainingSet& data) {
  const KinematicNode& k = hsf_nodes()[node];
  data.samples.clear(), data.image_points.clear(), data.sample_xyz.clear();
  data.target_points = static_cast<int>(k.outputs.size());
  std::vector<float> params;
  for (uint32_t i = 0; i < frames.size(); ++i) {
    const HsfFrame& f = frames[i];
    // Offsets in the parent frame (kinematic_nodes.h): R^T y - R^T x = R^T (y - x).
    const NodeFrame frame = node_frame(node, f.posed, camera);
    const Eigen::Matrix3d to_parent = frame.rotation.transpose();
    for (int j : k.outputs) {
      const Eigen::Vector3d y = to_parent * f.joints[j];
      for (int d = 0; d < 3; ++d) data.image_points.push_back(static_cast<float>(y[d]));
    }
    const Eigen::Vector3d x = k.input_joint < 0 ? f.centroid.xyz_m : f.joints[k.input_joint];
    if (!(x.z() > 0.05)) continue;
    const Eigen::Vector2d uv = camera.project(x);
    for (int s = 0; s < o.jitters; ++s) {
      generator::Rng rng(generator::stream_seed(o.forest.seed, i, 100 + node, s));
      const double u = uv.x() + rng.uniform(-o.jitter_px, o.jitter_px);
      const double v = uv.y() + rng.uniform(-o.jitter_px, o.jitter_px);
      const Eigen::Vector3d xs = camera.unproject(u, v, x.z());
      FeaturePoint p = feature_point(u, v, x.z(), camera);
      p.cos_a = frame.cos_a, p.sin_a = frame.sin_a;
      data.samples.push_back({i, p});
      const Eigen::Vector3d xs_parent = to_parent * xs;
      for (int d = 0; d < 3; ++d) data.sample_xyz.push_back(static_cast<float>(xs_parent[d]));
      const Eigen::VectorXd q = partial_pose(node, f.pose, xs);
      for (Eigen::Index d = 0; d < q.size(); ++d) params.push_back(static_cast<float>(q[d]));
    }
  }
  return params;
}

// The grown forests per tree (of every node) and training frame at the default options: the
// 20K-frame model's 40.2 MB over 4 trees and 20,000 frames (docs/reproduction/hso.md, "Training");
// their leaves grow with the data.
constexpr double kHsfTreeBytes = 503;
// Node 1's five joints, the most a node regresses (kinematic_nodes.cpp), and the quaternion, the
// longest partial pose.
constexpr int kMostNodeOutputs = 5;
constexpr int kMostPoseDims = 4;

}  // namespace

FrameCost hsf_frame_cost(const HsfOptions& o) {
  FrameCost c;
  // Every frame's slot, its copy in the frames kept (grown by doubling: up to twice) and its crop's
  // emptied slot, beside the crop the training set keeps (its vector also grown by doubling).
  c.held_bytes = sizeof(std::optional<HsfFrame>) + 2 * sizeof(HsfFrame) + sizeof(std::optional<DepthCrop>) +
                 sizeof(DepthCrop);
  // One node's samples at a time, in vectors grown by doubling and kept at the largest node's size:
  // per jittered sample the sample, its point and its partial pose, twice, and per tree growing at
  // once its index.
  c.samples = static_cast<size_t>(o.jitters);
  c.sample_bytes = 2 * (sizeof(TrainingSample) + 3 * sizeof(float) + kMostPoseDims * sizeof(float)) +
                   std::max(o.forest.trees, o.wrist_forest.trees) * kTreeIndexBytes;
  c.target_points = 2 * kMostNodeOutputs;
  c.forest_bytes = std::max(o.forest.trees, o.wrist_forest.trees) * kHsfTreeBytes;
  c.search_row = 3 * kMostNodeOutputs + 2;  // CovarianceTrace's row (quality_function.cpp)
  return c;
}

SearchCost hsf_search_cost(const HsfOptions& o) {
  const int fingers = o.forest.tree.node_reservoir, wrist = o.wrist_forest.tree.node_reservoir;
  return {o.forest.threads, fingers == 0 || wrist == 0 ? 0 : std::max(fingers, wrist)};  // 0: unbounded
}

HsfCorpus read_hsf_corpus(const TrainingFrames& frames, const HsfOptions& options) {
  options.validate();
  check_records(frames);
  if (frames.size() == 0) throw Error(frames.dir() + ": no frames to train an hsf from");
  // The model renders its hypotheses with hso_golden_model (the golden energy, eq. 7.2): a missing
  // or unreadable mesh fails here, before the frames are read and the forests grown, not after.
  const render::HandShape shape = mean_shape(frames);
  (void)hso_golden_model(shape.side);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::optional<HsfFrame>> slots(frames.size());
  std::vector<std::optional<DepthCrop>> crops(frames.size());
  for_each_segmented_hand(frames, options.forest.threads,
                          [&](size_t i, const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid& c) {
                            crops[i] = DepthCrop::from_depth(hand);
                            const render::HandPose& pose = *f.record->pose;
                            const render::PosedSkeleton posed =
                                render::forward_kinematics(render::make_rest_skeleton(*f.record->shape), pose);
                            slots[i] = HsfFrame{c, f.joints_xyz(), pose, posed};
                          });
  HsfCorpus corpus;
  corpus.dir = frames.dir();
  corpus.camera = frames.camera();
  corpus.depth = frames.depth_source();
  for (size_t i = 0; i < slots.size(); ++i) {
    if (!slots[i]) continue;
    corpus.hands.push_back(*slots[i]);
    corpus.crops.push_back(std::move(*crops[i]));
  }
  if (corpus.hands.empty()) throw Error(frames.dir() + ": no frame has hand pixels (labels 1..16) to train from");
  corpus.shape = shape;
  corpus.skipped = frames.size() - corpus.hands.size();
  corpus.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return corpus;
}

std::unique_ptr<HierarchicalSamplingForest> grow_hsf(const std::vector<HsfFrame>& hands, std::vector<DepthCrop> crops,
                                                     const HsfCorpus& corpus, const HsfOptions& options,
                                                     HsfSummary* summary) {
  options.validate();
  TrainingSet data;
  data.images = std::move(crops);
  HsfSummary s;
  std::array<Forest, kHsfNodeCount> forests;
  const CovarianceTrace quality;
  for (int node = 0; node < kHsfNodeCount; ++node) {
    const KinematicNode& k = hsf_nodes()[node];
    const std::vector<float> params = node_samples(node, hands, options, corpus.camera, data);
    if (data.samples.empty()) throw Error(corpus.dir + ": no frame has hsf node " + std::to_string(node) + "'s joint in front of the camera");
    ForestOptions fo = options.forest_of(node);
    fo.threads = options.forest.threads, fo.progress = options.forest.progress;
    fo.seed = mix64(options.forest.seed ^ mix64(static_cast<uint64_t>(node) + 1));
    fo.progress_label = "train hsf node " + std::to_string(node + 1) + "/" + std::to_string(kHsfNodeCount);
    const PartialPoseLeaf leaf(params, k.dims, k.quaternion, k.min_std, options.leaf);
    ForestSummary fs;
    forests[node] = train_forest(data, quality, leaf, fo, &fs);
    s.trees = fs.trees, s.threads = fs.threads;
    s.samples += fs.samples, s.nodes += fs.nodes, s.leaves += fs.leaves;
    s.max_depth = std::max(s.max_depth, fs.max_depth);
    s.train_seconds += fs.seconds;
  }
  s.frames = hands.size();
  if (summary) *summary = s;

  const nlohmann::json record = {{"data", corpus.dir},
                                 {"depth", depth_source_name(corpus.depth)},
                                 {"frames", hands.size()},
                                 {"seed", options.forest.seed},
                                 {"trees", options.forest.trees},
                                 {"max_depth", options.forest.tree.max_depth},
                                 {"wrist_max_depth", options.wrist_forest.tree.max_depth},
                                 {"jitters", options.jitters}};  // no times: bytes depend on the seed only
  return std::make_unique<HierarchicalSamplingForest>(std::move(forests), corpus.shape, corpus.camera, options.search,
                                                      record.dump());
}

std::unique_ptr<HierarchicalSamplingForest> train_hsf(const TrainingFrames& frames, const HsfOptions& options,
                                                      HsfSummary* summary) {
  HsfCorpus corpus = read_hsf_corpus(frames, options);
  std::unique_ptr<HierarchicalSamplingForest> model =
      grow_hsf(corpus.hands, std::move(corpus.crops), corpus, options, summary);
  if (summary) summary->skipped = corpus.skipped, summary->read_seconds = corpus.read_seconds;
  return model;
}

}  // namespace handforge::estimator
