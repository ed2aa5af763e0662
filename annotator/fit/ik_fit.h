#pragma once
// Inverse kinematics: pose angles (and optionally the hand shape) from 3D joints -- how the thesis
// converts ICVL / NYU labels into angles (§7.7, after the IK step of Tompson et al. 2014: "we use
// PSO to fit their ground-truth joint locations and recover angles"), and how the annotator measures
// a subject's hand on a starting-pose frame with all joints visible (§4.1.1 step 2).
//
// Minimises  sum_j w_j |FK_j(q, shape) - target_j|^2  (+ a prior on the shape deltas) over the
// targets present, in three stages:
//   1. the global rotation and translation from the rigid palm joints (Umeyama, no scale);
//   2. a particle swarm (particle_swarm.h) over the articulation and a small box around the global
//      transform, on the joint residuals (forward kinematics only, no rendering);
//   3. Levenberg-Marquardt with a forward-difference Jacobian, projected onto the joint limits
//      (and shape ranges).
// Deterministic for a seed at any thread count.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "annotator/fit/particle_swarm.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::annotator {

struct IkTarget {
  // Canonical joints, m, camera frame; missing ones are skipped. >= 4 joints including at least
  // three of the palm (wrist, the thumb CMC, the four MCPs).
  std::array<std::optional<Eigen::Vector3d>, render::kJointCount> joints{};
  std::array<double, render::kJointCount> weight = uniform_weights();  // >= 0 per joint

  static std::array<double, render::kJointCount> uniform_weights();
};

struct IkOptions {
  SwarmOptions swarm{.particles = 48, .generations = 60};  // stage 2 (cheap: no rendering)
  int lm_iterations = 60;          // stage 3 iterations, 0..10000
  double lm_tolerance_m = 1e-7;    // stop when the RMS improves by less than this, m
  bool extra_thumb_dof = false;    // fit thumb_mcp_abd too
  bool dip_coupling = false;       // keep DIP = 2/3 PIP for the long fingers
  // Shape: fitted when true (hand length / width and, with fit_finger_lengths, the 5 finger
  // deltas and the palm deltas), starting from `shape`; else `shape` is used as given.
  bool fit_shape = false;
  bool fit_finger_lengths = true;
  // Gaussian prior on the shape deltas (finger lengths, palm width / height) around 0, so a noisy
  // click cannot stretch one finger alone: each delta adds (delta * joint_noise_m / shape_prior_sigma_m)^2
  // times the mean joint weight to the sum of squares, i.e. the MAP estimate for joint positions
  // with noise joint_noise_m.
  double shape_prior_sigma_m = 0.004;
  double joint_noise_m = 0.002;

  void validate() const;  // throws Error naming the field ("ik.<field> = ...")
};

struct IkSummary {
  double rms_m = 0.0;           // sqrt(weighted mean squared joint error), m
  double mean_error_m = 0.0;    // mean joint distance over the targets, m
  double max_error_m = 0.0;     // largest joint distance, m
  int swarm_generations = 0;
  int lm_iterations = 0;
  int joints = 0;               // target joints used
  int64_t evaluations = 0;      // forward-kinematics evaluations
  double seconds = 0.0;
  std::string brief_report() const;  // "IK: mean 0.41 mm, max 1.2 mm (21 joints) in 0.08 s"
};

struct IkResult {
  render::HandPose pose;    // camera frame, within limits
  render::HandShape shape;  // the fitted (or given) shape, side of `shape`
  IkSummary summary;
};

// Fits `target` with a hand of `shape` (its side decides the mirroring; parametric skeleton).
// `initial` (optional): a starting articulation (e.g. the previous frame), else the open hand.
// Throws Error on too few targets, non-finite values, bad options.
IkResult fit_ik(const IkTarget& target, const render::HandShape& shape, const IkOptions& options = {},
                const std::optional<render::HandPose>& initial = std::nullopt);

// The same for a rig's own skeleton (no shape fitting): `skeleton` as in HandModel::skeleton.
IkResult fit_ik(const IkTarget& target, const render::RestSkeleton& skeleton, const IkOptions& options,
                const std::optional<render::HandPose>& initial = std::nullopt);

// Thesis §4.1.1 step 2: the subject's shape from a starting-pose frame with all joints visible
// (the 21 clicked 3D joints, or as many as were clicked). fit_ik with fit_shape = true.
IkResult fit_shape_to_joints(const IkTarget& target, render::Side side, const IkOptions& options = {});

// The subject's shape from several frames of the same hand (beyond the thesis' single starting
// frame): each frame is fitted on its own (fit_shape_to_joints), then one Levenberg-Marquardt
// refines every frame's pose and one shared shape together, from the frames' mean shape, with the
// shape prior counted once; the shape parameters are those fit_ik fits (options.fit_finger_lengths).
// More frames average out the click and depth noise of any one of them. One frame =
// fit_shape_to_joints. Summary over all frames' joints. Throws Error as fit_ik, or on no frames.
struct MultiFrameShape {
  render::HandShape shape;
  std::vector<render::HandPose> poses;  // per target, within limits
  IkSummary summary;
};
MultiFrameShape fit_shape_to_frames(const std::vector<IkTarget>& targets, render::Side side,
                                    const IkOptions& options = {});

}  // namespace handforge::annotator
