#pragma once
// Small hand-made datasets with known contents for the stats and preview tests: written through
// DatasetWriter (the real format code), so every expected number follows from the construction.
#include <cmath>
#include <string>

#include "core/units.h"
#include "generator/batch/generate.h"
#include "generator/dataset/dataset_writer.h"
#include "render/hand/pose.h"

namespace handforge::generator::testing {


// Synthetic, 320x240 (icvl), ToF noise, 4 frames. Frame i:
//   - side right for i < 2, left otherwise; forearm on frame 1, background on frame 2;
//   - view class 10 i, roll -20 + 10 i deg, pitch 5 i, yaw -80 + 40 i, in-plane 0;
//   - pose: index_pip_flex 10 (i + 1) deg; frame 3 also index_mcp_abd 20 deg (outside +-15);
//   - shape: hand length 175 + 10 i mm; palm depth 0.3 + 0.1 i m;
//   - joint j visible iff j < 10 + i; joints at pixel (20 + 10 j, 40 + 5 i);
//   - clean depth: a 10 x 10 palm block (label 1) at 0.4 + 0.1 i m with its top-left at
//     (100 + 20 i, 100), a 10 x 5 scene block (label 18) at 0.9 m; noisy depth = clean with the
//     palm block's top row missing (10 of 150 valid pixels, 10 of 100 hand pixels).
inline void write_known_dataset(const std::string& dir, int frames = 4) {
  GeneratorConfig c;
  c.count = frames;
  c.camera = "icvl";
  c.noise = "tof";
  DatasetWriter writer(dir, dataset_info_for(c, ShardSpec{}));
  for (int i = 0; i < frames; ++i) {
    DatasetFrame f;
    f.index = static_cast<uint64_t>(i);
    f.id = frame_id(f.index);
    f.files = writer.paths(f.index);
    FrameJoints joints;
    std::array<bool, render::kJointCount> visible{};
    for (int j = 0; j < render::kJointCount; ++j) {
      joints.uvd[j] = Eigen::Vector3d(20 + 10 * j, 40 + 5 * i, 400);
      joints.xyz_m[j] = Eigen::Vector3d(0.0, 0.0, 0.4);
      visible[j] = j < 10 + i;
    }
    joints.visible = visible;
    f.joints = joints;
    render::HandPose pose;
    pose.translation = Eigen::Vector3d(0, 0, 0.4);
    pose.angles[render::kIndexPipFlex] = 10.0 * (i + 1) * kDeg;
    if (i == 3) pose.angles[render::kIndexMcpAbd] = 20.0 * kDeg;
    f.pose = pose;
    render::HandShape shape;
    shape.hand_length = 0.175 + 0.010 * i;
    shape.side = i < 2 ? render::Side::kRight : render::Side::kLeft;
    f.shape = shape;
    f.view = FrameView{10 * i, -20.0 + 10 * i, 5.0 * i, -80.0 + 40 * i, 0.0};
    f.palm = FramePalm{105.0, 105.0, 0.3 + 0.1 * i};
    if (i == 1) f.forearm = FrameForearm{0.1, 0.0, 0.0};
    if (i == 2) f.background_depth_m = 0.9;
    f.noise = "tof";

    FrameImages images;
    images.depth = cv::Mat1f::zeros(240, 320);
    images.labels = cv::Mat1b::zeros(240, 320);
    const cv::Rect palm(100 + 20 * i, 100, 10, 10), scene(200, 50, 10, 5);
    images.depth(palm).setTo(0.4f + 0.1f * i);
    images.labels(palm).setTo(1);
    images.depth(scene).setTo(0.9f);
    images.labels(scene).setTo(18);
    images.noisy_depth = images.depth.clone();
    images.noisy_depth(cv::Rect(palm.x, palm.y, 10, 1)).setTo(0.0f);
    writer.write_frame(f, images);
  }
  writer.finish();
}

// An imported real capture: depth only (no labels, joints, pose, shape, view, palm), no noise.
inline void write_depth_only_dataset(const std::string& dir, int frames = 3) {
  GeneratorConfig c;
  c.count = frames;
  c.camera = "icvl";
  c.noise = "none";
  DatasetInfo info = dataset_info_for(c, ShardSpec{});
  info.source = std::string(kSourceImportedPrefix) + "icvl";
  info.labels = false;
  info.generator = {{"import", {{"format", "icvl"}}}};
  DatasetWriter writer(dir, info);
  for (int i = 0; i < frames; ++i) {
    DatasetFrame f;
    f.index = static_cast<uint64_t>(i);
    f.id = frame_id(f.index);
    f.files = writer.paths(f.index);
    FrameImages images;
    images.depth = cv::Mat1f::zeros(240, 320);
    images.depth(cv::Rect(50 + 30 * i, 60, 40, 40)).setTo(0.5f + 0.05f * i);
    writer.write_frame(f, images);
  }
  writer.finish();
}

}  // namespace handforge::generator::testing
