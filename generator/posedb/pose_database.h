#pragma once
// The pose database of thesis §4.1.1 (step 1: "65K different poses ... viewpoint-invariant (only
// 20 DoF)") and §5.4.3 (joint coordinates from the articulated model, no rendering): per pose the
// 21 canonical joints in the canonical wrist frame (canonical_frame.h), the articulation angles and
// the hand shape it was posed with.
//
// Query: the k poses nearest to observed 3D joints over ANY subset of the 21 joints, each aligned
// to the observation by its best similarity transform (similarity_alignment.h); the distance is the
// residual after alignment. The search is exact (the same answer as aligning every pose, ties
// broken by the lower index) and fast:
//   1. per block of 16 poses (joint-major float lanes), the cross-covariance H and Gy over the
//      masked joints, then a few Newton steps on Horn's quartic from above: each step is an upper
//      bound of lambda, hence a LOWER bound of the pose's residual (minus a float-rounding margin);
//   2. only poses whose bound beats the current k-th best residual are aligned exactly (double).
// Blocks are scanned in parallel (TBB); the answer does not depend on the thread count.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "generator/posedb/canonical_frame.h"
#include "generator/posedb/similarity_alignment.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::generator {

// What the stored joints were computed from, so that a database built for another skeleton is
// refused instead of silently matching wrong bone lengths.
struct SkeletonIdentity {
  std::string joint_set = "canonical21";  // the only joint set stored (render/hand/skeleton.h)
  std::string kind = "parametric";        // "parametric" (make_rest_skeleton of any shape) | "rig"
  uint64_t fingerprint = 0;               // FNV-1a 64 of the rest skeleton's offsets and rotations
                                          // (the reference shape's for parametric), rounded to 1 um

  bool operator==(const SkeletonIdentity&) const = default;
  std::string describe() const;  // "parametric/canonical21 #0123456789abcdef"
};

// The parametric skeleton family (render::make_rest_skeleton).
SkeletonIdentity parametric_skeleton_identity();
// The skeleton a model poses with: parametric_skeleton_identity() for parametric models, else its
// own rest skeleton ("rig").
SkeletonIdentity skeleton_identity(const render::HandModel& model);

// Joint subsets: bit j set = canonical joint j is observed.
using JointMask = uint32_t;
inline constexpr JointMask kAllJoints = (1u << render::kJointCount) - 1;
int mask_count(JointMask mask);

struct PoseQueryOptions {
  int k = 1;                                // neighbours returned, 1..1024
  ScaleMode scale = ScaleMode::kFree;       // fit the scale, or use fixed_scale
  double fixed_scale = 1.0;                 // observed size / database size, (0.2, 5)
  render::Side side = render::Side::kRight; // side of the observed hand (a left hand is mirrored)

  // Throws Error naming the field.
  void validate() const;
};

struct PoseMatch {
  int index = -1;            // pose index in the database
  double residual_m2 = 0.0;  // sum over the masked joints of |observed - T(database)|^2, m^2
  double rms_m = 0.0;        // sqrt(residual / masked joints), m
  // observed ~= transform.apply(database joint in the canonical frame). For a left hand the
  // rotation includes the mirror (det -1).
  SimilarityTransform transform;
};

struct PoseQueryStats {
  int64_t scanned = 0;   // poses bounded (all of them)
  int64_t verified = 0;  // poses aligned exactly (double) because their bound did not prune them
};

// One stored pose, in the form the builder produces and the file holds.
struct PoseEntry {
  render::HandPose articulation;  // angles only: identity rotation, zero translation
  render::HandShape shape;        // right hand
  JointArray joints;              // canonical frame, m
  // Model frame -> canonical frame of this pose (canonical_transform of its model-frame joints).
  Eigen::Isometry3d model_to_canonical = Eigen::Isometry3d::Identity();
};

class PoseDatabase {
 public:
  PoseDatabase() = default;
  // Takes the entries in order (all right hands); a shape shared by every entry is stored once.
  PoseDatabase(SkeletonIdentity identity, const std::vector<PoseEntry>& entries);

  int size() const { return count_; }
  const SkeletonIdentity& identity() const { return identity_; }
  bool shared_shape() const { return shapes_.size() == kShapeValues; }  // one row of kShapeValues

  render::HandPose articulation(int index) const;  // identity global transform
  render::HandShape shape(int index) const;        // right hand
  JointArray joints(int index) const;              // canonical frame, m (stored as float)
  Eigen::Isometry3d model_to_canonical(int index) const;

  // The k nearest poses to `observed` (21 entries, camera frame, m; only the masked ones are read)
  // over the joints in `mask` (>= 3 joints, not all on one line), best first. Throws Error on an
  // empty database, a mask with fewer than 3 joints, non-finite masked joints, bad options.
  std::vector<PoseMatch> nearest(const JointArray& observed, JointMask mask,
                                 const PoseQueryOptions& options = {},
                                 PoseQueryStats* stats = nullptr) const;

  // A full pose placing database pose match.index where the match put it: articulation from the
  // database, global rotation and translation from match.transform, for a model of `side`
  // (forward kinematics of the returned pose with the database shape scaled by match.transform.scale
  // reproduces the aligned joints). Use with scaled_shape() for the shape.
  render::HandPose placed_pose(const PoseMatch& match, render::Side side = render::Side::kRight) const;
  // The database shape of match.index scaled by match.transform.scale (lengths and widths; clamped
  // to the shape ranges), with `side`.
  render::HandShape scaled_shape(const PoseMatch& match, render::Side side = render::Side::kRight) const;

  // Throws Error "<where>: pose database built for <identity>, but <what> poses with <other>: ..."
  // unless identity() == expected.
  void require_skeleton(const SkeletonIdentity& expected, const std::string& where,
                        const std::string& what) const;

  // Raw storage for the file writer / reader (pose_database_file.h).
  struct Storage {
    SkeletonIdentity identity;
    int count = 0;
    std::vector<double> angles;    // count x kAngleCount, rad
    std::vector<double> shapes;    // 1 or count x kShapeValues (see shape_values())
    std::vector<double> frames;    // count x 7: model_to_canonical as quaternion w x y z, translation m
    std::vector<float> joints;     // count x 21 x 3, canonical frame, m
  };
  static constexpr int kShapeValues = 9;  // length, width, 5 finger deltas, palm width, palm height
  Storage storage() const;
  static PoseDatabase from_storage(Storage storage);  // validates sizes, throws Error

 private:
  void build_blocks(const std::vector<float>& joints);

  SkeletonIdentity identity_;
  int count_ = 0;
  std::vector<double> angles_;
  std::vector<double> shapes_;
  std::vector<double> frames_;
  // Blocks of kLanes poses, joint-major: blocks_[((b * 21 + j) * 3 + c) * kLanes + lane]; padding
  // lanes of the last block repeat its first pose and are skipped.
  static constexpr int kLanes = 16;
  std::vector<float> blocks_;
};

}  // namespace handforge::generator
