#include "estimator/str/str_training_data.h"

#include <chrono>
#include <map>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/json_lines.h"
#include "estimator/eval/hand_segmenter.h"
#include "estimator/forest/reservoir.h"
#include "estimator/hand_centroid.h"
#include "estimator/str/viewpoint.h"
#include "estimator/training/label_segmentation.h"
#include "estimator/training/segmented_hands.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/frame_seed.h"
#include "render/image/image_io.h"

namespace handforge::estimator {

void StrDataOptions::validate() const {
  if (pixels_per_frame < 1) throw Error("pixels per frame " + std::to_string(pixels_per_frame) + ", expected >= 1");
  if (!(real_weight > 0 && real_weight <= kMaxRealWeight))
    throw Error("real weight " + std::to_string(real_weight) + ", expected > 0 and <= " + std::to_string(kMaxRealWeight));
}

namespace {

// Seed streams of the per-frame patch reservoirs, one per domain.
constexpr uint64_t kSyntheticStream = 5, kPairStream = 6, kUnlabelledStream = 7;

struct StrPixel {
  int u, v;
  float z;
  uint8_t part;  // 1..16 (0 on R_u)
};

struct StrFrame {
  DepthCrop crop;
  std::vector<StrPixel> pixels;
  std::optional<generator::JointArray> joints;  // L only
};

std::string str_camera_text(const render::CameraIntrinsics& c) {
  char b[160];
  std::snprintf(b, sizeof b, "%dx%d fx %.3f fy %.3f cx %.3f cy %.3f", c.width, c.height, c.fx, c.fy, c.cx, c.cy);
  return b;
}

render::CameraIntrinsics common_camera(const std::vector<std::string>& dirs) {
  const render::CameraIntrinsics first = generator::DatasetReader(dirs[0]).info().camera;
  for (size_t i = 1; i < dirs.size(); ++i) {
    const render::CameraIntrinsics c = generator::DatasetReader(dirs[i]).info().camera;
    if (!(c == first))
      throw Error(dirs[i] + ": camera " + str_camera_text(c) + ", expected the camera of " + dirs[0] + " (" +
                  str_camera_text(first) + "): STR learns across domains seen by one sensor");
  }
  return first;
}

std::vector<generator::DatasetFrame> all_records(const std::string& dir) {
  generator::DatasetReader reader(dir);
  std::vector<generator::DatasetFrame> out;
  generator::DatasetFrame f;
  while (reader.next(f)) out.push_back(f);
  return out;
}

// pairs.jsonl: pair i -> the id of its real frame; every frame must be in `real` and every pair
// in both halves.
std::vector<std::string> read_pair_frames(const std::string& pairs_dir, const std::vector<generator::DatasetFrame>& real,
                                          const std::string& real_dir, size_t real_half, size_t synthetic_half) {
  std::map<std::string, size_t> ids;
  for (size_t i = 0; i < real.size(); ++i) ids.emplace(real[i].id, i);
  std::vector<std::string> frames;
  for (JsonLinesReader in(pairs_dir + "/pairs.jsonl", "the pair list", BlankLines::kInvalid); in.next();) {
    const nlohmann::json& j = in.value();
    if (!j.is_object() || !j.contains("pair") || !j["pair"].is_number_unsigned() || !j.contains("frame") ||
        !j["frame"].is_string())
      throw Error(in.where() + ": expected {\"pair\": i, \"frame\": \"id\", ...} (handforge pair)");
    const size_t pair = j["pair"].get<size_t>();
    const std::string frame = j["frame"].get<std::string>();
    if (pair != frames.size())
      throw Error(in.where() + ": pair " + std::to_string(pair) + ", expected " + std::to_string(frames.size()));
    if (!ids.count(frame))
      throw Error(in.where() + ": frame \"" + frame + "\" is not in the real dataset " + real_dir);
    if (pair >= real_half || pair >= synthetic_half)
      throw Error(in.where() + ": pair " + std::to_string(pair) + " is missing from " + pairs_dir + "/" +
                  (pair >= real_half ? "real" : "synthetic") + " (" +
                  std::to_string(pair >= real_half ? real_half : synthetic_half) + " frames)");
    frames.push_back(frame);
  }
  return frames;
}

template <class Accept>
std::vector<StrPixel> pick_pixels(const cv::Mat1f& hand, const cv::Mat1b& labels, int k, uint64_t seed, Accept accept) {
  generator::Rng rng(seed);
  Reservoir<StrPixel> pick(static_cast<size_t>(k), rng);
  for (int v = 0; v < hand.rows; ++v)
    for (int u = 0; u < hand.cols; ++u)
      if (hand(v, u) > 0 && accept(u, v)) pick.add({u, v, hand(v, u), labels.empty() ? uint8_t{0} : labels(v, u)});
  return std::move(pick.items());
}

// Appends images and patches; one StrTrainingSet grows in a fixed order (S, pairs, R_u).
class StrSetBuilder {
 public:
  StrSetBuilder(const render::CameraIntrinsics& camera, float real_weight) : camera_(camera), real_weight_(real_weight) {
    out_.set.label_count = 16;
    out_.set.target_points = render::kJointCount;
  }
  uint32_t add_image(DepthCrop crop, const std::optional<generator::JointArray>& joints) {
    const uint32_t image = static_cast<uint32_t>(out_.set.images.size());
    out_.set.images.push_back(std::move(crop));
    for (int k = 0; k < render::kJointCount; ++k)
      for (int d = 0; d < 3; ++d) out_.set.image_points.push_back(joints ? static_cast<float>((*joints)[k][d]) : 0.0f);
    return image;
  }
  uint32_t add_patch(uint32_t image, const StrPixel& p, StrDomain domain, int viewpoint) {
    const uint32_t s = static_cast<uint32_t>(out_.set.samples.size());
    const FeaturePoint point = feature_point(p.u, p.v, p.z, camera_);
    out_.set.samples.push_back({image, point});
    out_.set.labels.push_back(static_cast<uint16_t>(p.part > 0 ? p.part - 1 : 0));
    out_.set.weights.push_back(domain == StrDomain::kSynthetic ? 1.0f : domain == StrDomain::kRealLabelled ? real_weight_ : 0.0f);
    const Eigen::Vector3d x = camera_.unproject(p.u, p.v, p.z);
    for (int d = 0; d < 3; ++d) out_.set.sample_xyz.push_back(static_cast<float>(x[d]));
    out_.domain.push_back(domain);
    out_.viewpoint.push_back(static_cast<uint16_t>(viewpoint));
    out_.partner.push_back(kNoPartner);
    out_.appearance.resize(out_.appearance.size() + kAppearanceDims);
    patch_appearance(out_.set.images[image], point, p.z, out_.appearance.data() + out_.appearance.size() - kAppearanceDims);
    return s;
  }
  void pair(uint32_t a, uint32_t b) {
    out_.partner[a] = static_cast<int32_t>(b);
    out_.partner[b] = static_cast<int32_t>(a);
  }
  // A labelled frame's patches; returns how many.
  size_t add_frame(StrFrame& f, StrDomain domain) {
    const int view = f.joints ? viewpoint_of_joints(*f.joints) : 0;
    const uint32_t image = add_image(std::move(f.crop), f.joints);
    for (const StrPixel& p : f.pixels) add_patch(image, p, domain, view);
    return f.pixels.size();
  }
  StrTrainingSet take() { return std::move(out_); }

 private:
  render::CameraIntrinsics camera_;
  float real_weight_;
  StrTrainingSet out_;
};

StrFrame labelled_frame(const LoadedFrame& f, const cv::Mat1f& hand, int k, uint64_t seed) {
  return {DepthCrop::from_depth(hand), pick_pixels(hand, f.labels, k, seed, [](int, int) { return true; }), f.joints_xyz()};
}

size_t add_synthetic(StrSetBuilder& b, const std::string& dir, const StrDataOptions& o, StrDataSummary& s) {
  TrainingFrameOptions fo;
  fo.depth = o.synthetic_depth;
  fo.max_frames = o.synthetic_frames;
  fo.progress = o.progress;
  const TrainingFrames frames(dir, fo);
  std::vector<std::optional<StrFrame>> slots(frames.size());
  for_each_segmented_hand(frames, o.threads, [&](size_t i, const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid&) {
    slots[i] = labelled_frame(f, hand, o.pixels_per_frame, generator::frame_seed(o.seed, f.record->index, kSyntheticStream));
  });
  size_t patches = 0;
  for (auto& f : slots)
    if (f) {
      patches += b.add_frame(*f, StrDomain::kSynthetic);
      ++s.synthetic_frames;
    } else {
      ++s.skipped;
    }
  return patches;
}

struct HalfFrame {
  cv::Mat1f hand;
  cv::Mat1b labels;
  generator::JointArray joints;
};

std::vector<std::optional<HalfFrame>> read_half(const std::string& dir, int threads, bool progress) {
  TrainingFrameOptions fo;  // a pair's halves store the depth they pair in files.depth
  fo.progress = progress;
  const TrainingFrames frames(dir, fo);
  std::vector<std::optional<HalfFrame>> out(frames.size());
  for_each_segmented_hand(frames, threads, [&](size_t i, const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid&) {
    out[i] = HalfFrame{hand, f.labels.clone(), f.joints_xyz()};
  });
  return out;
}

// Pair i: patches at pixels that are hand in both halves with one part label, paired in Psi.
void add_pairs(StrSetBuilder& b, const std::string& pairs_dir, size_t pairs, const StrDataOptions& o,
               StrDataSummary& s) {
  auto real = read_half(pairs_dir + "/real", o.threads, o.progress);
  auto synthetic = read_half(pairs_dir + "/synthetic", o.threads, o.progress);
  for (size_t i = 0; i < pairs; ++i) {
    if (!real[i] || !synthetic[i]) {
      ++s.skipped;
      continue;
    }
    const HalfFrame &r = *real[i], &y = *synthetic[i];
    const auto same_part = [&](int u, int v) { return y.hand(v, u) > 0 && y.labels(v, u) == r.labels(v, u); };
    const auto pixels = pick_pixels(r.hand, r.labels, o.pixels_per_frame, generator::frame_seed(o.seed, i, kPairStream), same_part);
    const uint32_t ri = b.add_image(DepthCrop::from_depth(r.hand), r.joints);
    const uint32_t yi = b.add_image(DepthCrop::from_depth(y.hand), y.joints);
    const int rv = viewpoint_of_joints(r.joints), yv = viewpoint_of_joints(y.joints);
    for (const StrPixel& p : pixels) {
      const StrPixel twin{p.u, p.v, y.hand(p.v, p.u), p.part};
      b.pair(b.add_patch(ri, p, StrDomain::kRealLabelled, rv), b.add_patch(yi, twin, StrDomain::kSynthetic, yv));
    }
    s.labelled_patches += pixels.size();
    s.synthetic_patches += pixels.size();
    ++s.pairs;
  }
}

// R_u: the real frames no pair names, segmented from depth alone.
void add_unlabelled(StrSetBuilder& b, const std::string& real_dir, const std::vector<generator::DatasetFrame>& records,
                    const std::vector<std::string>& paired, const render::CameraIntrinsics& camera,
                    const StrDataOptions& o, StrDataSummary& s) {
  std::map<std::string, bool> named;
  for (const auto& id : paired) named[id] = true;
  std::vector<const generator::DatasetFrame*> unpaired;
  for (const auto& r : records)
    if (!named.count(r.id)) unpaired.push_back(&r);
  HandSegmentation blob;
  blob.kind = SegmentationKind::kBlob;
  std::vector<std::optional<StrFrame>> slots(unpaired.size());
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::info::default_concurrency());
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, unpaired.size(), 4), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t i = range.begin(); i != range.end(); ++i) {
        const generator::DatasetFrame& r = *unpaired[i];
        const cv::Mat1f depth = render::read_depth_png(real_dir + "/" + (r.files.depth_noisy ? *r.files.depth_noisy : r.files.depth),
                                                       render::image_size(camera));
        const cv::Mat1f hand = blob.apply(depth, cv::Mat1b(), camera);
        if (!hand_centroid(hand, camera)) continue;
        slots[i] = StrFrame{DepthCrop::from_depth(hand),
                            pick_pixels(hand, cv::Mat1b(), o.pixels_per_frame,
                                        generator::frame_seed(o.seed, r.index, kUnlabelledStream), [](int, int) { return true; }),
                            std::nullopt};
      }
    });
  });
  for (auto& f : slots)
    if (f) {
      s.unlabelled_patches += b.add_frame(*f, StrDomain::kRealUnlabelled);
      ++s.unlabelled_frames;
    } else {
      ++s.skipped;
    }
}

}  // namespace

StrData read_str_data(const std::string& synthetic_dir, const std::string& real_dir, const std::string& pairs_dir,
                      const StrDataOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  StrData out;
  const bool pairs = !pairs_dir.empty();
  out.camera = pairs ? common_camera({synthetic_dir, real_dir, pairs_dir + "/real", pairs_dir + "/synthetic"})
                     : common_camera({synthetic_dir, real_dir});
  const auto real = all_records(real_dir);
  if (real.empty()) throw Error(real_dir + "/frames.jsonl: no frames; STR needs real frames (labelled through --pairs, the rest unlabelled)");
  const auto paired = pairs ? read_pair_frames(pairs_dir, real, real_dir, all_records(pairs_dir + "/real").size(),
                                               all_records(pairs_dir + "/synthetic").size())
                            : std::vector<std::string>();
  StrSetBuilder b(out.camera, static_cast<float>(o.real_weight));
  StrDataSummary& s = out.summary;
  s.synthetic_patches = add_synthetic(b, synthetic_dir, o, s);
  if (pairs) add_pairs(b, pairs_dir, paired.size(), o, s);
  add_unlabelled(b, real_dir, real, paired, out.camera, o, s);
  out.data = b.take();
  out.data.validate();
  s.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace handforge::estimator
