#pragma once
// How a pixel-voting (Hough) forest reads its trees at test time, and the options it stores beside
// them so that a loaded model predicts exactly as the trained one did: the patch forest (thesis
// §6.3.2) and STR (§5.5.1). Every strided pixel of the segmented hand passes down every tree; its
// leaves' offset modes j vote x + j for the joints (x the pixel's camera point), and the per-pixel
// part label is the argmax of the tree-summed part histograms (eq. 3.2).
#include <algorithm>
#include <span>

#include <opencv2/core.hpp>

#include "estimator/baselines/joint_votes.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/forest/depth_image.h"
#include "estimator/forest/forest.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

struct PixelVoting {
  JointOffsets mean_offsets{};  // joint - hand centroid: the estimate of a joint no vote reaches
  OffsetModesOptions leaf;      // the leaves' offset modes (max_modes: how many a leaf holds per joint)
  VoteAggregation votes;        // per joint, the densest mean-shift mode of the votes
  int test_stride = 2;          // every stride-th pixel in u and v votes

  void write(BinaryWriter& w) const;
  static PixelVoting read(BinaryReader& r);  // checks every value
  JointOffsets fallback(const Eigen::Vector3d& centroid_m) const;

  // Calls visit(x, payload) for every strided hand pixel (depth > 0) and every tree, with the pixel's
  // camera point x (m) and the payload of the leaf it reaches (features eq. 3.12).
  template <class Visit>
  void for_each_leaf(const Forest& forest, const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                     Visit&& visit) const;
  // Calls add(joint, x + j, weight) for the offset modes j of a leaf whose modes start at `offset`
  // of its payload.
  template <class Add>
  void for_each_vote(std::span<const float> payload, size_t offset, const Eigen::Vector3f& x, Add&& add) const;
};

// Per-pixel hand-part labels 1..16 (argmax of the tree-summed part histograms, which start at
// `part_offset` of the leaves' payloads) at every pixel with depth > 0, no stride; 0 elsewhere.
cv::Mat1b classify_parts(const Forest& forest, const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                         size_t part_offset);

template <class Visit>
void PixelVoting::for_each_leaf(const Forest& forest, const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                Visit&& visit) const {
  const DepthMatView image(depth_m);
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  for (int v = 0; v < depth_m.rows; v += test_stride) {
    const float* row = depth_m[v];
    for (int u = 0; u < depth_m.cols; u += test_stride) {
      const float z = row[u];
      if (!(z > 0)) continue;
      const FeaturePoint p{static_cast<float>(u), static_cast<float>(v), fx / z, fy / z};  // eq. 3.12
      const Eigen::Vector3f x((u - cx) / fx * z, (v - cy) / fy * z, z);
      for (const Tree& tree : forest.trees) visit(x, tree.payload(tree.leaf(image, p).payload));
    }
  }
}

template <class Add>
void PixelVoting::for_each_vote(std::span<const float> payload, size_t offset, const Eigen::Vector3f& x,
                                Add&& add) const {
  const int modes = leaf.mean_shift.max_modes;
  const OffsetModesView view(payload.subspan(offset), render::kJointCount, modes);
  for (int k = 0; k < render::kJointCount; ++k)
    for (int m = 0; m < modes; ++m) {
      const float* o = view.mode(k, m);
      if (o[3] > 0) add(k, x + Eigen::Vector3f(o[0], o[1], o[2]), o[3]);
    }
}

}  // namespace handforge::estimator
