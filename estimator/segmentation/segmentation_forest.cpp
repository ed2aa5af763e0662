#include "estimator/segmentation/segmentation_forest.h"

#include <chrono>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "estimator/forest/class_histogram_leaf.h"
#include "estimator/forest/quality_function.h"
#include "estimator/forest/reservoir.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"
#include "estimator/model_file/model_shard.h"
#include "estimator/training/label_segmentation.h"
#include "generator/frame_seed.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kSegmentationVersion = 1;
constexpr int kClasses = 2;  // 0 non-hand, 1 hand
}  // namespace

void SegmentOptions::validate() const {
  if (stride < 1 || stride > 16) throw Error("segmentation stride " + std::to_string(stride) + ", expected 1..16");
  if (!(threshold > 0 && threshold < 1))
    throw Error("segmentation threshold " + std::to_string(threshold) + ", expected in (0, 1)");
}

void SegmentationTrainingOptions::validate() const {
  forest.validate();
  if (pixels_per_frame < 2) throw Error("pixels per frame " + std::to_string(pixels_per_frame) + ", expected >= 2");
}

HandSegmenter::HandSegmenter(Forest forest, std::string training_json)
    : forest_(std::move(forest)), training_json_(std::move(training_json)) {}

cv::Mat1f HandSegmenter::probability(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera, int stride) const {
  cv::Mat1f p(depth_m.size(), 0.0f);
  const DepthMatView image(depth_m);
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float inv_trees = 1.0f / static_cast<float>(forest_.trees.size());
  for (int v = 0; v < depth_m.rows; v += stride)
    for (int u = 0; u < depth_m.cols; u += stride) {
      const float z = depth_m(v, u);
      if (!(z > 0)) continue;
      const FeaturePoint pt{static_cast<float>(u), static_cast<float>(v), fx / z, fy / z};  // eq. 3.12
      float hand = 0;
      for (const Tree& t : forest_.trees) hand += t.payload(t.leaf(image, pt).payload)[1];
      p(v, u) = hand * inv_trees;  // eq. 3.2
    }
  if (stride > 1)  // nearest classified pixel of the grid, where depth exists
    for (int v = 0; v < depth_m.rows; ++v)
      for (int u = 0; u < depth_m.cols; ++u)
        if ((u % stride || v % stride) && depth_m(v, u) > 0) p(v, u) = p(v - v % stride, u - u % stride);
  return p;
}

cv::Mat1b HandSegmenter::mask(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                              const SegmentOptions& o) const {
  o.validate();
  const cv::Mat1f p = probability(depth_m, camera, o.stride);
  cv::Mat1b m(depth_m.size(), uint8_t{0});
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u)
      if (depth_m(v, u) > 0 && p(v, u) > o.threshold) m(v, u) = 255;
  if (o.largest_component) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
    int best = 0, best_area = 0;
    for (int c = 1; c < n; ++c)
      if (stats.at<int>(c, cv::CC_STAT_AREA) > best_area) {
        best_area = stats.at<int>(c, cv::CC_STAT_AREA);
        best = c;
      }
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u)
        if (m(v, u) && labels.at<int>(v, u) != best) m(v, u) = 0;
  }
  return m;
}

cv::Mat1f HandSegmenter::segment(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera,
                                 const SegmentOptions& o) const {
  const cv::Mat1b m = mask(depth_m, camera, o);
  cv::Mat1f out(depth_m.size(), 0.0f);
  depth_m.copyTo(out, m);
  return out;
}

std::vector<uint8_t> HandSegmenter::encode() const {
  BinaryWriter w;
  w.u32(kSegmentationVersion);
  w.str(training_json_);
  write_forest(w, forest_);
  return std::move(w.bytes());
}

std::unique_ptr<HandSegmenter> HandSegmenter::decode(BinaryReader& r) {
  const uint32_t version = r.u32("segmentation version");
  if (version != kSegmentationVersion)
    r.fail("segmentation model version " + std::to_string(version) + ", this build reads " +
           std::to_string(kSegmentationVersion));
  std::string training = r.str("training record");
  Forest forest = read_forest(r, kClasses);
  r.expect_end();
  return std::make_unique<HandSegmenter>(std::move(forest), std::move(training));
}

void HandSegmenter::save(const std::string& path) const { write_model_file(path, "segmentation", encode()); }

std::unique_ptr<HandSegmenter> load_segmenter(const std::string& path) {
  const ModelFile file = read_model_file(path);
  refuse_model_shard(path, file.kind);
  if (file.kind != "segmentation")
    throw Error(path + ": model kind \"" + file.kind + "\", expected a segmentation model (handforge train --kind segmentation)");
  BinaryReader r(file.payload, path);
  return HandSegmenter::decode(r);
}

std::unique_ptr<HandSegmenter> train_segmentation(const TrainingFrames& frames, const SegmentationTrainingOptions& options,
                                                  SegmentationTrainingSummary* summary) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const render::CameraIntrinsics& camera = frames.camera();
  struct Pixel {
    int u, v;
    float z;
  };
  struct PerFrame {
    DepthCrop crop;
    std::vector<Pixel> hand, other;
  };
  std::vector<std::optional<PerFrame>> slots(frames.size());
  const int threads = options.forest.threads > 0 ? options.forest.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    frames.for_each([&](size_t i, const LoadedFrame& f) {
      generator::Rng rng(generator::frame_seed(options.forest.seed, f.record->index, 6));
      const size_t half = options.pixels_per_frame / 2;
      Reservoir<Pixel> hand(half, rng), other(half, rng);
      for (int v = 0; v < f.depth_m.rows; ++v)
        for (int u = 0; u < f.depth_m.cols; ++u) {
          const float z = f.depth_m(v, u);
          if (!(z > 0)) continue;
          (is_hand_label(f.labels(v, u)) ? hand : other).add({u, v, z});
        }
      if (hand.items().empty() || other.items().empty()) return;
      slots[i] = PerFrame{DepthCrop::from_depth(f.depth_m), std::move(hand.items()), std::move(other.items())};
    });
  });
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  TrainingSet data;
  data.label_count = kClasses;
  size_t used = 0;
  for (auto& s : slots) {
    if (!s) continue;
    ++used;
    const uint32_t image = static_cast<uint32_t>(data.images.size());
    data.images.push_back(std::move(s->crop));
    for (int c = 0; c < kClasses; ++c)
      for (const Pixel& p : c ? s->hand : s->other) {
        data.samples.push_back({image, feature_point(p.u, p.v, p.z, camera)});
        data.labels.push_back(static_cast<uint16_t>(c));
      }
    s.reset();
  }
  if (used == 0)
    throw Error(frames.dir() + ": no frame has both hand pixels and other pixels with depth (generate frames with "
                               "a forearm and a background plane)");
  ForestSummary fs;
  ForestOptions fo = options.forest;
  if (fo.progress_label == "train") fo.progress_label = "train segmentation";
  Forest forest = train_forest(data, InformationGain(), ClassHistogramLeaf(), fo, &fs);
  const nlohmann::json record = {{"data", frames.dir()},          {"depth", depth_source_name(frames.depth_source())},
                                 {"frames", used},                {"pixels_per_frame", options.pixels_per_frame},
                                 {"seed", fo.seed},               {"trees", fo.trees},
                                 {"max_depth", fo.tree.max_depth}};
  if (summary) {
    summary->forest = fs;
    summary->frames = used;
    summary->skipped = frames.size() - used;
    summary->read_seconds = read_seconds;
  }
  return std::make_unique<HandSegmenter>(std::move(forest), record.dump());
}

SegmentationAccuracy segmentation_accuracy(const HandSegmenter& segmenter, const TrainingFrames& frames,
                                           const SegmentOptions& options) {
  struct Slot {
    uint64_t hand = 0, hand_ok = 0, other = 0, other_ok = 0;
    double seconds = 0;
  };
  std::vector<Slot> slots(frames.size());
  tbb::task_arena single(1);
  single.execute([&] {
    frames.for_each([&](size_t i, const LoadedFrame& f) {
      const auto start = std::chrono::steady_clock::now();
      const cv::Mat1b m = segmenter.mask(f.depth_m, frames.camera(), options);
      slots[i].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      for (int v = 0; v < m.rows; ++v)
        for (int u = 0; u < m.cols; ++u) {
          if (!(f.depth_m(v, u) > 0)) continue;
          const bool truth = is_hand_label(f.labels(v, u)), said = m(v, u) != 0;
          (truth ? slots[i].hand : slots[i].other)++;
          if (truth == said) (truth ? slots[i].hand_ok : slots[i].other_ok)++;
        }
    });
  });
  SegmentationAccuracy a;
  uint64_t hand_ok = 0, other_ok = 0;
  double seconds = 0;
  for (const Slot& s : slots) {
    a.hand_pixels += s.hand;
    a.other_pixels += s.other;
    hand_ok += s.hand_ok;
    other_ok += s.other_ok;
    seconds += s.seconds;
  }
  a.frames = frames.size();
  a.hand_accuracy = a.hand_pixels ? static_cast<double>(hand_ok) / a.hand_pixels : 0.0;
  a.other_accuracy = a.other_pixels ? static_cast<double>(other_ok) / a.other_pixels : 0.0;
  const uint64_t all = a.hand_pixels + a.other_pixels;
  a.pixel_accuracy = all ? static_cast<double>(hand_ok + other_ok) / all : 0.0;
  a.seconds_per_frame = a.frames ? seconds / a.frames : 0.0;
  return a;
}

std::string brief(const SegmentationAccuracy& a) {
  char b[256];
  std::snprintf(b, sizeof b,
                "pixel accuracy %.2f%% (hand %.2f%% of %llu px, non-hand %.2f%% of %llu px) over %zu frames, %.2f ms/frame",
                100 * a.pixel_accuracy, 100 * a.hand_accuracy, static_cast<unsigned long long>(a.hand_pixels),
                100 * a.other_accuracy, static_cast<unsigned long long>(a.other_pixels), a.frames,
                1000 * a.seconds_per_frame);
  return b;
}

}  // namespace handforge::estimator
