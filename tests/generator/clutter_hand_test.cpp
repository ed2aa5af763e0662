// Clutter never changes the hand's labels (docs/formats.md, "Clutter"): rendered with the default
// hand mesh as `generate` renders it, no skinned vertex lies inside or within the clearance of an
// object, and each frame's hand pixels with clutter are its hand pixels without clutter, less the
// ones a nearer object hides.
#include <gtest/gtest.h>

#include "generator/sampling/frame_sampler.h"
#include "render/hand/default_model.h"
#include "render/raycast/hand_renderer.h"
#include "render/sensor/camera_presets.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;

TEST(ClutterHand, ObjectsNeverTouchTheHandMeshNorChangeItsLabels) {
  SamplingConfig c;
  c.forearm.probability = 0.5;
  c.background.probability = 0.5;
  c.clutter.probability = 1.0;
  c.clutter.count = {3, 5};
  c.clutter.clearance_m = 0.005;  // tighter than the default, to test the keepout itself
  c.clutter.depth_offset_m = {-0.25, 0.1};  // mostly between the camera and the hand
  const CameraIntrinsics camera = camera_preset("icvl").intrinsics;
  const FrameSampler sampler(c, camera);
  HandRenderer right(load_model_or_default("", Side::kRight)), left(load_model_or_default("", Side::kLeft));
  int occluded = 0, objects = 0;
  for (uint64_t i = 0; i < 40; ++i) {
    const FrameSpec f = sampler.frame(11, i);
    HandRenderer& renderer = f.shape.side == Side::kLeft ? left : right;
    HandRenderOptions options;
    options.background_depth_m = f.background_depth_m;
    if (f.forearm) options.forearm = f.forearm_params;
    const HandRenderResult bare = renderer.render(f.pose, f.shape, camera, options);
    options.clutter = f.clutter;
    const HandRenderResult with = renderer.render(f.pose, f.shape, camera, options);
    const VerticesF& v = renderer.posed_vertices();
    for (const ClutterObject& o : f.clutter) {
      ++objects;
      for (Eigen::Index k = 0; k < v.rows(); ++k)
        ASSERT_GT(signed_distance(o, v.row(k).transpose().cast<double>()), c.clutter.clearance_m)
            << "frame " << i << " vertex " << k;
    }
    for (int r = 0; r < camera.height; ++r)
      for (int u = 0; u < camera.width; ++u) {
        const uint8_t label = with.image.labels(r, u), was = bare.image.labels(r, u);
        if (label >= 1 && label <= 16) {
          ASSERT_EQ(label, was) << "frame " << i << " pixel " << u << "," << r;
          ASSERT_EQ(with.image.depth(r, u), bare.image.depth(r, u));
        } else if (was >= 1 && was <= 16) {
          // A hand pixel lost: hidden by an object in front of it.
          ASSERT_EQ(label, kLabelSceneObject) << "frame " << i << " pixel " << u << "," << r;
          ASSERT_LT(with.image.depth(r, u), bare.image.depth(r, u));
          ++occluded;
        }
        ASSERT_EQ(with.image.mask(r, u) != 0, label >= 1 && label <= 16);
      }
  }
  EXPECT_GT(objects, 80);
  EXPECT_GT(occluded, 0);  // some objects do come in front of the hand
}

}  // namespace
}  // namespace handforge::generator
