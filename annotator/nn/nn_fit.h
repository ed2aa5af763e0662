#pragma once
// The nearest-neighbour fit of thesis §4.1.1, steps 3-5, on one frame's clicks:
//   3. match the visible joints' 3D positions in the pose database (generator/posedb/pose_database.h:
//      exact k nearest over exactly that joint subset, each aligned by its best similarity transform;
//      the scale fixed to the subject's when a starting frame measured it, step 2, else free);
//   4. "if multiple choices are returned, use 2D locations of occluded joints to choose one": the
//      matches within tie_margin_m (RMS over the visible joints) of the best are ties; they are
//      ranked by the mean pixel distance between the occluded clicks and the projections of the
//      match's aligned joints, the remaining matches follow by RMS;
//   5. the occluded (and unclicked) joints are taken from the chosen match, aligned; the visible
//      ones stay the clicks.
// The candidates, placed in the camera frame, seed the PSO refinement (annotator/fit/pose_fitter.h).
//
// Robustness (not in the thesis): a visible click whose depth came from the wrong surface (a click
// beside a finger onto the forearm, a sensor hole filled by a neighbour) is a 3D outlier that a
// least-squares match follows. After each query the visible click farthest from the best match, when
// farther than outlier_m, is demoted to an occluded (2D) click and the query repeated, at most
// max_outliers times and while at least min_visible visible clicks remain.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "annotator/click/click_observation.h"
#include "generator/posedb/pose_database.h"
#include "render/camera/camera.h"
#include "render/hand/joint_positions.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::annotator {

struct NnFitOptions {
  int k = 32;                   // database matches retrieved, 1..1024
  double tie_margin_m = 0.003;  // RMS within this of the best match is a tie (step 4), m
  // The subject's hand size relative to the database's (observed / database), from a starting
  // frame; unset = the scale is fitted per frame.
  std::optional<double> fixed_scale;
  render::Side side = render::Side::kRight;
  double outlier_m = 0.03;      // a visible click this far from the best match is an outlier, m
  int max_outliers = 3;         // at most this many demoted per frame, 0 = off
  int min_visible = 5;          // keep at least this many visible clicks
  void validate() const;  // throws Error naming the field ("nn.<field> = ...")
};

struct NnCandidate {
  generator::PoseMatch match;
  double occluded_px = 0.0;  // mean |project(aligned joint) - click| over occluded clicks (0: none)
  bool tie = false;          // within tie_margin_m of the best RMS
  std::array<Eigen::Vector3d, render::kJointCount> joints = render::zero_joints();  // aligned database joints, m, camera frame
  render::HandPose pose;     // database articulation placed by the match (camera frame)
  render::HandShape shape;   // database shape scaled by the match, with options.side
};

struct NnFitResult {
  std::vector<NnCandidate> candidates;  // best first (step 4 order)
  // Step 5: visible joints = the clicks' 3D points, all others from candidates.front(), m.
  std::array<Eigen::Vector3d, render::kJointCount> joints = render::zero_joints();
  // The clicks as matched: `clicks` with the demoted outliers turned into occluded clicks.
  ClickObservations clicks;
  std::vector<int> demoted;  // joints whose visible click was an outlier, in demotion order
};

// Needs >= 3 visible clicks, not all on one line (else throws Error naming `where`, the frame's
// clicks line). camera: the frame's intrinsics, for the occluded clicks' projections.
NnFitResult nn_fit(const generator::PoseDatabase& db, const ClickObservations& clicks,
                   const render::CameraIntrinsics& camera, const NnFitOptions& options, const std::string& where);

}  // namespace handforge::annotator
