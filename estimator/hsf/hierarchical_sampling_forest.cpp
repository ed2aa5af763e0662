#include "estimator/hsf/hierarchical_sampling_forest.h"

#include <algorithm>
#include <limits>
#include <mutex>
#include <optional>

#include "core/error.h"
#include "core/number_text.h"
#include "estimator/hand_centroid.h"
#include "estimator/hsf/bone_points.h"
#include "estimator/hsf/finger_golden_energy.h"
#include "estimator/hsf/hypothesis_blend.h"
#include "estimator/model_file/model_file.h"
#include "render/energy/depth_pyramid.h"
#include "render/energy/golden_energy.h"
#include "render/energy/render_compare.h"
#include "render/hand/default_model.h"
#include "render/hand/joint_limits.h"
#include "render/hand/kinematics.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::estimator {

namespace {

void require_in(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw Error(std::string(field) + " " + std::to_string(value) + ", expected " + std::to_string(lo) + ".." +
                std::to_string(hi));
}

std::string camera_text(const render::CameraIntrinsics& c) {
  return std::to_string(c.width) + "x" + std::to_string(c.height) + " (fx " + number_text(c.fx) + ", fy " +
         number_text(c.fy) + ", cx " + number_text(c.cx) + ", cy " + number_text(c.cy) + ")";
}

// Where node features are read (eq. 6.3 normalised by x's depth): a point behind the camera is
// pulled in front of it, so a wild sample cannot make the probes divide by zero.
// The probes turn with the node's parent frame (NodeFrame), as in training.
FeaturePoint evaluation_point(const Eigen::Vector3d& x, const NodeFrame& frame, const render::CameraIntrinsics& camera) {
  const Eigen::Vector3d p(x.x(), x.y(), std::max(x.z(), 0.05));
  const Eigen::Vector2d uv = camera.project(p);
  FeaturePoint f = feature_point(uv.x(), uv.y(), p.z(), camera);
  f.cos_a = frame.cos_a, f.sin_a = frame.sin_a;
  return f;
}

// Eq. 7.2 over the union of the observed and the rendered silhouettes' boxes: the hypothesis is
// rasterized (render/energy/render_compare.h), and every observed pixel outside its box costs tau
// (golden_energy.h's fast path), wherever the hypothesis lies.
double golden_energy_of(render::HandRenderer& renderer, const render::ObservedDepth& observed, const render::HandPose& pose,
                        const render::HandShape& shape, const render::CameraIntrinsics& camera) {
  return render::hypothesis_energy(renderer, observed, camera, pose, shape).energy;
}

// Eq. 7.2 ranks the N hypotheses on every 4th pixel's ray in u and v (render/energy/depth_pyramid.h:
// the same rays, no blending, so the right pose still matches pixel for pixel). On the benchmark of docs/reproduction/hso.md this ranks as
// well as the full image (300 test frames, M = 30: N = 20 23.5 against 24.0 mm, N = 100 20.1 against
// 19.8 mm) at a sixteenth of the rays.
constexpr int kGoldenStep = 4;

// How many of a finger node's samples, the best by the silver energy, the finger-level golden
// energy ranks (HsoOptions::finger_golden). On the first 300 test frames of docs/reproduction/hso.md
// (M = 30, N = 5) 10 rank as well as all 30 (26.8 mm both), 4 lose most of the gain (27.7 mm).
constexpr size_t kFingerGoldenCandidates = 10;

// The wrist layers of kinematic_nodes.h (wrist position, then the palm's rotation at it, node 1),
// which HsoOptions::wrist_draws shares among hypotheses.
constexpr int kWristLayers = 2, kPalmNode = 1;

}  // namespace

void HsoOptions::validate() const {
  require_in("--samples (HSO samples per node, M)", samples, 1, kMaxSamples);
  require_in("--hypotheses (HSO full hypotheses, N)", hypotheses, 1, kMaxHypotheses);
  require_in("--bone-points (HSO silver points per bone)", bone_points, 0, kMaxBonePoints);
  require_in("--wrist-draws (HSO wrist draws shared by the hypotheses, at most --hypotheses)", wrist_draws, 0, hypotheses);
  if (!(finger_golden >= 0 && finger_golden <= kMaxFingerGolden))
    throw Error("--finger-golden (HSO finger-level golden weight) " + number_text(finger_golden) + ", expected 0.." +
                number_text(kMaxFingerGolden));
  if (!(blend >= 0 && blend <= kMaxBlend))
    throw Error("--blend (HSO hypotheses' weight scale, a fraction of the best golden energy) " + number_text(blend) +
                ", expected 0.." + number_text(kMaxBlend));
  silver.validate();
}

void HsfOptions::validate() const {
  forest.validate();
  wrist_forest.validate();
  leaf.validate();
  search.validate();
  require_in("hsf jitters per image", jitters, 1, 100);
  if (!(jitter_px >= 0 && jitter_px <= 100)) throw Error("hsf jitter " + std::to_string(jitter_px) + " px, expected 0..100");
}

// The coarse fitting mesh: eq. 7.2 is ranked on every kGoldenStep-th pixel (~7 mm at 0.4 m), the
// scale that mesh is made for, and its renders cost 14-19 % less of an estimate than the fitting
// mesh's at the same accuracy (docs/reproduction/hso.md, "The golden renders on the coarse mesh").
render::HandModel hso_golden_model(render::Side side) {
  render::HandModel fitting = render::load_fitting_model("", side, false);
  std::optional<render::HandModel> coarse = render::load_coarse_fitting_model(fitting);
  return coarse ? std::move(*coarse) : std::move(fitting);
}

// Hand renderers for the golden energy, one per concurrent estimate (HandRenderer is not
// thread-safe); created on demand, returned after each frame. They rasterize each hypothesis on
// its own (render/raster/depth_rasterizer.h), so estimates do not depend on which renderer served
// a frame.
class HierarchicalSamplingForest::Renderers {
 public:
  explicit Renderers(const render::HandShape& shape)
      : model_(hso_golden_model(shape.side)), skeleton_(model_.skeleton_for(shape)) {}
  const render::RestSkeleton& skeleton() const { return skeleton_; }

  std::unique_ptr<render::HandRenderer> acquire() {
    std::lock_guard lock(mutex_);
    if (free_.empty()) return std::make_unique<render::HandRenderer>(model_);
    auto r = std::move(free_.back());
    free_.pop_back();
    return r;
  }
  void release(std::unique_ptr<render::HandRenderer> r) {
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(r));
  }

 private:
  render::HandModel model_;
  render::RestSkeleton skeleton_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<render::HandRenderer>> free_;
};

// One frame's Algorithm 9: DescendKinematicForest from the root, once per hypothesis.
class HierarchicalSamplingForest::Search {
 public:
  Search(const HierarchicalSamplingForest& model, const cv::Mat1f& depth, const HandCentroid& centroid,
         const render::HandPose* previous)
      : model_(model), previous_(previous), image_(depth), silver_(depth, model.camera_, model.search_.silver), centroid_(centroid.xyz_m),
        coarse_camera_(render::downscale_camera(model.camera_, kGoldenStep)),
        coarse_depth_(render::downscale_depth(depth, kGoldenStep)), finger_golden_(coarse_depth_, coarse_camera_) {}

  // Hypothesis n; with HsoOptions::wrist_draws = K, hypotheses K, K + 1, ... take the wrist layers
  // of hypothesis n mod K and draw only their fingers (hypotheses are built in order 0, 1, ...).
  render::HandPose hypothesis(int n) {
    generator::Rng rng(generator::stream_seed(model_.search_.seed, static_cast<uint64_t>(n), 1));
    first_draw_ = static_cast<size_t>(n) * static_cast<size_t>(model_.search_.samples);
    const size_t draws = model_.search_.wrist_draws == 0 ? static_cast<size_t>(model_.search_.hypotheses)
                                                          : static_cast<size_t>(model_.search_.wrist_draws);
    render::HandPose pose;
    if (static_cast<size_t>(n) < draws) {
      pose.translation = centroid_;
      descend(0, centroid_, NodeFrame{}, pose, rng, kWristLayers);
      wrists_.push_back(pose);
    } else {
      pose = wrists_[static_cast<size_t>(n) % draws];
    }
    descend_children(kPalmNode, pose, rng);
    return pose;
  }

  const render::SilverEnergy& silver() const { return silver_; }
  // The observation on the coarse grid the golden energy ranks hypotheses on.
  const render::CameraIntrinsics& coarse_camera() const { return coarse_camera_; }
  const cv::Mat1f& coarse_depth() const { return coarse_depth_; }

 private:
  // The leaf each of the node's trees reaches from x.
  void reach_leaves(int node, const Eigen::Vector3d& x, const NodeFrame& frame) {
    const FeaturePoint p = evaluation_point(x, frame, model_.camera_);
    const std::vector<Tree>& trees = model_.forests_[node].trees;
    reached_.resize(trees.size());
    for (size_t t = 0; t < trees.size(); ++t) {
      const std::vector<GaussianComponent>& leaf = model_.leaves_[node][t][trees[t].leaf(image_, p).payload];
      Leaf& l = reached_[t];
      l.components.clear(), l.total = 0;
      for (const GaussianComponent& c : leaf) l.components.push_back(&c), l.total += c.weight;
    }
  }

  // Draw m of a hypothesis comes from tree (first draw + m) mod T: the draws cycle through the
  // trees, so M a multiple of T samples every tree alike (thesis §7.7.1), and N hypotheses of
  // M = 1 take turns.
  Eigen::VectorXd draw(int m, generator::Rng& rng) const {
    const Leaf& l = reached_[(first_draw_ + static_cast<size_t>(m)) % reached_.size()];
    return sample_mixture(l.components, l.total, rng);
  }

  // The positions y_l of a candidate's outputs (eq. 7.4's input). A finger node moves one finger,
  // whose four joints cost a fifth of the full forward kinematics; the wrist nodes move them all.
  void candidate_outputs(const KinematicNode& k, const render::HandPose& candidate, std::vector<Eigen::Vector3d>& out) const {
    const render::RestSkeleton& skeleton = model_.renderers_->skeleton();
    const int finger = render::joint_finger(k.outputs.front());
    if (k.layer >= 3) {
      const std::array<Eigen::Vector3d, 4> joints = render::finger_joints(skeleton, candidate, finger);
      for (size_t i = 0; i < k.outputs.size(); ++i) out[i] = joints[render::joint_index_in_finger(k.outputs[i])];
      return;
    }
    const render::PosedSkeleton posed = render::forward_kinematics(skeleton, candidate);
    for (size_t i = 0; i < k.outputs.size(); ++i) out[i] = posed.joints[k.outputs[i]];
  }

  // Eq. 7.5-7.6 inside the bones the candidate places (bone_points.h), with the joints' t1.
  double bone_energy(const KinematicNode& k, const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& children) {
    if (model_.search_.bone_points == 0) return 0.0;
    bone_points(k, x, children, model_.search_.bone_points, bone_points_);
    return silver_.energy(bone_points_, silver_.options().front_joint_m);
  }

  // The finger-level golden energy of the bones a finger node's candidate places (the bones of
  // bone_points.h), each of its two joints' mean flesh radius.
  double finger_energy(const KinematicNode& k, const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& children) {
    if (model_.search_.finger_golden == 0 || k.layer < 3) return 0.0;
    const std::array<double, render::kJointCount>& radius = model_.renderers_->skeleton().radius;
    std::array<CapsuleBone, 2> bones;
    for (size_t i = 0; i < children.size(); ++i) {
      const bool chained = i > 0;  // layer 4's second bone starts at its first output
      const int from = chained ? k.outputs[i - 1] : k.input_joint;
      bones[i] = {chained ? children[i - 1] : x, children[i], 0.5 * (radius[from] + radius[k.outputs[i]])};
    }
    return model_.search_.finger_golden * finger_golden_.energy(std::span(bones.data(), children.size()));
  }

  // Draws the node's M samples of q_l into candidates_, each with its silver energy (eq. 7.4, plus
  // the bone points'); following a sequence, the previous frame's q_l is one more candidate
  // (§7.6.1's temporal term: "evaluating the best partial pose from the previous frame under E_Ag").
  void score_samples(int node, const KinematicNode& k, const Eigen::Vector3d& x, const render::HandPose& pose,
                     generator::Rng& rng) {
    const int samples = model_.search_.samples;
    candidates_.resize(static_cast<size_t>(samples + (previous_ ? 1 : 0)));
    std::vector<Eigen::Vector3d> children(k.outputs.size());
    for (int m = 0; m < static_cast<int>(candidates_.size()); ++m) {
      Candidate& c = candidates_[static_cast<size_t>(m)];
      c.pose = pose;
      set_partial_pose(node, m < samples ? draw(m, rng) : partial_pose(node, *previous_, centroid_), x, c.pose);
      c.pose = render::clamp_to_limits(c.pose);
      candidate_outputs(k, c.pose, children);
      c.energy = silver_.energy(children, silver_.options().front_m(k.outputs.front())) + bone_energy(k, x, children);
      std::copy(children.begin(), children.end(), c.children.begin());
    }
  }

  // The sample with the lowest silver energy (the first of equals); with the finger-level golden
  // energy, the lowest silver + weighted golden energy among the kFingerGoldenCandidates best by
  // silver: the silver energy filters, the dearer term ranks what it kept.
  const render::HandPose& choose(const KinematicNode& k, const Eigen::Vector3d& x) {
    auto by_energy = [](const Candidate& a, const Candidate& b) { return a.energy < b.energy; };
    if (model_.search_.finger_golden == 0 || k.layer < 3)
      return std::min_element(candidates_.begin(), candidates_.end(), by_energy)->pose;
    const size_t kept = std::min(candidates_.size(), kFingerGoldenCandidates);
    std::stable_sort(candidates_.begin(), candidates_.end(), by_energy);
    std::vector<Eigen::Vector3d> children(k.outputs.size());
    for (size_t i = 0; i < kept; ++i) {
      std::copy_n(candidates_[i].children.begin(), children.size(), children.begin());
      candidates_[i].energy += finger_energy(k, x, children);
    }
    return std::min_element(candidates_.begin(), candidates_.begin() + static_cast<long>(kept), by_energy)->pose;
  }

  // Algorithm 9's DescendKinematicForest from `node`, through layer `last_layer`.
  void descend(int node, const Eigen::Vector3d& x, const NodeFrame& frame, render::HandPose& pose, generator::Rng& rng,
               int last_layer = 4) {
    const KinematicNode& k = hsf_nodes()[node];
    reach_leaves(node, x, frame);
    score_samples(node, k, x, pose, rng);
    pose = choose(k, x);
    if (k.layer < last_layer) descend_children(node, pose, rng, last_layer);
  }

  void descend_children(int node, render::HandPose& pose, generator::Rng& rng, int last_layer = 4) {
    const KinematicNode& k = hsf_nodes()[node];
    if (k.children.empty()) return;
    const render::PosedSkeleton posed = render::forward_kinematics(model_.renderers_->skeleton(), pose);
    for (int child : k.children)
      descend(child, posed.joints[hsf_nodes()[child].input_joint], node_frame(child, posed, model_.camera_), pose, rng,
              last_layer);
  }

  struct Candidate {
    render::HandPose pose;
    double energy = 0;
    std::array<Eigen::Vector3d, 5> children;  // y_l, k.outputs.size() of them (at most the five roots)
  };

  struct Leaf {
    std::vector<const GaussianComponent*> components;
    double total = 0;
  };

  const HierarchicalSamplingForest& model_;
  const render::HandPose* previous_;  // the pose chosen for the previous frame of a sequence, or null
  DepthMatView image_;
  render::SilverEnergy silver_;
  Eigen::Vector3d centroid_;
  std::vector<Leaf> reached_;  // per tree, the leaf of the node being sampled
  std::vector<Eigen::Vector3d> bone_points_;  // scratch of bone_energy
  std::vector<Candidate> candidates_;         // the node being sampled's M samples
  render::CameraIntrinsics coarse_camera_;
  cv::Mat1f coarse_depth_;
  FingerGoldenEnergy finger_golden_;
  size_t first_draw_ = 0;
  std::vector<render::HandPose> wrists_;  // hypothesis n's pose after the wrist layers, n < K
};

HierarchicalSamplingForest::HierarchicalSamplingForest(std::array<Forest, kHsfNodeCount> forests, render::HandShape shape,
                                                       render::CameraIntrinsics camera, HsoOptions search,
                                                       std::string training_json)
    : forests_(std::move(forests)), shape_(shape), camera_(camera), search_(search),
      training_json_(std::move(training_json)) {
  shape_.validate();
  camera_.validate();
  search_.validate();
  decode_leaves();
  renderers_ = std::make_unique<Renderers>(shape_);
}

HierarchicalSamplingForest::~HierarchicalSamplingForest() = default;

void HierarchicalSamplingForest::decode_leaves() {
  for (int node = 0; node < kHsfNodeCount; ++node) {
    const int dims = hsf_nodes()[node].dims;
    leaves_[node].clear();
    if (forests_[node].trees.empty()) throw Error("hsf node " + std::to_string(node) + " has no trees");
    for (const Tree& tree : forests_[node].trees) {
      std::vector<std::vector<GaussianComponent>>& out = leaves_[node].emplace_back(tree.payload_count());
      for (uint32_t p = 0; p < tree.payload_count(); ++p) {
        const std::string where = "hsf node " + std::to_string(node) + " leaf " + std::to_string(p);
        try {
          out[p] = decode_gaussian_mixture(tree.payload(p));
        } catch (const Error& e) {
          throw Error(where + ": " + e.what());
        }
        if (out[p].empty()) throw Error(where + ": no mixture components, expected >= 1");
        double total = 0;
        for (const GaussianComponent& c : out[p]) {
          if (c.mean.size() != dims)
            throw Error(where + ": components of dimension " + std::to_string(c.mean.size()) + ", expected " + std::to_string(dims));
          if (!(c.weight >= 0) || !c.mean.allFinite() || !c.chol.allFinite())
            throw Error(where + ": a component with a weight, mean or covariance that is not finite");
          total += c.weight;
        }
        if (!(total > 0)) throw Error(where + ": mixture weights sum to " + std::to_string(total) + ", expected > 0");
      }
    }
  }
}

void HierarchicalSamplingForest::set_search(const HsoOptions& search) {
  search.validate();
  search_ = search;
}

void HierarchicalSamplingForest::require_camera(const render::CameraIntrinsics& camera) const {
  if (!(camera == camera_))
    throw Error("hsf model trained for the camera " + camera_text(camera_) + ", not for this frame's " + camera_text(camera) +
                "; train one on frames of this camera");
}

HsoBest HierarchicalSamplingForest::search_best(const cv::Mat1f& depth_m, const HandCentroid& centroid, int hypotheses,
                                                bool score_single, const render::HandPose* previous) const {
  Search search(*this, depth_m, centroid, previous);
  render::HandPose best = search.hypothesis(0);
  double best_energy = 0;
  std::vector<ScoredHypothesis> scored;  // every hypothesis, for HsoOptions::blend
  if (hypotheses > 1 || score_single) {  // eq. 7.2 ranks the hypotheses; one needs no ranking
    const render::CameraIntrinsics& coarse = search.coarse_camera();
    const render::ObservedDepth observed(search.coarse_depth());
    std::unique_ptr<render::HandRenderer> renderer = renderers_->acquire();
    best_energy = golden_energy_of(*renderer, observed, best, shape_, coarse);
    if (search_.blend > 0) scored.push_back({best_energy, best});
    for (int n = 1; n < hypotheses; ++n) {
      const render::HandPose pose = search.hypothesis(n);
      const double e = golden_energy_of(*renderer, observed, pose, shape_, coarse);
      if (search_.blend > 0) scored.push_back({e, pose});
      if (e < best_energy) best_energy = e, best = pose;
    }
    renderers_->release(std::move(renderer));
  }
  const std::array<Eigen::Vector3d, render::kJointCount> joints =
      scored.size() > 1 ? blended_joints(scored, search_.blend, renderers_->skeleton())
                        : render::forward_kinematics(renderers_->skeleton(), best).joints;
  HsoBest out;
  out.golden_energy = best_energy;
  out.joints.found = true;
  out.joints.pose = best;
  for (int j = 0; j < render::kJointCount; ++j) {
    out.joints.xyz_m[j] = joints[j];
    // How well the joint sits in the silhouette and the depth safe zone (eq. 7.5, 7.6), 1 = fully.
    out.joints.confidence[j] = 1.0 - 0.5 * (search.silver().silhouette_term(joints[j]) +
                                            search.silver().depth_term(joints[j], search_.silver.front_m(j)));
  }
  return out;
}

JointEstimate HierarchicalSamplingForest::estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const {
  require_camera(camera);
  const auto centroid = hand_centroid(depth_m, camera);
  if (!centroid) return {};
  return search_best(depth_m, *centroid, search_.hypotheses, false).joints;
}

JointEstimate HierarchicalSamplingForest::estimate_following(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                                             const render::HandPose& previous) const {
  require_camera(camera);
  const auto centroid = hand_centroid(depth_m, camera);
  if (!centroid) return {};
  return search_best(depth_m, *centroid, search_.hypotheses, false, &previous).joints;
}

void HierarchicalSamplingForest::save(const std::string& path) const { write_model_file(path, kind(), encode()); }

void apply_hso_overrides(Estimator& estimator, const HsoOverrides& v, const std::string& model_path) {
  if (v.samples == 0 && v.hypotheses == 0 && v.bone_points == kKeepHsoOption && v.finger_golden == kKeepHsoOption &&
      v.wrist_draws == 0 && v.blend == kKeepHsoOption)
    return;
  auto* hsf = dynamic_cast<HsoEstimator*>(&estimator);
  if (!hsf)
    throw Error("--samples, --hypotheses, --bone-points, --finger-golden, --wrist-draws and --blend apply to hsf and "
                "hsf-rotation models; " + model_path + " is a " + estimator.kind() + " model");
  HsoOptions o = hsf->search();
  if (v.samples != 0) o.samples = v.samples;
  if (v.hypotheses != 0) o.hypotheses = v.hypotheses;
  if (v.bone_points != kKeepHsoOption) o.bone_points = v.bone_points;  // any other value is validated
  if (v.finger_golden != kKeepHsoOption) o.finger_golden = v.finger_golden;  // NaN too
  if (v.blend != kKeepHsoOption) o.blend = v.blend;
  o.wrist_draws = v.wrist_draws;
  hsf->set_search(o);
}

}  // namespace handforge::estimator
