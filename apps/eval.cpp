// handforge eval: the thesis §4.3 evaluation of a model on a native dataset (report, JSON, public
// format export), or the scoring of public-format prediction files against ground truth.
#include <iomanip>
#include <iostream>

#include "apps/blob_options.h"
#include "apps/hso_options.h"
#include "apps/verb.h"
#include "core/error.h"
#include "core/progress.h"
#include "estimator/eval/dataset_evaluation.h"
#include "estimator/eval/evaluation_json.h"
#include "estimator/eval/evaluation_report.h"
#include "estimator/eval/public_scorer.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/lrf/latent_regression_forest.h"
#include "estimator/registry/load_estimator.h"

namespace handforge::apps {
namespace {

using namespace handforge::estimator;

struct EvalArgs {
  std::string model, data, report, depth, joints = "canonical21", segment = "labels";
  std::string gt, pred, format, export_pred, export_gt;
  uint64_t frames = 0;
  int trees = 0;
  HsoFlags hso;
  int threads = 0, max_threshold = 80;
  BlobOptions blob;
  bool json = false, per_frame = false, quiet = false;
  bool true_rotation_cluster = false, temporal = false;
};

// [{frame, mean_error_mm, max_error_mm, joint_errors_mm}] in frame order; null where the estimator found no hand.
nlohmann::ordered_json frame_scores_json(const std::vector<FrameScore>& scores) {
  const auto mm = [](const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(); };
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const FrameScore& s : scores)
    list.push_back({{"frame", s.frame},
                    {"mean_error_mm", mm(s.mean_mm)},
                    {"max_error_mm", mm(s.max_mm)},
                    {"joint_errors_mm", s.joint_mm.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s.joint_mm)}});
  return list;
}

void print_report_files(const ReportFiles& f) { std::cout << "report: " << f.markdown << ", " << f.html << "\n"; }

void run_public(const EvalArgs& a) {
  if (!a.model.empty() || !a.data.empty() || !a.export_pred.empty() || !a.export_gt.empty() || a.per_frame)
    throw Error("--gt/--pred score two public-format files; --model, --data, --export-* and --per-frame belong to dataset evaluation");
  if (a.gt.empty() || a.pred.empty()) throw Error("--gt and --pred go together: ground truth and predictions");
  if (a.format.empty()) throw Error("--format is required with --gt/--pred (icvl, nyu or msra)");
  PublicScoreOptions o;
  o.format = a.format;
  o.max_threshold_mm = a.max_threshold;
  const PublicScore s = score_public_files(a.gt, a.pred, o);
  const std::string title = "predictions " + a.pred + " against " + a.gt + " (" + a.format + ")";
  if (!a.report.empty()) {
    EvaluationReport r;
    r.title = title;
    r.facts = {{"ground truth", a.gt}, {"predictions", a.pred},
               {"format", a.format + " (" + s.format.joint_set + ", uvd -> xyz as util.py pixel2world)"}};
    r.errors = &s.errors;
    const ReportFiles f = write_evaluation_report(r, a.report);
    if (!a.json && !a.quiet) print_report_files(f);
  }
  if (a.json) {
    nlohmann::ordered_json j = {{"ground_truth", a.gt}, {"predictions", a.pred}, {"format", a.format},
                                {"joint_set", s.format.joint_set}};
    const nlohmann::ordered_json m = pose_errors_json(s.errors);
    for (auto it = m.begin(); it != m.end(); ++it) j[it.key()] = it.value();
    std::cout << j.dump(2) << "\n";
  } else if (!a.quiet) {
    std::cout << title << ": " << s.errors.frames() << " frames, " << s.format.joints << " joints\n"
              << brief_pose_errors(s.errors);
  }
}

void run_dataset(const EvalArgs& a) {
  if (a.model.empty() || a.data.empty())
    throw Error("give --model M --data DIR (evaluate a model) or --gt FILE --pred FILE --format F (score files)");
  std::unique_ptr<Estimator> estimator = load_estimator(a.model);
  if (a.trees > 0) {
    // Fig. 6.12: the same forest with fewer trees.
    const auto* lrf = dynamic_cast<const LatentRegressionForest*>(estimator.get());
    if (!lrf) throw Error("--trees applies to lrf models; " + a.model + " is a " + estimator->kind() + " model");
    if (a.trees > static_cast<int>(lrf->forest().trees.size()))
      throw Error("--trees " + std::to_string(a.trees) + ": " + a.model + " has " + std::to_string(lrf->forest().trees.size()) + " trees");
    estimator = lrf->first_trees(a.trees);
  }
  a.hso.apply_to(*estimator, a.model);
  if (a.true_rotation_cluster && !dynamic_cast<const TruthConditioned*>(estimator.get()))
    throw Error("--true-rotation-cluster applies to hsf-rotation models (train --kind hsf --rotation-clusters K); " +
                a.model + " is a " + estimator->kind() + " model");
  DatasetEvalOptions o;
  o.given_truth = a.true_rotation_cluster;
  o.temporal = a.temporal;
  if (!a.depth.empty()) o.depth = parse_depth_source(a.depth);
  o.joint_set = a.joints;
  o.segmentation = HandSegmentation::from_name(a.segment, "--segment");
  a.blob.apply_to(o.segmentation);
  o.max_threshold_mm = a.max_threshold;
  o.max_frames = a.frames;
  o.threads = a.threads;
  o.progress = !a.quiet && !a.json;
  o.per_frame = a.per_frame;
  o.export_predictions = a.export_pred;
  o.export_truth = a.export_gt;
  if (!a.export_pred.empty() || !a.export_gt.empty()) {
    if (a.format.empty()) throw Error("--export-pred / --export-gt need --format (icvl, nyu or msra)");
    o.export_format = a.format;
  }
  const DatasetEvaluation ev = evaluate_dataset(*estimator, a.data, o);
  const std::string title = ev.estimator + " (" + a.model + ") on " + a.data;
  if (!a.report.empty()) {
    EvaluationReport r;
    r.title = title;
    r.facts = {{"model", a.model + " (" + ev.estimator + ")"},
               {"data", a.data},
               {"depth", ev.depth},
               {"joints", ev.joint_set},
               {"segmentation", ev.segmentation},
               {"time", format_duration(ev.seconds) + " on " + std::to_string(ev.threads) + " threads"}};
    r.errors = &ev.errors;
    r.segmentation_accuracy = ev.segmentation_accuracy ? &*ev.segmentation_accuracy : nullptr;
    r.part_accuracy = ev.part_accuracy ? &*ev.part_accuracy : nullptr;
    r.part_names = part_class_names();
    r.examples = &ev.examples;
    r.camera = ev.camera;
    const ReportFiles f = write_evaluation_report(r, a.report);
    if (!a.json && !a.quiet) print_report_files(f);
  }
  if (a.json) {
    nlohmann::ordered_json j = {{"model", a.model}, {"estimator", ev.estimator}, {"data", a.data},
                                {"depth", ev.depth},  {"joint_set", ev.joint_set}, {"segmentation", ev.segmentation}};
    const nlohmann::ordered_json m = pose_errors_json(ev.errors);
    for (auto it = m.begin(); it != m.end(); ++it) j[it.key()] = it.value();
    if (ev.segmentation_accuracy) j["segmentation_accuracy"] = pixel_accuracy_json(*ev.segmentation_accuracy, {"non-hand", "hand"});
    if (ev.part_accuracy) j["part_accuracy"] = pixel_accuracy_json(*ev.part_accuracy, part_class_names());
    j["unlabelled_frames"] = ev.unlabelled;
    j["seconds"] = ev.seconds;
    j["threads"] = ev.threads;
    if (a.per_frame) j["per_frame"] = frame_scores_json(ev.per_frame);
    std::cout << j.dump(2) << "\n";
  } else if (!a.quiet) {
    std::cout << std::fixed << std::setprecision(1);
    std::cout << title << ": " << ev.errors.frames() << " frames (" << ev.depth << " depth, " << ev.joint_set
              << " joints, segmentation: " << ev.segmentation << ") in " << format_duration(ev.seconds)
              << "\n"
              << brief_pose_errors(ev.errors);
    if (ev.segmentation_accuracy)
      std::cout << "segmentation: mean per-class pixel accuracy " << 100.0 * ev.segmentation_accuracy->mean_class_accuracy()
                << " % (hand " << 100.0 * ev.segmentation_accuracy->class_accuracy(1) << " %, non-hand "
                << 100.0 * ev.segmentation_accuracy->class_accuracy(0) << " %)\n";
    if (ev.part_accuracy)
      std::cout << "parts: mean per-class pixel accuracy " << 100.0 * ev.part_accuracy->mean_class_accuracy()
                << " % (per pixel " << 100.0 * ev.part_accuracy->overall_accuracy() << " %)\n";
    if (ev.unlabelled) std::cout << ev.unlabelled << " frames without joint labels skipped\n";
  }
}

const Verb eval_verb("eval", [](CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto* eval = app.add_subcommand(
      "eval",
      "Evaluate a model on a native dataset with the thesis' §4.3 metrics (per-joint errors, mean and max joint "
      "error per frame, cumulative moving average, fraction of frames within 0-80 mm), or score public-format "
      "u-v-d files (ICVL / NYU / MSRA) as their evaluation scripts do.\n"
      "  handforge eval --model M --data DIR [--report OUT] [--json] [--export-pred FILE --format F]\n"
      "  handforge eval --gt FILE --pred FILE --format icvl|nyu|msra [--json] [--report OUT]\n"
      "JSON keys: mean_error_mm (mean joint error, eq. 4.2), max_error_mm (largest joint error per frame, eq. 4.3, "
      "averaged over frames), worst_max_error_mm, fraction_within (threshold mm -> fraction of frames whose largest "
      "joint error is <= it; frames without an estimate never count), joints (per-joint errors); with --per-frame, "
      "per_frame ([{frame, mean_error_mm, max_error_mm, joint_errors_mm}] in dataset order, joint_errors_mm in the "
      "order of joints; null where no hand was found).");
  eval->add_option("--model", a->model, "Model file written by 'handforge train'");
  eval->add_option("--data", a->data, "Native dataset folder with ground-truth joints");
  eval->add_option("--report", a->report,
                   "Write a report folder: report.md, report.html, metrics.json, PNG + SVG plots, example frames");
  eval->add_option("--depth", a->depth, "Depth to estimate from: clean or noisy (default: noisy when the dataset has it)")
      ->check(CLI::IsMember({"clean", "noisy"}));
  eval->add_option("--joints", a->joints,
                   "Joint set scored (predictions and ground truth mapped to it): canonical21, icvl16, nyu14, nyu36, "
                   "msra21, thesis16")
      ->capture_default_str();
  eval->add_option("--segment", a->segment,
                   "Hand segmentation before estimation: labels (ground truth 1..16, the thesis' protocol), blob "
                   "(nearest blob in --band with the wrist cut at --hand-length), none, or a segmentation model file (handforge train --kind "
                   "segmentation); blob and model segmentations are also scored per pixel against the labels")
      ->capture_default_str();
  a->blob.add_to(*eval);
  eval->add_option("--trees", a->trees, "lrf models: use only the first N trees (the error-vs-trees study, thesis Fig. 6.12); 0 = all")
      ->capture_default_str();
  a->hso.add_to(*eval);
  eval->add_flag("--true-rotation-cluster", a->true_rotation_cluster,
                 "hsf-rotation models: run all N hypotheses in each frame's true rotation cluster (the cluster of "
                 "its frames.jsonl rotation) instead of sharing them among the clusters by the rotation classifier's "
                 "posterior (thesis Fig. 7.11, 'conditioned on ground-truth global rotation'); needs frames with pose "
                 "parameters (generated datasets)");
  eval->add_flag("--temporal", a->temporal,
                 "hsf models: the temporal term of HSO (thesis section 7.6.1): estimate each sequence's frames in "
                 "order, each node also scoring the partial pose chosen for the frame before; needs a dataset of "
                 "sequences (generated with sampling.sequence); sequences run in parallel, so results do not "
                 "depend on --threads");
  eval->add_option("--frames", a->frames, "Evaluate only the first N frames (0 = all)")->capture_default_str();
  eval->add_option("--threads", a->threads, "Worker threads (0 = all cores); results do not depend on it")
      ->capture_default_str();
  eval->add_option("--max-threshold", a->max_threshold, "Fraction-within curve from 0 to this many mm")
      ->capture_default_str();
  eval->add_option("--gt", a->gt, "Public-format ground truth: one line per frame, an optional file name, then u v d (px, px, mm) per joint");
  eval->add_option("--pred", a->pred, "Public-format predictions, same layout and frame order as --gt");
  eval->add_option("--format", a->format,
                   "Public format: icvl (16 joints, 240.99/240.96/160/120), nyu (14, 588.03/-587.07/320/240), msra (21, "
                   "241.42/241.42/160/120)")
      ->check(CLI::IsMember({"icvl", "nyu", "msra"}));
  eval->add_option("--export-pred", a->export_pred, "Write the model's predictions in the --format layout");
  eval->add_option("--export-gt", a->export_gt, "Write the dataset's ground truth in the --format layout");
  auto* json = eval->add_flag("--json", a->json, "Print the metrics as JSON on stdout");
  eval->add_flag("--per-frame", a->per_frame,
                 "With --json: also each frame's mean and largest joint error (eq. 4.2 / 4.3) and its joints' errors as "
                 "per_frame, the error over time of a sequence (thesis Figs. 5.6 / 5.7)")
      ->needs(json);
  eval->add_flag("--quiet", a->quiet, "No progress bar and no summary (errors still go to stderr)");
  eval->callback([a] {
    if (!a->gt.empty() || !a->pred.empty()) run_public(*a);
    else run_dataset(*a);
  });
});

}  // namespace
}  // namespace handforge::apps
