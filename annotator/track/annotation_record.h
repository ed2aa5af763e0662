#pragma once
// One line of an annotations file (`handforge annotate fit --out ANNOTATIONS.jsonl`, docs/annotator.md):
// the fitted hand of one dataset frame. JSON form (compact, keys in this order):
//   {"frame": "00000042", "index": 42,
//    "source": "clicks" | "tracked" | "joints",   how the frame was fitted: its own clicks, only the
//                                                  previous frame's fit (tracking), or IK from joints
//    "track": "forward" | "backward" | "blend" | null,  tracked frames: the track the fit comes from;
//                                                  "blend": both tracks reached the frame and the pose
//                                                  is their blend (annotate_dataset.h)
//    "tracks_disagree_mm": d | null,               where two tracks reached the frame: the mean joint
//                                                  distance between their fits (annotate_dataset.h)
//    "xyz_m": [[x, y, z] x 21],  "uvd": [[u, v, d] x 21],   canonical joints: m camera frame; px, px, mm
//    "pose": {...}, "shape": {...},                render/hand/pose_io.h forms
//    "energy": {"total": E, "depth": mm/px, "click3d": mm, "click2d": px, "limits": deg,
//               "collision": mm, "temporal": mm},  the fit's terms (annotator/fit/pose_fitter.h)
//    "clicks": {"visible": n, "occluded": n, "residual3d_mm": r, "residual2d_px": r},  null residuals
//                                                  when there were no such clicks
//    "nn": {"index": i, "rms_mm": r, "candidates": n} | null,   the pose database match, when one was made
//    "flags": ["high-energy", "high-click-residual", ...],     review flags (empty: looks fine)
//    "warnings": ["clicks.jsonl:4: ring_tip visible at ... treated as occluded", ...],
//    "labels": "ANNOTATIONS.labels/00000042.png" | null,      part labels transferred to the real
//                                                  foreground, path relative to the annotations file's folder
//   }
// No timings: the file's bytes depend on the inputs and the seed only.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "annotator/fit/pose_fitter.h"
#include "render/hand/joint_positions.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"
#include "render/hand/skeleton.h"

namespace handforge::annotator {

// Flags (strings in the file).
inline constexpr const char* kFlagHighEnergy = "high-energy";              // E above the threshold
inline constexpr const char* kFlagHighClickResidual = "high-click-residual";  // fit far from the clicks
inline constexpr const char* kFlagMissingDepth = "visible-click-without-depth";  // a click was demoted
inline constexpr const char* kFlagOutlierClick = "outlier-click";  // a 3D click was off the NN match
inline constexpr const char* kFlagSmallHand = "small-segmentation";        // few hand pixels found
inline constexpr const char* kFlagTracksDisagree = "tracks-disagree";  // forward and backward fits differ

struct NnSummary {
  int index = -1;        // pose database index of the chosen match
  double rms_mm = 0.0;   // its residual over the visible clicks, mm
  int candidates = 0;    // matches considered
};

struct AnnotationRecord {
  std::string frame;     // dataset frame id
  uint64_t index = 0;    // global frame index
  std::string source = "clicks";  // clicks | tracked | joints
  std::string track;              // tracked frames: "forward" | "backward" | "blend"; else ""
  std::optional<double> tracks_disagree_mm;
  std::array<Eigen::Vector3d, render::kJointCount> xyz_m = render::zero_joints();
  std::array<Eigen::Vector3d, render::kJointCount> uvd = render::zero_joints();
  render::HandPose pose;
  render::HandShape shape;
  EnergyTerms energy;
  int visible_clicks = 0, occluded_clicks = 0;
  std::optional<double> residual3d_mm, residual2d_px;
  std::optional<NnSummary> nn;
  std::vector<std::string> flags;
  std::vector<std::string> warnings;
  std::optional<std::string> labels;  // relative to the annotations file's folder

  // A review flag is set: high-energy, high-click-residual, small-segmentation or tracks-disagree. The other flags
  // (visible-click-without-depth, outlier-click) note what was done with a click; their warnings say which.
  bool flagged() const;
};

nlohmann::json record_to_json(const AnnotationRecord& r);
// `where` ("annotations.jsonl:3") prefixes every error.
AnnotationRecord record_from_json(const nlohmann::json& j, const std::string& where);

// All records of an annotations file, in file order; throws Error naming file:line.
std::vector<AnnotationRecord> read_annotations(const std::string& path);

}  // namespace handforge::annotator
