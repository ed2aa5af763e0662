#pragma once
// The two steps of train_hsf (hsf_training.cpp), apart, so that one read of a corpus can grow
// several sets of hierarchical sampling forests, each from a subset of its frames (one per
// rotation cluster, estimator/rotation/, thesis §7.7.2): read_hsf_corpus decodes every frame's
// segmented hand once; grow_hsf grows the 12 nodes' forests from the frames it is given.
#include <memory>
#include <string>
#include <vector>

#include "estimator/forest/depth_image.h"
#include "estimator/hand_centroid.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"

namespace handforge::estimator {

// What HSF learns from one frame.
struct HsfFrame {
  HandCentroid centroid;
  std::array<Eigen::Vector3d, render::kJointCount> joints;
  render::HandPose pose;
  render::PosedSkeleton posed;  // the true pose on the frame's own shape: the nodes' parent frames
};

// The frames with hand pixels, in frame order, each with its hand's depth crop.
struct HsfCorpus {
  std::string dir;
  render::CameraIntrinsics camera;
  DepthSource depth = DepthSource::kClean;
  std::vector<HsfFrame> hands;
  std::vector<DepthCrop> crops;  // crops[i]: hands[i]'s segmented hand
  render::HandShape shape;       // the mean of all frames' shapes: what every model renders with
  size_t skipped = 0;            // frames without hand pixels
  double read_seconds = 0;
};

// Checks the records (exact pose and shape, one side, no optional thumb DoF; throws Error naming
// the frame) and decodes the hands on options.forest.threads workers.
HsfCorpus read_hsf_corpus(const TrainingFrames& frames, const HsfOptions& options);

// The 12 forests grown from `hands` (whose crops `crops` are, moved in), posing and rendering with
// `shape`; the summary's frames are hands.size().
std::unique_ptr<HierarchicalSamplingForest> grow_hsf(const std::vector<HsfFrame>& hands, std::vector<DepthCrop> crops,
                                                     const HsfCorpus& corpus, const HsfOptions& options,
                                                     HsfSummary* summary = nullptr);

}  // namespace handforge::estimator
