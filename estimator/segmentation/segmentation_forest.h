#pragma once
// Hand segmentation forest (thesis §7.6.2, after Sharp et al. 2015): a per-pixel binary
// classification forest, hand (labels 1..16) vs non-hand (forearm 17, scene 18, and any other
// pixel with depth), on eq. 3.12 features normalised by the pixel's own depth, information gain
// (eq. 3.1), class-histogram leaves averaged over trees (eq. 3.2). Trained on frames with a
// forearm and a background plane; used by the annotator and the live runner to turn a raw depth
// frame into the segmented hand the pose estimators expect.
//
// Training pixels are drawn class-balanced (half hand, half non-hand per frame), so p(hand | x) is
// the posterior under equal priors; a hand pixel is one with p > 0.5. The mask is then reduced to
// its largest 8-connected component (a real scene has one hand near the sensor).
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "estimator/forest/forest.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/training/training_frames.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

struct SegmentOptions {
  int stride = 1;             // classify every stride-th pixel in u and v, nearest-neighbour fill between
  float threshold = 0.5f;     // p(hand) above which a pixel is hand
  bool largest_component = true;
  void validate() const;      // throws Error naming the field
};

class HandSegmenter {
 public:
  HandSegmenter(Forest forest, std::string training_json);
  // p(hand) per pixel, H x W, 0 where depth is missing. depth_m: H x W, m, 0 = missing, unsegmented.
  cv::Mat1f probability(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera, int stride = 1) const;
  // 255 = hand, 0 = not, H x W.
  cv::Mat1b mask(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera, const SegmentOptions& o = {}) const;
  // depth_m where mask() is hand, 0 elsewhere: the input of the pose estimators.
  cv::Mat1f segment(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                    const SegmentOptions& o = {}) const;

  const Forest& forest() const { return forest_; }
  const std::string& training_json() const { return training_json_; }
  std::vector<uint8_t> encode() const;
  static std::unique_ptr<HandSegmenter> decode(BinaryReader& r);
  void save(const std::string& path) const;

 private:
  Forest forest_;
  std::string training_json_;
};

// Throws Error naming the file when it is not a segmentation model (or is damaged).
std::unique_ptr<HandSegmenter> load_segmenter(const std::string& path);

struct SegmentationTrainingOptions {
  ForestOptions forest = default_forest();
  int pixels_per_frame = 200;  // half hand, half non-hand (fewer when a frame has fewer)
  void validate() const;

  static ForestOptions default_forest() {
    ForestOptions f;
    f.trees = 3;
    f.tree.max_depth = 16;
    f.tree.min_samples_leaf = 20;
    f.tree.search.candidate_features = 100;
    f.tree.search.candidate_thresholds = 10;
    f.tree.search.offset_radius_m = 0.15;  // reach past the wrist onto the forearm
    return f;
  }
};

struct SegmentationTrainingSummary {
  ForestSummary forest;
  size_t frames = 0, skipped = 0;  // skipped: frames without hand or without non-hand pixels
  double read_seconds = 0;
};

std::unique_ptr<HandSegmenter> train_segmentation(const TrainingFrames& frames, const SegmentationTrainingOptions& options,
                                                  SegmentationTrainingSummary* summary = nullptr);

// Pixel accuracy on labelled frames (thesis eq. 4.1 per class), over pixels with depth.
struct SegmentationAccuracy {
  size_t frames = 0;
  uint64_t hand_pixels = 0, other_pixels = 0;
  double hand_accuracy = 0;   // hand pixels classified hand (recall)
  double other_accuracy = 0;  // non-hand pixels classified non-hand
  double pixel_accuracy = 0;  // all pixels with depth
  double seconds_per_frame = 0;  // one thread
};
SegmentationAccuracy segmentation_accuracy(const HandSegmenter& segmenter, const TrainingFrames& frames,
                                           const SegmentOptions& options = {});
std::string brief(const SegmentationAccuracy& a);

}  // namespace handforge::estimator
