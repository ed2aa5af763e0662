#include "estimator/eval/dataset_evaluation.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/progress.h"
#include "estimator/eval/dataset_depth.h"
#include "estimator/eval/public_format.h"
#include "estimator/eval/public_prediction_writer.h"
#include "estimator/following_estimator.h"
#include "estimator/training/label_segmentation.h"
#include "generator/dataset/dataset_reader.h"
#include "render/hand/joint_sets.h"
#include "render/image/image_io.h"

namespace handforge::estimator {
namespace {

using Joints21 = std::array<Eigen::Vector3d, render::kJointCount>;

// What the parallel part computes for one frame of a chunk.
struct FrameResult {
  bool labelled = false;
  JointEstimate estimate;
  Joints21 truth{};
  std::optional<FrameError> error;   // absent: no estimate (failure) or unlabelled
  cv::Mat1f segmented;               // kept only until the chunk is accumulated
  cv::Mat1b hand_truth, hand_predicted, has_depth;  // segmentation accuracy inputs (blob / custom)
  cv::Mat1b part_truth, part_predicted, part_mask;  // part classification accuracy inputs (PartClassifier)
};

// Human names of the part classes 0..16 (0 never occurs: only hand pixels are scored).
std::vector<std::string> part_names() {
  std::vector<std::string> names{"background"};
  for (int p = 1; p <= 16; ++p) names.emplace_back(render::part_code(p));
  return names;
}

std::vector<std::string> joint_names(const render::JointSet& set) {
  std::vector<std::string> names;
  for (const auto& j : set.joints) names.emplace_back(j.name);
  return names;
}

std::vector<Eigen::Vector3d> mapped(const render::JointSet& set, const Joints21& joints) {
  return render::map_joints(set, joints);
}

}  // namespace

const std::vector<std::string>& part_class_names() {
  static const std::vector<std::string> names = part_names();
  return names;
}

void DatasetEvalOptions::validate() const {
  render::joint_set(joint_set);
  segmentation.validate();
  if (max_threshold_mm < 0 || max_threshold_mm > 10000)
    throw Error("max_threshold_mm " + std::to_string(max_threshold_mm) + ", expected 0..10000");
  if (threads < 0) throw Error("threads " + std::to_string(threads) + ", expected >= 0 (0 = all cores)");
  if (chunk_frames < 1) throw Error("chunk_frames 0, expected >= 1");
  if (!export_predictions.empty() || !export_truth.empty()) public_format(export_format);
}

namespace {

// What every frame of one evaluation shares.
struct EvalContext {
  const Estimator& estimator;
  const generator::DatasetReader& reader;
  const DatasetEvalOptions& o;
  DepthSource depth;
  const render::JointSet& set;
  render::CameraIntrinsics camera;
  bool score_segmentation;
  // The one estimator interface returns joints only; the part labels of the forests that classify
  // parts (patch, STR) are read through their classify() (costs a second pass over the pixels).
  const PartClassifier* parts;
  const TruthConditioned* given_truth;  // DatasetEvalOptions::given_truth
  const SequenceEstimator* sequence;    // DatasetEvalOptions::temporal
};

// One frame's view of a TruthConditioned estimator as a plain one, told that frame's truth.
class GivenTruthEstimator final : public Estimator {
 public:
  GivenTruthEstimator(const Estimator& base, const TruthConditioned& conditioned, const render::HandPose& truth)
      : base_(base), conditioned_(conditioned), truth_(truth) {}
  std::string kind() const override { return base_.kind(); }
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override {
    return conditioned_.estimate_given_truth(depth_m, camera, truth_);
  }

 private:
  const Estimator& base_;
  const TruthConditioned& conditioned_;
  const render::HandPose& truth_;
};

cv::Mat1b hand_mask(const cv::Mat1b& labels) {
  cv::Mat1b mask(labels.size());
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) mask(v, u) = is_hand_label(labels(v, u)) ? 1 : 0;
  return mask;
}

// Estimates one labelled frame and scores it against its record; runs on any thread. `previous`:
// the pose chosen for the frame before it in its sequence (DatasetEvalOptions::temporal).
FrameResult evaluate_frame(const EvalContext& c, const generator::DatasetFrame& rec, const std::string& where,
                           const std::optional<render::HandPose>& previous) {
  FrameResult out;
  out.labelled = rec.joints.has_value();
  if (!out.labelled) return out;
  if (c.given_truth && !rec.pose)
    throw Error(where + ": frame " + rec.id + " has no pose parameters, expected frames.jsonl's pose for --true-rotation-cluster");
  const std::string file = c.reader.path(depth_file(rec, c.depth, where));
  const cv::Mat1f depth_m = render::read_depth_png(file, render::image_size(c.camera));
  cv::Mat1b labels;
  if (rec.files.label && (c.o.segmentation.needs_labels() || c.score_segmentation || c.parts))
    labels = render::read_label_png(c.reader.path(*rec.files.label), render::image_size(c.camera));
  if (c.o.segmentation.needs_labels() && labels.empty())
    throw Error(where + ": frame " + rec.id + " has no label map, expected one for --segment labels");
  const std::optional<GivenTruthEstimator> told =
      c.given_truth ? std::optional<GivenTruthEstimator>(std::in_place, c.estimator, *c.given_truth, *rec.pose) : std::nullopt;
  const std::optional<FollowingEstimator> following =
      c.sequence ? std::optional<FollowingEstimator>(std::in_place, c.estimator, *c.sequence, previous) : std::nullopt;
  const Estimator& estimator = told ? static_cast<const Estimator&>(*told)
                               : following ? static_cast<const Estimator&>(*following) : c.estimator;
  SegmentedEstimate se = c.o.segmentation.segment_and_estimate(estimator, depth_m, labels, c.camera);
  out.segmented = std::move(se.segmented);
  out.estimate = se.estimate;
  if (c.score_segmentation && !labels.empty()) {
    out.has_depth = depth_m > 0.0f;
    out.hand_predicted = cv::Mat1b(out.segmented > 0.0f) / 255;
    out.hand_truth = hand_mask(labels);
  }
  if (c.parts && !labels.empty()) {
    out.part_predicted = c.parts->classify(out.segmented, c.camera);
    out.part_truth = labels;
    out.part_mask = hand_mask(labels).mul(cv::Mat1b(out.segmented > 0.0f) / 255);
  }
  out.truth = rec.joints->xyz_m;
  if (out.estimate.found) out.error = frame_error(mapped(c.set, out.estimate.xyz_m), mapped(c.set, out.truth), 1000.0);
  return out;
}

// The public-format files written beside the evaluation (empty when not asked for).
struct PublicExports {
  std::unique_ptr<PublicPredictionWriter> predictions, truth;
};

// Adds one frame's result to the evaluation, in frame order (the same sums at any thread count).
void accumulate(DatasetEvaluation& ev, const generator::DatasetFrame& rec, const FrameResult& r, PublicExports& exports,
                bool per_frame, double& worst) {
  if (!r.labelled) {
    ++ev.unlabelled;
    return;
  }
  if (r.error) ev.errors.add(*r.error);
  else ev.errors.add_failure();
  if (per_frame)
    ev.per_frame.push_back(r.error ? FrameScore{rec.id, r.error->mean_mm, r.error->max_mm, r.error->joint_mm}
                                   : FrameScore{rec.id, {}, {}, {}});
  if (ev.segmentation_accuracy && !r.hand_truth.empty())
    ev.segmentation_accuracy->add(r.hand_truth, r.hand_predicted, r.has_depth);
  if (ev.part_accuracy && !r.part_truth.empty()) ev.part_accuracy->add(r.part_truth, r.part_predicted, r.part_mask);
  // Lines are named by the frame's depth file (a name must not read as a number).
  if (exports.predictions)
    exports.predictions->write(r.estimate.found ? std::optional<Joints21>(r.estimate.xyz_m) : std::nullopt,
                               rec.files.depth);
  if (exports.truth) exports.truth->write(r.truth, rec.files.depth);
  const double d_max = r.error ? r.error->max_mm : std::numeric_limits<double>::infinity();
  const auto example = [&](const std::string& what) {
    return ExampleFrame{what, rec.id, r.error ? r.error->max_mm : std::numeric_limits<double>::quiet_NaN(),
                        r.segmented.clone(), r.estimate, r.truth};
  };
  if (ev.errors.frames() == 1) ev.examples.push_back(example("first frame"));
  if (d_max > worst) {  // the first frame with the largest error (a failure counts as infinite)
    worst = d_max;
    if (ev.examples.size() < 2) ev.examples.push_back(example("largest error"));
    else ev.examples[1] = example("largest error");
  }
}

bool follows(const generator::DatasetFrame& before, const generator::DatasetFrame& f) {
  return f.sequence == before.sequence && f.frame_in_sequence == before.frame_in_sequence + 1;
}

// A frame and the pose chosen for it: what the next chunk's first frame may follow.
using ChosenPose = std::pair<generator::DatasetFrame, std::optional<render::HandPose>>;

// Estimates a chunk's frames into `results`: in parallel, or with DatasetEvalOptions::temporal
// in runs of consecutive frames of one sequence, each run in order and told the pose of the frame
// before (`carried`: the previous chunk's last frame, then this chunk's).
void evaluate_chunk(const EvalContext& c, tbb::task_arena& arena, const std::vector<generator::DatasetFrame>& records,
                    const std::vector<std::string>& where, std::vector<FrameResult>& results,
                    std::optional<ChosenPose>& carried, Progress& progress) {
  std::vector<std::pair<size_t, size_t>> runs;  // [begin, end): each frame follows the one before
  for (size_t i = 0; i < records.size(); ++i) {
    if (c.sequence && records[i].sequence < 0)
      throw Error(where[i] + ": frame " + records[i].id +
                  " belongs to no sequence, expected the frames of generated sequences for --temporal");
    if (c.sequence && i > 0 && follows(records[i - 1], records[i])) runs.back().second = i + 1;
    else runs.emplace_back(i, i + 1);
  }
  const std::optional<render::HandPose> none;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, runs.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t run = r.begin(); run != r.end(); ++run)
        for (size_t i = runs[run].first; i < runs[run].second; ++i) {
          const std::optional<render::HandPose>& previous =
              !c.sequence                                       ? none
              : i > runs[run].first                             ? results[i - 1].estimate.pose
              : carried && follows(carried->first, records[i]) ? carried->second
                                                                : none;
          results[i] = evaluate_frame(c, records[i], where[i], previous);
          progress.add();
        }
    });
  });
  if (c.sequence && !records.empty()) carried.emplace(records.back(), results.back().estimate.pose);
}

}  // namespace

DatasetEvaluation evaluate_dataset(const Estimator& estimator, const std::string& dir, const DatasetEvalOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  generator::DatasetReader reader(dir);
  const generator::DatasetInfo& info = reader.info();
  const EvalContext c{estimator,
                      reader,
                      o,
                      resolve_depth_source(o.depth, info, dir),
                      render::joint_set(o.joint_set),
                      info.camera,
                      o.segmentation.kind == SegmentationKind::kBlob || o.segmentation.kind == SegmentationKind::kCustom,
                      dynamic_cast<const PartClassifier*>(&estimator),
                      o.given_truth ? dynamic_cast<const TruthConditioned*>(&estimator) : nullptr,
                      o.temporal ? &sequence_estimator(estimator, "--temporal") : nullptr};
  if (o.given_truth && !c.given_truth)
    throw Error("--true-rotation-cluster applies to hsf-rotation models, not to a " + estimator.kind() + " model");

  DatasetEvaluation ev(PoseErrorAccumulator(joint_names(c.set), o.max_threshold_mm));
  ev.dir = dir;
  ev.estimator = estimator.kind();
  ev.depth = depth_source_name(c.depth);
  ev.joint_set = o.joint_set;
  ev.segmentation = o.segmentation.describe();
  ev.camera = c.camera;
  if (c.score_segmentation) ev.segmentation_accuracy.emplace(2);
  if (c.parts) ev.part_accuracy.emplace(17);
  PublicExports exports;
  if (!o.export_predictions.empty())
    exports.predictions = std::make_unique<PublicPredictionWriter>(o.export_predictions, public_format(o.export_format));
  if (!o.export_truth.empty())
    exports.truth = std::make_unique<PublicPredictionWriter>(o.export_truth, public_format(o.export_format));

  const uint64_t available = info.end() - info.first();
  const uint64_t total = o.max_frames ? std::min<uint64_t>(o.max_frames, available) : available;
  Progress progress("eval " + dir, total, 0, o.progress);
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  ev.threads = arena.max_concurrency();

  // Frames in chunks: read in order, estimated in parallel, accumulated in order.
  std::vector<generator::DatasetFrame> records;
  std::vector<std::string> where;
  std::vector<FrameResult> results;
  uint64_t done = 0;
  double worst = -1.0;
  std::optional<ChosenPose> carried;  // DatasetEvalOptions::temporal
  for (bool more = true; more && done < total;) {
    records.clear();
    where.clear();
    generator::DatasetFrame f;
    while (records.size() < o.chunk_frames && done + records.size() < total && (more = reader.next(f))) {
      where.push_back(reader.frames_path() + ":" + std::to_string(reader.line()));
      records.push_back(std::move(f));
    }
    results.assign(records.size(), FrameResult{});
    evaluate_chunk(c, arena, records, where, results, carried, progress);
    for (size_t i = 0; i < records.size(); ++i) accumulate(ev, records[i], results[i], exports, o.per_frame, worst);
    done += records.size();
  }
  progress.finish();
  if (ev.errors.frames() == 0)
    throw Error(reader.frames_path() + ": no frame with joint labels to evaluate (" + std::to_string(ev.unlabelled) +
                " unlabelled)");
  if (exports.predictions) exports.predictions->finish();
  if (exports.truth) exports.truth->finish();
  ev.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ev.frames_per_second = ev.seconds > 0 ? static_cast<double>(done) / ev.seconds : 0.0;
  return ev;
}

}  // namespace handforge::estimator
