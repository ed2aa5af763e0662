#include "estimator/baselines/pixel_voting.h"

#include "estimator/baselines/model_codec.h"

namespace handforge::estimator {

void PixelVoting::write(BinaryWriter& w) const {
  write_joint_offsets(w, mean_offsets);
  write_offset_modes_options(w, leaf);
  write_vote_aggregation(w, votes);
  w.u32(static_cast<uint32_t>(test_stride));
}

PixelVoting PixelVoting::read(BinaryReader& r) {
  PixelVoting p;
  p.mean_offsets = read_joint_offsets(r);
  p.leaf = read_offset_modes_options(r);
  p.votes = read_vote_aggregation(r);
  p.test_stride = static_cast<int>(r.in_range(r.u32("test stride"), 1, 16, "test stride"));
  return p;
}

JointOffsets PixelVoting::fallback(const Eigen::Vector3d& centroid_m) const {
  JointOffsets joints;
  for (int k = 0; k < render::kJointCount; ++k) joints[k] = centroid_m + mean_offsets[k];
  return joints;
}

cv::Mat1b classify_parts(const Forest& forest, const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                         size_t part_offset) {
  constexpr int kParts = 16;
  cv::Mat1b labels(depth_m.size(), uint8_t{0});
  const DepthMatView image(depth_m);
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u) {
      const float z = depth_m(v, u);
      if (!(z > 0)) continue;
      const FeaturePoint p{static_cast<float>(u), static_cast<float>(v), fx / z, fy / z};
      float sum[kParts] = {};
      for (const Tree& tree : forest.trees) {
        const auto h = tree.payload(tree.leaf(image, p).payload).subspan(part_offset, kParts);
        for (int c = 0; c < kParts; ++c) sum[c] += h[c];
      }
      labels(v, u) = static_cast<uint8_t>(1 + (std::max_element(sum, sum + kParts) - sum));
    }
  return labels;
}

}  // namespace handforge::estimator
