#pragma once
// Hierarchical sampling forests and hierarchical sampling optimisation (thesis Ch. 7, §7.6,
// Algorithms 8-10; docs/design.md §8). One regression forest per node of the kinematic tree
// (kinematic_nodes.h), evaluated at a single pixel: the projection of the node's evaluation
// position x_l, with features normalised by that position's depth (eq. 6.3). Its leaves store a
// Gaussian mixture over the node's partial pose q_l (partial_pose_leaf.h).
//
// HSO (Algorithm 9): a hypothesis starts at the hand centroid; each node draws M samples of q_l
// from the mixtures of its trees' leaves, keeps the one whose child positions score the lowest
// silver energy (eq. 7.4-7.6, render/energy/silver_energy.h) and passes those positions to its
// children. N hypotheses are built so and the one with the lowest golden energy (eq. 7.2, the
// renderer's render-and-compare over both silhouettes' boxes, render/energy/) is the estimate;
// with HsoOptions::blend, the estimate's joints are the hypotheses' mean weighted by that energy.
//
// The model keeps the camera it was trained for (a frame from another camera is refused: the
// forest learnt that sensor's image sizes and noise) and the hand shape the silver energy's
// forward kinematics and the golden energy's renders use: the mean of the training shapes.
#include <array>
#include <memory>
#include <string>

#include "estimator/estimator.h"
#include "estimator/forest/forest.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/hand_centroid.h"
#include "estimator/hsf/kinematic_nodes.h"
#include "estimator/hsf/partial_pose_leaf.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/training/memory_estimate.h"
#include "estimator/training/training_frames.h"
#include "render/energy/silver_energy.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/shape.h"

namespace handforge::estimator {

// Test-time search; stored in the model, overridable per run (handforge eval / run / bench
// estimate --samples, --hypotheses).
struct HsoOptions {
  int samples = 8;          // M per node (§7.6.1)
  int hypotheses = 4;       // N full hypotheses ranked by the golden energy
  uint64_t seed = 1;        // hypothesis n draws from its own stream of this seed: estimates are repeatable
  // Points per bone the silver energy also scores, evenly spaced inside each bone from the node's
  // input joint to its outputs (and between a finger's last two joints): eq. 7.5-7.6 along the
  // bones, not only at the joints. 0 = the thesis' eq. 7.4 (joints only). A test-time option
  // (eval / run / bench --bone-points), not stored in the model.
  int bone_points = 0;
  // Weight of the finger-level golden energy (finger_golden_energy.h) added to the silver energy of
  // a finger node's samples (layers 3 and 4); 0 = the thesis' silver energy alone. A test-time
  // option (eval / run / bench --finger-golden), not stored in the model.
  double finger_golden = 0;
  // Distinct draws K of the wrist layers (1 and 2) among the N hypotheses: hypothesis n >= K takes
  // hypothesis n mod K's wrist and palm rotation and draws only its fingers, so the golden energy
  // ranks more finger draws per wrist for the same search (docs/reproduction/hso.md, "Sharing the
  // wrist layers"). 0 = N: every hypothesis draws its own (the thesis' Algorithm 9). A test-time
  // option (eval / run / bench --wrist-draws), not stored in the model.
  int wrist_draws = 0;
  // With blend R > 0 the estimate's joints are the mean of the N hypotheses' joints weighted by
  // exp(-(E_n - E_min) / (R E_min)), E the golden energy (eq. 7.2): a soft version of Algorithm 9's
  // argmin, which averages out the independent errors of hypotheses that explain the image almost
  // as well as the best (docs/reproduction/hso.md, "Blending the best hypotheses"). The weights'
  // scale follows E_min, which grows with the hand's size in the image and the sensor's noise. The
  // estimate's pose stays the best hypothesis'. 0 = the thesis' best hypothesis. A test-time
  // option (eval / run / bench --blend), not stored in the model.
  double blend = 0;
  render::SilverEnergyOptions silver;
  void validate() const;    // throws Error naming the field

  static constexpr int kMaxSamples = 1000, kMaxHypotheses = 1000;  // Fig. 7.8a runs M = 1 up to N = 1000
  static constexpr int kMaxBonePoints = 16;
  static constexpr double kMaxFingerGolden = 100;
  static constexpr double kMaxBlend = 10;
};

struct HsfOptions {
  // Layers 3 and 4 (the fingers); its seed, mixed with the node index, and threads serve every node.
  ForestOptions forest = default_forest();
  // Layers 1 and 2 (wrist position and rotation): every joint of a hypothesis inherits their error
  // (docs/reproduction/hso.md, "Where the error comes from"), so they get the holistic forest's
  // depth (baselines/holistic_forest.h) and twice the finger nodes' split candidates.
  ForestOptions wrist_forest = default_wrist_forest();
  PartialPoseLeafOptions leaf;
  int jitters = 5;          // training examples per image and node (§7.6.4)
  double jitter_px = 5.0;   // each jittered by up to this many pixels in u and v (§7.6.4)
  HsoOptions search;
  void validate() const;

  static ForestOptions default_forest() {
    ForestOptions f;
    f.trees = 4;
    f.tree.max_depth = 16;
    f.tree.min_samples_leaf = 10;  // a leaf's mixture needs a few samples per component
    f.tree.search.candidate_features = 100;
    f.tree.search.candidate_thresholds = 10;
    f.samples_per_tree = 0;
    return f;
  }
  static ForestOptions default_wrist_forest() {
    ForestOptions f = default_forest();
    f.tree.max_depth = 20;
    f.tree.search.candidate_features = 200;
    return f;
  }
  const ForestOptions& forest_of(int node) const { return hsf_nodes()[node].layer <= 2 ? wrist_forest : forest; }
};

struct HsfSummary {
  int trees = 0, threads = 0;
  uint64_t samples = 0, nodes = 0, leaves = 0;  // over the 12 forests
  uint32_t max_depth = 0;
  size_t frames = 0, skipped = 0;               // skipped: frames without hand pixels
  double read_seconds = 0, train_seconds = 0;
};

// The hand model HSO renders its hypotheses with for the golden energy (eq. 7.2): the bundled
// coarse fitting mesh of `side` (render/hand/default_model.h). Throws Error when it cannot be loaded.
render::HandModel hso_golden_model(render::Side side);

// An estimator searched by HSO (this file's model, and one per rotation cluster,
// estimator/rotation/rotation_clustered_hsf.h): what apply_hso_overrides sets.
class HsoEstimator : public Estimator {
 public:
  virtual const HsoOptions& search() const = 0;
  virtual void set_search(const HsoOptions& search) = 0;  // validated
};

// The best of a frame's hypotheses: its joints and its golden energy (eq. 7.2, on HSO's coarse grid).
struct HsoBest {
  JointEstimate joints;
  double golden_energy = 0;
};

class HierarchicalSamplingForest final : public HsoEstimator, public SequenceEstimator {
 public:
  HierarchicalSamplingForest(std::array<Forest, kHsfNodeCount> forests, render::HandShape shape,
                             render::CameraIntrinsics camera, HsoOptions search, std::string training_json);
  ~HierarchicalSamplingForest() override;
  std::string kind() const override { return "hsf"; }
  // depth_m: the segmented hand; camera: must equal camera() (throws Error otherwise).
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override;
  // The same search with the previous frame's partial poses as one more candidate per node (§7.6.1).
  JointEstimate estimate_following(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                   const render::HandPose& previous) const override;

  const HsoOptions& search() const override { return search_; }
  void set_search(const HsoOptions& search) override;  // validated

  // Throws Error naming both cameras unless `camera` is camera().
  void require_camera(const render::CameraIntrinsics& camera) const;
  // Algorithm 9's hypotheses 0 .. hypotheses - 1 of a segmented frame (camera()'s), the best by
  // the golden energy; with one hypothesis its energy is computed only when `score_single`
  // (estimate() ranks nothing then). Joint confidences: the silver energy's terms. `previous`: the
  // pose chosen for the previous frame of a sequence (estimate_following), or null.
  HsoBest search_best(const cv::Mat1f& depth_m, const HandCentroid& centroid, int hypotheses, bool score_single,
                      const render::HandPose* previous = nullptr) const;
  const render::HandShape& shape() const { return shape_; }
  const render::CameraIntrinsics& camera() const { return camera_; }
  const std::array<Forest, kHsfNodeCount>& forests() const { return forests_; }

  std::vector<uint8_t> encode() const;
  // Throws Error naming the file on any inconsistency (leaf mixtures included).
  static std::unique_ptr<HierarchicalSamplingForest> decode(BinaryReader& r);
  // One hsf payload from r, which then stands after it (a part of a larger payload).
  static std::unique_ptr<HierarchicalSamplingForest> decode_part(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  class Search;  // per-frame state of Algorithm 9
  class Renderers;
  void decode_leaves();

  std::array<Forest, kHsfNodeCount> forests_;
  // Per node, per tree, per payload: the decoded leaf mixture (what sampling reads).
  std::array<std::vector<std::vector<std::vector<GaussianComponent>>>, kHsfNodeCount> leaves_;
  render::HandShape shape_;
  render::CameraIntrinsics camera_;
  HsoOptions search_;
  std::string training_json_;
  std::unique_ptr<Renderers> renderers_;
};

// What train_hsf holds per frame and how its split searches run (estimator/training/memory_estimate.h),
// for `train` to refuse a corpus that would not fit before reading it.
FrameCost hsf_frame_cost(const HsfOptions& options);
SearchCost hsf_search_cost(const HsfOptions& options);

// Frames need their exact pose and shape parameters (generated corpora; frames.jsonl), one hand
// side and no optional thumb DoF; the hands are segmented with their label maps (parts 1..16).
std::unique_ptr<HierarchicalSamplingForest> train_hsf(const TrainingFrames& frames, const HsfOptions& options,
                                                      HsfSummary* summary = nullptr);

// The test-time search options of eval / run / bench estimate (HsoOptions), each kept as the
// model has it when not given.
inline constexpr int kKeepHsoOption = -1;
struct HsoOverrides {
  int samples = 0, hypotheses = 0;  // 0 = keep
  int bone_points = kKeepHsoOption;
  double finger_golden = kKeepHsoOption;
  int wrist_draws = 0;              // 0 = every hypothesis its own
  double blend = kKeepHsoOption;
};

// Applies `overrides` to a loaded estimator; throws Error naming `model_path` when one is given for
// a model that is not searched by HSO (HsoEstimator: hsf, hsf-rotation), and the option's range
// (HsoOptions::validate) when out of it.
void apply_hso_overrides(Estimator& estimator, const HsoOverrides& overrides, const std::string& model_path);

}  // namespace handforge::estimator
