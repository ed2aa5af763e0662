#pragma once
// Hand segmentation of a real depth frame (docs/design.md §7 step 1): the nearest connected blob in a
// depth band, then a wrist cut that removes the forearm. Here, below both of its users, because
// both need it: the annotator (with hints: clicks or a first fit) and the estimators' `--segment
// blob` for unlabelled and live frames (estimator/eval/hand_segmenter.h, without hints).
//
// 1. Band. The near edge d0 is a robust minimum (the depth of the seed_pixels-th nearest valid
//    pixel, so isolated noise pixels do not set it); pixels in [d0, d0 + band_m] are candidates.
//    With hints (clicked or fitted joints, below) d0 is instead the nearest hint's depth minus
//    hint_margin_m: the person said where the hand is, the nearest object need not be it.
// 2. Blob. Candidates form blobs by 8-connectivity, two neighbours joining only when their depths
//    differ by at most max_step_m (a depth edge separates a hand from a wall a few cm behind it,
//    which a band alone would merge). The blob kept holds most seeds: the pixels at or in front of
//    d0 without hints, the hint joints' pixels with hints; ties go to the larger blob. Blobs of fewer
//    than min_blob_pixels do not compete (a fingertip pointing at the camera, cut off by the sensor's
//    dropout at grazing angles, can hold every seed and is no hand); without hints, when no larger
//    blob holds a seed, the one with the nearest pixel is kept.
// 3. Wrist cut (why: the forearm is a large, smooth surface the hand model lacks; left in, it pulls a
//    model fit towards it and receives hand labels). The blob's 3D points p are cut by the plane
//    through the wrist W perpendicular to the hand direction a (wrist -> fingers):
//    keep (p - W).a >= -forearm_keep_m, where forearm_keep_m (default 5 cm) keeps the stub of
//    forearm the hand model itself carries (render/raycast/forearm.h: a 5 cm stub, label 17).
//    W and a come from, in order of preference:
//      - hints with a wrist and at least one MCP (clicks, or the NN / previous fit estimate of all 21
//        joints): a = mean(MCPs) - W;
//      - a wrist hint alone: a = the blob's principal axis (largest PCA eigenvector of its 3D
//        points), signed towards the hand end: the end holding the blob's nearest point (the hand in
//        front of its forearm, the same assumption the nearest blob makes), unless the other end is
//        more than 1.2x as wide (a forearm pointing at the camera). An end's width is 4 standard
//        deviations across the axis of the points within 8 cm (about a palm) of it: a forearm is
//        half as wide as its hand (render/raycast/forearm.h), so a hand end is ~2x as wide, and
//        where the ends look alike (an edge-on palm, a fist) the nearest end stays;
//      - no wrist: the principal axis signed the same way, W = the point hand_extent_m behind the
//        blob's far end on the hand side -- a fallback that keeps ~hand_extent_m of an open hand and
//        some forearm behind a fist; annotation runs always have a wrist estimate from the NN fit.
// 4. Holes (for the model fit only): sensor dropout inside the hand (structured light loses thin and
//    grazing structures) is charged as a model-vs-nothing mismatch by the golden energy. Missing
//    pixels (depth 0 in the input) inside the mask's morphological closing (radius fill_holes_px) get
//    the mean depth of the mask's valid pixels in their (2r + 1)^2 window, in `filled_depth`. The
//    mask itself stays the measured foreground.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/camera/camera.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

enum class WristCut {
  kOff,   // keep the whole blob
  kAuto,  // from the hints when they hold a wrist, else the principal-axis fallback
};

struct SegmentationOptions {
  double band_m = 0.20;          // depth extent kept behind the near edge; a hand is <= ~0.2 m deep
  double min_depth_m = 0.1;      // pixels nearer than this are ignored (sensor artefacts)
  double max_depth_m = 3.0;      // pixels farther than this are ignored (background)
  int seed_pixels = 30;          // robust minimum: d0 is the depth of the seed_pixels-th nearest pixel
  int min_blob_pixels = 50;      // a smaller kept blob means no hand (empty mask)
  double max_step_m = 0.03;      // largest depth step between 8-neighbours of one blob (inf: none)
  double hint_margin_m = 0.06;   // with hints: the band starts this far in front of the nearest hint
  WristCut wrist_cut = WristCut::kAuto;
  double forearm_keep_m = 0.05;  // forearm kept below the wrist plane (the model's 5 cm stub)
  double hand_extent_m = 0.20;   // fallback cut: hand length kept from the blob's hand-side end
  int fill_holes_px = 3;         // closing radius for the filled depth (step 4), 0 = no filling
  // Throws Error naming the field: band > 0, 0 <= min < max depth, seed and blob pixels >= 1,
  // max_step > 0, margins and extents >= 0 and finite.
  void validate() const;
};

// Where the hand is, when known: camera-frame joints (m), e.g. the visible clicks' 3D points, or all
// 21 joints of a first fit. Unknown joints are nullopt.
struct SegmentationHints {
  std::array<std::optional<Eigen::Vector3d>, render::kJointCount> joints{};
  bool empty() const;
};

struct SegmentationResult {
  cv::Mat1b mask;    // H x W, 255 = hand
  cv::Mat1f depth;   // H x W, m: the input depth inside the mask, 0 elsewhere
  cv::Mat1f filled_depth;  // `depth` with the holes of step 4 filled: what a model fit should compare with
  int filled = 0;    // pixels filled
  int pixels = 0;    // mask pixels (0: no hand found)
  int blob_pixels = 0;  // of the blob before the wrist cut
  double near_depth_m = 0.0;  // d0
  // How the wrist was cut: "off", "wrist+mcp", "wrist+axis", "axis", or "none" when nothing was kept.
  std::string cut = "none";
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();      // m, the cut plane's point (when cut)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // unit hand direction a (when cut)
};

// depth_m: H x W, m, 0 = missing; camera: its intrinsics (same size). Throws Error on invalid
// options or a size mismatch.
SegmentationResult segment_hand(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                const SegmentationOptions& options = {}, const SegmentationHints& hints = {});

}  // namespace handforge::generator
