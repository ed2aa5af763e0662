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
#include "core/progress.h"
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
  // Capacity for at most `images` images of `per_image` patches each: a set of tens of millions of
  // patches is filled without the copies (and the doubled peak) of vector growth.
  void reserve(size_t images, size_t per_image) {
    const size_t samples = images * per_image;
    out_.set.reserve(images, samples);
    out_.set.weights.reserve(samples);
    out_.domain.reserve(samples);
    out_.viewpoint.reserve(samples);
    out_.partner.reserve(samples);
    out_.appearance.reserve(samples * kAppearanceDims);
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

// make(i) for i in [0, n) on `threads` workers, one block of kStreamBlock frames at a time, then
// take(result) for the block in order on the calling thread: a reader never holds more than one
// block of decoded frames (a pair's two full frames and label maps are 0.8 MB at 320 x 240) next
// to the crops it keeps.
template <class T, class Make, class Take>
void in_frame_blocks(size_t n, int threads, const std::string& label, bool progress_on, Make make, Take take) {
  Progress progress(label, n, 0, progress_on);
  std::vector<std::optional<T>> block(std::min(kStreamBlock, n));
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  for (size_t begin = 0; begin < n; begin += block.size()) {
    const size_t end = std::min(n, begin + block.size());
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 4), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          block[i - begin] = make(i);
          progress.add();
        }
      });
    });
    for (size_t i = begin; i < end; ++i) {
      take(block[i - begin]);
      block[i - begin].reset();
    }
  }
  progress.finish();
}

StrFrame labelled_frame(const LoadedFrame& f, const cv::Mat1f& hand, int k, uint64_t seed) {
  return {DepthCrop::from_depth(hand), pick_pixels(hand, f.labels, k, seed, [](int, int) { return true; }), f.joints_xyz()};
}

size_t add_synthetic(StrSetBuilder& b, const TrainingFrames& frames, const StrDataOptions& o, StrDataSummary& s) {
  size_t patches = 0;
  stream_segmented_hands<StrFrame>(
      frames, o.threads,
      [&](const LoadedFrame& f, const cv::Mat1f& hand, const HandCentroid&) {
        return labelled_frame(f, hand, o.pixels_per_frame, generator::frame_seed(o.seed, f.record->index, kSyntheticStream));
      },
      [&](StrFrame&& f) {
        patches += b.add_frame(f, StrDomain::kSynthetic);
        ++s.synthetic_frames;
      });
  s.skipped += frames.size() - s.synthetic_frames;  // frames without hand pixels
  return patches;
}

// A pair's two halves: synthetic.pixels[i] is the twin of real.pixels[i].
struct PairFrame {
  StrFrame real, synthetic;
};

// Pair i: patches at pixels that are hand in both halves with one part label, paired in Psi.
std::optional<PairFrame> pair_frame(const LoadedFrame& rf, const LoadedFrame& yf, const render::CameraIntrinsics& camera,
                                    int k, uint64_t seed) {
  cv::Mat1f r, y;
  if (!segmented_hand(rf, camera, r) || !segmented_hand(yf, camera, y)) return std::nullopt;
  const auto same_part = [&](int u, int v) { return y(v, u) > 0 && yf.labels(v, u) == rf.labels(v, u); };
  PairFrame p{{DepthCrop::from_depth(r), pick_pixels(r, rf.labels, k, seed, same_part), rf.joints_xyz()},
              {DepthCrop::from_depth(y), {}, yf.joints_xyz()}};
  for (const StrPixel& x : p.real.pixels) p.synthetic.pixels.push_back({x.u, x.v, y(x.v, x.u), x.part});
  return p;
}

void add_pairs(StrSetBuilder& b, const std::string& pairs_dir, size_t pairs, const StrDataOptions& o,
               StrDataSummary& s) {
  const TrainingFrames real(pairs_dir + "/real", {}), synthetic(pairs_dir + "/synthetic", {});  // each half's files.depth
  in_frame_blocks<PairFrame>(
      pairs, o.threads, "read " + pairs_dir, o.progress,
      [&](size_t i) {
        return pair_frame(real.load(i), synthetic.load(i), real.camera(), o.pixels_per_frame,
                          generator::frame_seed(o.seed, i, kPairStream));
      },
      [&](std::optional<PairFrame>& p) {
        if (!p) return void(++s.skipped);
        const uint32_t ri = b.add_image(std::move(p->real.crop), p->real.joints);
        const uint32_t yi = b.add_image(std::move(p->synthetic.crop), p->synthetic.joints);
        const int rv = viewpoint_of_joints(*p->real.joints), yv = viewpoint_of_joints(*p->synthetic.joints);
        for (size_t j = 0; j < p->real.pixels.size(); ++j)
          b.pair(b.add_patch(ri, p->real.pixels[j], StrDomain::kRealLabelled, rv),
                 b.add_patch(yi, p->synthetic.pixels[j], StrDomain::kSynthetic, yv));
        s.labelled_patches += p->real.pixels.size();
        s.synthetic_patches += p->real.pixels.size();
        ++s.pairs;
      });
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
  in_frame_blocks<StrFrame>(
      unpaired.size(), o.threads, "read " + real_dir, o.progress,
      [&](size_t i) -> std::optional<StrFrame> {
        const generator::DatasetFrame& r = *unpaired[i];
        const cv::Mat1f depth = render::read_depth_png(real_dir + "/" + (r.files.depth_noisy ? *r.files.depth_noisy : r.files.depth),
                                                       render::image_size(camera));
        const cv::Mat1f hand = blob.apply(depth, cv::Mat1b(), camera);
        if (!hand_centroid(hand, camera)) return std::nullopt;
        return StrFrame{DepthCrop::from_depth(hand),
                        pick_pixels(hand, cv::Mat1b(), o.pixels_per_frame,
                                    generator::frame_seed(o.seed, r.index, kUnlabelledStream), [](int, int) { return true; }),
                        std::nullopt};
      },
      [&](std::optional<StrFrame>& f) {
        if (!f) return void(++s.skipped);
        s.unlabelled_patches += b.add_frame(*f, StrDomain::kRealUnlabelled);
        ++s.unlabelled_frames;
      });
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
  TrainingFrameOptions fo;
  fo.depth = o.synthetic_depth;
  fo.max_frames = o.synthetic_frames;
  fo.progress = o.progress;
  const TrainingFrames synthetic(synthetic_dir, fo);
  StrSetBuilder b(out.camera, static_cast<float>(o.real_weight));
  b.reserve(synthetic.size() + paired.size() + real.size(), static_cast<size_t>(o.pixels_per_frame));  // a pair: two images
  StrDataSummary& s = out.summary;
  s.synthetic_patches = add_synthetic(b, synthetic, o, s);
  if (pairs) add_pairs(b, pairs_dir, paired.size(), o, s);
  add_unlabelled(b, real_dir, real, paired, out.camera, o, s);
  out.data = b.take();
  out.data.validate();
  s.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace handforge::estimator
