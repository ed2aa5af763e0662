// handforge train: grows a forest estimator (or the mean-pose reference) from a native dataset
// and writes it as one model file (estimator/model_file/); optionally reports held-out errors.
#include <cstdio>
#include <iostream>

#include "apps/verb.h"
#include "core/error.h"
#include "core/memory.h"
#include "core/number_text.h"
#include "core/progress.h"
#include "core/shard.h"
#include "estimator/baselines/holistic_forest.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/lrf/latent_regression_forest.h"
#include "estimator/lrf/ltm_picture.h"
#include "estimator/lrf/part_set.h"
#include "estimator/model_file/model_shard.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "estimator/str/str_forest.h"
#include "estimator/training/heldout_error.h"
#include "estimator/training/memory_estimate.h"
#include "estimator/training/training_frames.h"

namespace handforge::apps {
namespace {

using namespace handforge::estimator;

struct TrainArgs {
  std::string kind, data, depth = "clean", out, validate;
  size_t frames = 0;
  std::optional<int> trees, max_depth, features, thresholds, min_leaf, node_reservoir, pixels;
  std::optional<size_t> samples;
  std::optional<double> radius, leaf_bandwidth, vote_bandwidth;
  std::optional<int> modes, stride;
  std::optional<double> vote_radius;
  std::string objective = "parts";
  std::string topology = "geodesic", parts = "thesis16";
  std::optional<std::string> topology_points;
  std::optional<uint64_t> topology_seed;
  std::optional<double> min_gain_mm2;
  std::optional<int> error_depth;
  std::optional<int> hso_samples, hso_hypotheses, jitters;
  bool no_error_regressor = false, all_frames_every_stage = false, refine_parts = false;
  int threads = 0;
  uint64_t seed = 0;
  std::string shard;  // "K/N": grow only that shard of the trees (core/shard.h)
  std::string real, pairs, posedb;  // str
  std::optional<double> tss_probability, t_alpha, t_beta, omega;
  bool no_unsupervised = false;
  double augment_deg = 0;
  int augment_copies = 0;
  std::string max_memory;  // empty: the machine's available memory
  bool quiet = false;
};

void apply(const TrainArgs& a, ForestOptions& f) {
  if (a.trees) f.trees = *a.trees;
  if (a.max_depth) f.tree.max_depth = *a.max_depth;
  if (a.features) f.tree.search.candidate_features = *a.features;
  if (a.thresholds) f.tree.search.candidate_thresholds = *a.thresholds;
  if (a.min_leaf) f.tree.min_samples_leaf = *a.min_leaf;
  if (a.node_reservoir) f.tree.node_reservoir = *a.node_reservoir;
  if (a.samples) f.samples_per_tree = *a.samples;
  if (a.radius) f.tree.search.offset_radius_m = *a.radius;
  f.threads = a.threads;
  f.seed = a.seed;
  f.progress = !a.quiet;
  if (!a.shard.empty()) f.shard = parse_shard(a.shard);
}

std::string shard_note(const TrainArgs& a) {
  return a.shard.empty() ? "" : " (model shard " + parse_shard(a.shard).text() + ": join the shards with handforge model merge)";
}

// The model file, or with --shard the model shard `handforge model merge` joins
// (estimator/model_file/model_shard.h).
template <class Model>
void save(const Model& m, const std::string& kind, const ShardSpec& shard, int trees, const std::string& out) {
  if (shard.whole())
    m.save(out);
  else
    write_model_shard(out, kind, m.encode(), m.forest(), shard, trees);
}

// Refuses, before any image is read, a run whose estimated memory exceeds --max-memory or the
// machine's available memory, naming the option that bounds it (estimator/training/memory_estimate.h).
TrainingFootprint admit(const TrainingFrames& frames, const FrameCost& cost, const TrainArgs& a,
                        const std::string& samples_option = "") {
  const TrainingFootprint f = training_footprint(frames, cost);
  const auto available = available_memory_bytes();
  const std::optional<uint64_t> limit =
      a.max_memory.empty() ? available : std::optional<uint64_t>(parse_memory_size(a.max_memory, "--max-memory"));
  if (!limit || f.bytes() <= *limit) return f;
  const size_t copies = 1 + static_cast<size_t>(a.augment_copies);
  const size_t fit = f.frames_within(*limit) / copies;
  throw Error("training on " + std::to_string(f.frames) + " frames needs about " + memory_text(f.bytes()) + " (" +
              fixed_text(f.bytes_per_frame() / 1e3, 1) + " KB a frame, hand crops " + fixed_text(f.crop_bytes / 1e3, 1) +
              " KB), more than " + (a.max_memory.empty() ? "the available " : "--max-memory ") + memory_text(*limit) +
              (fit ? "; bound it with --frames " + std::to_string(fit) : "; not even the fixed part fits") +
              (samples_option.empty() || f.samples_within(*limit) == 0
                   ? std::string()
                   : " or " + samples_option + " " + std::to_string(f.samples_within(*limit))));
}

// "peak memory 589 MB (estimated 597 MB)" for a summary line.
std::string memory_note(const std::optional<TrainingFootprint>& estimate) {
  return "peak memory " + memory_text(peak_rss_bytes()) +
         (estimate ? " (estimated " + memory_text(estimate->bytes()) + ")" : std::string());
}

void print_forest(const std::string& what, const ForestSummary& s, double read_seconds, size_t frames,
                  size_t skipped, const std::string& memory) {
  std::printf("trained %s: %d trees, %llu nodes, %llu leaves, max depth %u, from %zu frames%s (%llu samples, %llu "
              "per tree); read %s, grown %s on %d threads, %s\n",
              what.c_str(), s.trees, static_cast<unsigned long long>(s.nodes),
              static_cast<unsigned long long>(s.leaves), s.max_depth, frames,
              skipped ? (" (" + std::to_string(skipped) + " without hand pixels skipped)").c_str() : "",
              static_cast<unsigned long long>(s.samples), static_cast<unsigned long long>(s.samples_per_tree),
              format_duration(read_seconds).c_str(), format_duration(s.seconds).c_str(),
              s.threads, memory.c_str());
}

// STR (thesis Ch. 5): synthetic frames (--data / --synthetic), real frames and their pairs.
std::unique_ptr<Estimator> train_str_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  if (!a.shard.empty()) throw Error("--shard applies to holistic, patch, lrf and segmentation forests; str trains in one run");
  if (a.real.empty() || a.pairs.empty())
    throw Error("--kind str needs --real DIR (the real frames) and --pairs PAIRS (the folder handforge pair wrote)");
  StrOptions o;
  apply(a, o.forest.forest);
  if (a.pixels) o.data.pixels_per_frame = *a.pixels;
  if (a.leaf_bandwidth) o.forest.leaf.mean_shift.bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
  if (a.modes) o.forest.leaf.mean_shift.max_modes = *a.modes;
  if (a.vote_bandwidth) o.votes.mean_shift.bandwidth_m = static_cast<float>(*a.vote_bandwidth);
  if (a.vote_radius) o.forest.leaf.vote_radius_m = static_cast<float>(*a.vote_radius);
  if (a.stride) o.test_stride = *a.stride;
  if (a.tss_probability) o.forest.quality.tss_probability = *a.tss_probability;
  if (a.t_alpha) o.forest.quality.t_alpha = *a.t_alpha;
  if (a.t_beta) o.forest.quality.t_beta = *a.t_beta;
  if (a.omega) o.forest.quality.omega = *a.omega;
  o.forest.quality.unsupervised = !a.no_unsupervised;
  o.data.synthetic_depth = fo.depth;
  o.data.synthetic_frames = fo.max_frames;
  o.data.progress = fo.progress;
  o.posedb = a.posedb;
  o.validate();
  StrSummary s;
  auto m = train_str(a.data, a.real, a.pairs, o, &s);
  m->save(a.out);
  if (!a.quiet) {
    const auto& d = s.data;
    print_forest("str forest", s.forest, d.read_seconds, d.synthetic_frames + 2 * d.pairs + d.unlabelled_frames, d.skipped,
                 memory_note(std::nullopt));
    std::printf("  %zu synthetic frames, %zu real-synthetic pairs, %zu unlabelled real frames; %llu synthetic, %llu "
                "labelled real, %llu unlabelled real patches; split nodes: %llu viewpoint, %llu part, %llu regression, "
                "%llu transductive\n",
                d.synthetic_frames, d.pairs, d.unlabelled_frames, static_cast<unsigned long long>(d.synthetic_patches),
                static_cast<unsigned long long>(d.labelled_patches), static_cast<unsigned long long>(d.unlabelled_patches),
                static_cast<unsigned long long>(s.tasks.nodes[0]), static_cast<unsigned long long>(s.tasks.nodes[1]),
                static_cast<unsigned long long>(s.tasks.nodes[2]), static_cast<unsigned long long>(s.tasks.nodes[3]));
    if (s.refinement)
      std::printf("  kinematic refinement: %d-component GMMs of %d poses (%s)\n", o.refinement.components,
                  s.pose_database, a.posedb.c_str());
  }
  return m;
}

void run(const TrainArgs& a) {
  if (a.kind != "str" && !(a.real.empty() && a.pairs.empty() && a.posedb.empty() && !a.tss_probability && !a.t_alpha &&
                           !a.t_beta && !a.omega && !a.no_unsupervised))
    throw Error("--real, --pairs, --posedb, --tss-probability, --t-alpha, --t-beta, --omega and --no-unsupervised apply to --kind str only");
  if (!a.shard.empty() && !a.validate.empty())
    throw Error("--validate needs the whole model, not a --shard: validate the merged model with handforge eval");
  TrainingFrameOptions fo;
  fo.depth = parse_depth_source(a.depth);
  fo.max_frames = a.frames;
  fo.progress = !a.quiet;
  fo.augment = {a.augment_deg, a.augment_copies, a.seed};
  const bool pose_forest = a.kind == "holistic" || a.kind == "patch" || a.kind == "lrf";
  if (fo.augment.on() && !pose_forest)
    throw Error("--augment-copies applies to the pose forests (holistic, patch, lrf), not " + a.kind);
  if (!a.max_memory.empty() && !pose_forest)
    throw Error("--max-memory applies to the pose forests (holistic, patch, lrf), whose memory is estimated, not " + a.kind);
  if (!a.max_memory.empty()) parse_memory_size(a.max_memory, "--max-memory");
  fo.validate();
  // Options are validated before any frame is read, so a typo fails at once.
  std::unique_ptr<Estimator> model;
  if (a.kind == "segmentation") {
    SegmentationTrainingOptions o;
    apply(a, o.forest);
    if (a.pixels) o.pixels_per_frame = *a.pixels;
    o.validate();
    SegmentationTrainingSummary s;
    const auto m = train_segmentation(TrainingFrames(a.data, fo), o, &s);
    save(*m, "segmentation", o.forest.shard, o.forest.trees, a.out);
    if (!a.quiet) {
      print_forest("segmentation forest", s.forest, s.read_seconds, s.frames, s.skipped, memory_note(std::nullopt));
      std::printf("wrote %s%s\n", a.out.c_str(), shard_note(a).c_str());
    }
    if (!a.validate.empty()) {
      TrainingFrameOptions vo;
      vo.depth = fo.depth;
      const TrainingFrames held_out(a.validate, vo);
      std::printf("held-out %s (%s depth): %s\n", a.validate.c_str(), a.depth.c_str(),
                  brief(segmentation_accuracy(*m, held_out)).c_str());
    }
    return;
  }
  if (a.kind == "holistic") {
    HolisticOptions o;
    apply(a, o.forest);
    if (a.pixels) throw Error("--pixels applies to patch and segmentation forests, not holistic (one sample per frame)");
    if (a.leaf_bandwidth) o.leaf.mean_shift.bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
    if (a.modes) o.leaf.mean_shift.max_modes = *a.modes;
    if (a.vote_bandwidth) o.votes.mean_shift.bandwidth_m = static_cast<float>(*a.vote_bandwidth);
    o.validate();
    HolisticSummary s;
    const TrainingFrames frames(a.data, fo);
    const TrainingFootprint estimate = admit(frames, holistic_frame_cost(), a);
    auto m = train_holistic(frames, o, &s);
    save(*m, m->kind(), o.forest.shard, o.forest.trees, a.out);
    if (!a.quiet) print_forest("holistic forest", s.forest, s.read_seconds, s.frames, s.skipped, memory_note(estimate));
    model = std::move(m);
  } else if (a.kind == "patch") {
    PatchOptions o;
    apply(a, o.forest);
    if (a.pixels) o.pixels_per_frame = *a.pixels;
    if (a.leaf_bandwidth) o.leaf.mean_shift.bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
    if (a.modes) o.leaf.mean_shift.max_modes = *a.modes;
    if (a.vote_bandwidth) o.votes.mean_shift.bandwidth_m = static_cast<float>(*a.vote_bandwidth);
    if (a.vote_radius) o.leaf.vote_radius_m = static_cast<float>(*a.vote_radius);
    if (a.stride) o.test_stride = *a.stride;
    if (a.objective == "offsets") o.objective = PatchObjective::kOffsets;
    o.validate();
    PatchSummary s;
    const TrainingFrames frames(a.data, fo);
    const int in_flight = static_cast<int>(o.forest.shard.end(o.forest.trees) - o.forest.shard.first(o.forest.trees));
    const TrainingFootprint estimate = admit(frames, patch_frame_cost(o.pixels_per_frame, in_flight), a, "--pixels");
    auto m = train_patch(frames, o, &s);
    save(*m, m->kind(), o.forest.shard, o.forest.trees, a.out);
    if (!a.quiet) print_forest("patch forest", s.forest, s.read_seconds, s.frames, s.skipped, memory_note(estimate));
    model = std::move(m);
  } else if (a.kind == "lrf") {
    LrfOptions o;
    if (a.trees) o.trees = *a.trees;
    if (a.max_depth) o.max_stage_depth = *a.max_depth;
    if (a.features) o.search.candidate_features = *a.features;
    if (a.thresholds) o.search.candidate_thresholds = *a.thresholds;
    if (a.min_leaf) o.min_samples_leaf = *a.min_leaf;
    if (a.node_reservoir) o.node_reservoir = *a.node_reservoir;
    if (a.samples) o.frames_per_tree = *a.samples;
    if (a.radius) o.search.offset_radius_m = *a.radius;
    if (a.vote_bandwidth) o.vote_bandwidth_m = static_cast<float>(*a.vote_bandwidth);
    if (a.leaf_bandwidth) o.division_bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
    if (a.pixels || a.modes || a.stride || a.vote_radius)
      throw Error("--pixels, --modes, --stride and --vote-radius apply to patch / holistic forests, not lrf");
    o.topology = parse_lrf_topology(a.topology);
    if (a.topology_seed) {
      if (o.topology != LrfTopology::kRandom) throw Error("--topology-seed applies to --topology random only");
      o.topology_seed = *a.topology_seed;
    }
    o.parts = a.parts;
    if (a.topology_points) o.topology_points = parse_lrf_topology_points(*a.topology_points);
    if (a.min_gain_mm2) o.min_gain_m2 = *a.min_gain_mm2 * 1e-6;
    if (a.error_depth) o.max_error_depth = *a.error_depth;
    o.error_regressor = !a.no_error_regressor;
    o.stage_subsets = !a.all_frames_every_stage;
    o.refine_parts = a.refine_parts;
    o.threads = a.threads;
    o.seed = a.seed;
    o.progress = !a.quiet;
    if (!a.shard.empty()) o.shard = parse_shard(a.shard);
    o.validate();
    LrfSummary s;
    const TrainingFrames frames(a.data, fo);
    const TrainingFootprint estimate = admit(frames, lrf_frame_cost(static_cast<int>(part_names(o.parts).size())), a);
    auto m = train_lrf(frames, o, &s);
    save(*m, m->kind(), o.shard, o.trees, a.out);
    const std::string picture = a.out + ".ltm.png";
    write_latent_tree_png(picture, m->latent_tree(), m->geodesic_distances(), o.parts,
                          std::string("LTM (") + lrf_topology_name(o.topology) + "), geodesic distance matrix (eq. 6.2)");
    if (!a.quiet)
      std::printf("trained latent regression forest: %d trees, %llu nodes (%llu divisions, %llu leaves), %d stages, "
                  "%s topology, from %zu frames%s; read %s, grown %s on %d threads, %s\nwrote %s (latent tree)\n",
                  o.trees, static_cast<unsigned long long>(s.shape.nodes), static_cast<unsigned long long>(s.shape.forks),
                  static_cast<unsigned long long>(s.shape.leaves), s.stages, lrf_topology_name(o.topology), s.frames,
                  s.skipped ? (" (" + std::to_string(s.skipped) + " without hand pixels skipped)").c_str() : "",
                  format_duration(s.read_seconds).c_str(), format_duration(s.train_seconds).c_str(),
                  s.threads, memory_note(estimate).c_str(), picture.c_str());
    model = std::move(m);
  } else if (a.kind == "hsf") {
    if (!a.shard.empty())
      throw Error("--shard applies to holistic, patch, lrf and segmentation forests; hsf's 12 node forests train in one run");
    HsfOptions o;
    apply(a, o.forest);
    apply(a, o.wrist_forest);
    if (a.pixels || a.modes || a.stride || a.vote_radius || a.vote_bandwidth)
      throw Error("--pixels, --modes, --stride, --vote-radius and --vote-bandwidth apply to patch / holistic forests, not hsf");
    if (a.leaf_bandwidth) o.leaf.mean_shift.bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
    if (a.jitters) o.jitters = *a.jitters;
    if (a.hso_samples) o.search.samples = *a.hso_samples;
    if (a.hso_hypotheses) o.search.hypotheses = *a.hso_hypotheses;
    o.validate();
    HsfSummary s;
    auto m = train_hsf(TrainingFrames(a.data, fo), o, &s);
    m->save(a.out);
    if (!a.quiet)
      std::printf("trained hierarchical sampling forests: 12 nodes x %d trees, %llu nodes, %llu leaves, max depth %u, from "
                  "%zu frames%s (%llu samples); read %s, grown %s on %d threads, %s\n",
                  s.trees, static_cast<unsigned long long>(s.nodes), static_cast<unsigned long long>(s.leaves),
                  s.max_depth, s.frames,
                  s.skipped ? (" (" + std::to_string(s.skipped) + " without hand pixels skipped)").c_str() : "",
                  static_cast<unsigned long long>(s.samples), format_duration(s.read_seconds).c_str(),
                  format_duration(s.train_seconds).c_str(), s.threads, memory_note(std::nullopt).c_str());
    model = std::move(m);
  } else if (a.kind == "str") {
    model = train_str_kind(a, fo);
  } else if (a.kind == "mean-pose") {
    if (!a.shard.empty()) throw Error("--shard applies to forests (holistic, patch, lrf, segmentation), not mean-pose");
    MeanPoseSummary s;
    auto m = train_mean_pose(TrainingFrames(a.data, fo), &s);
    m->save(a.out);
    if (!a.quiet)
      std::printf("mean pose of %zu frames (%s), %s\n", s.frames, format_duration(s.seconds).c_str(),
                  memory_note(std::nullopt).c_str());
    model = std::move(m);
  } else {
    throw Error("--kind " + a.kind + ": expected holistic, patch, lrf, hsf, str, segmentation or mean-pose");
  }
  if (!a.quiet) std::printf("wrote %s%s\n", a.out.c_str(), shard_note(a).c_str());
  if (!a.validate.empty()) {
    TrainingFrameOptions vo;
    vo.depth = fo.depth;
    vo.progress = false;
    const TrainingFrames held_out(a.validate, vo);
    std::printf("held-out %s (%s depth): %s\n", a.validate.c_str(), a.depth.c_str(),
                brief(heldout_error(*model, held_out)).c_str());
  }
}

const Verb train_verb("train", [](CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand(
      "train",
      "Train an estimator on a native dataset (handforge generate; frames need label maps and joints) and "
      "write one model file (versioned, checksummed; load it with handforge eval / run / bench estimate). "
      "Kinds: holistic (thesis §6.3.1: one sample per frame at the hand centroid, 63-D joint offsets), "
      "patch (§6.3.2: per-pixel part classification + offset votes, mean shift), segmentation (§7.6.2: "
      "hand vs non-hand per pixel), mean-pose (the training mean of the joint offsets from the centroid: "
      "the reference a forest must beat), lrf (Ch. 6: latent regression forest, a coarse-to-fine search "
      "guided by a latent tree model learnt by CLNJ; writes OUT.ltm.png, the tree and its distance matrix). "
      "Pose estimators train on hand pixels (labels 1..16), as the "
      "thesis' segmented inputs. hsf (Ch. 7: hierarchical sampling forests, one forest per node of the 4-layer "
      "kinematic tree with Gaussian-mixture leaves over the partial poses, searched at test time by HSO: M samples "
      "per node ranked by the silver energy, N hypotheses by the golden energy) needs generated frames (exact pose "
      "and shape parameters). str (Ch. 5: semi-supervised transductive regression forest) learns from the synthetic "
      "frames of --data (alias --synthetic), the real frames of --real and the real-synthetic pairs of --pairs "
      "(handforge pair); with --posedb its joints are refined by the pose database (eq. 5.10-5.15). The same --seed gives the same model bytes at any --threads.");
  cmd->add_option("--kind,--method", a->kind, "holistic, patch, lrf, hsf, str, segmentation or mean-pose")
      ->required()
      ->check(CLI::IsMember({"holistic", "patch", "lrf", "hsf", "str", "segmentation", "mean-pose"}));
  cmd->add_option("--data,--synthetic", a->data, "Training dataset folder (native format); str: the synthetic frames S")->required();
  cmd->add_option("--real", a->real,
                  "str: native dataset of real frames, depth only (dataset import); those no pair names are the "
                  "unlabelled R_u, segmented from depth (the blob of eval --segment blob)");
  cmd->add_option("--pairs", a->pairs,
                  "str: the folder handforge pair wrote from annotations of --real frames (PAIRS/real, PAIRS/synthetic, "
                  "PAIRS/pairs.jsonl): the labelled real frames R_l and their synthetic twins, paired patch by patch (eq. 5.2)");
  cmd->add_option("--posedb", a->posedb,
                  "str: pose database (handforge posedb build) whose per-viewpoint GMMs refine the joints and reject "
                  "impossible ones (eq. 5.10-5.15); without it the densest vote mode is the estimate");
  cmd->add_option("--tss-probability", a->tss_probability, "str: chance that a node learns Q_tss instead of Q_apj (eq. 5.3; default 0.5)");
  cmd->add_option("--t-alpha", a->t_alpha, "str: viewpoint margin below which a node classifies viewpoints (eq. 5.8; default 0.5)");
  cmd->add_option("--t-beta", a->t_beta, "str: part margin below which a node classifies parts (eq. 5.9; default 0.5)");
  cmd->add_option("--omega", a->omega, "str: exponent w of the transductive term in Q_tss = Q_t^w Q_u (eq. 5.3; default 1)");
  cmd->add_flag("--no-unsupervised", a->no_unsupervised, "str: Q_u fixed to 1 (transductive term only; the ablation of Fig. 5.5)");
  cmd->add_option("--depth", a->depth, "Train on clean depth (files.depth) or noisy depth (files.depth_noisy)")
      ->check(CLI::IsMember({"clean", "noisy"}))
      ->capture_default_str();
  cmd->add_option("--frames", a->frames, "Use the first N frames of the dataset (0 = all)")->capture_default_str();
  cmd->add_option("--trees", a->trees, "Trees T (default: holistic 16, lrf 16, patch 3, segmentation 3)");
  cmd->add_option("--depth-max", a->max_depth, "Maximum tree depth, root = 0 (default: holistic 20, patch 20, segmentation 16; lrf: split layers per stage, 12)");
  cmd->add_option("--features", a->features, "Candidate features per node (default: holistic 500, lrf 200, patch 100, segmentation 100)");
  cmd->add_option("--thresholds", a->thresholds, "Candidate thresholds per feature (default: holistic 20, lrf 10, patch 10, segmentation 10)");
  cmd->add_option("--min-leaf", a->min_leaf, "Fewest training samples in a child of a split (default: holistic 5, lrf 5, patch 20, segmentation 20)");
  cmd->add_option("--samples", a->samples,
                  "Training samples (lrf: frames) per tree, a reservoir sample of all samples (thesis §5.4.2.1); 0 = all (default 0)");
  cmd->add_option("--node-reservoir", a->node_reservoir,
                  "Samples a node's split search evaluates at most (reservoir; all samples are still partitioned); "
                  "0 = all (default 20000; lrf 5000)");
  cmd->add_option("--pixels", a->pixels, "patch / segmentation: pixels sampled per training frame (default: patch 100, segmentation 200)");
  cmd->add_option("--radius", a->radius, "Probe offsets uniform in [-r, r]^2 metres at the reference depth (default: 0.12, segmentation 0.15)");
  cmd->add_option("--modes", a->modes, "holistic / patch: mean-shift modes kept per joint in a leaf (eq. 3.5; default: holistic 2, patch 1)");
  cmd->add_option("--leaf-bandwidth", a->leaf_bandwidth,
                  "holistic / patch: mean-shift bandwidth (m) clustering a leaf's offsets; lrf: a division's offsets (default 0.02)");
  cmd->add_option("--vote-bandwidth", a->vote_bandwidth,
                  "mean-shift bandwidth (m) aggregating the votes at test time (default: holistic 0.1, patch 0.04, lrf 0.1)");
  cmd->add_option("--vote-radius", a->vote_radius,
                  "patch: only training pixels within this distance (m) of a joint vote for it (Girshick's lambda; default 0.1)");
  cmd->add_option("--objective", a->objective,
                  "patch: split quality: parts (information gain of the 16 part labels, eq. 3.1, Keskin 2012) or "
                  "offsets (trace of the 63-D offset covariance, eq. 3.3)")
      ->check(CLI::IsMember({"parts", "offsets"}))
      ->capture_default_str();
  cmd->add_option("--topology", a->topology,
                  "lrf: the latent tree model: geodesic (CLNJ on the geodesic-like distances of §6.4.2), euclidean "
                  "(CLNJ on 3-D distances) or random (a random binary tree, §6.6.1)")
      ->check(CLI::IsMember({"geodesic", "euclidean", "random"}))
      ->capture_default_str();
  cmd->add_option("--topology-seed", a->topology_seed, "lrf, --topology random: seed of the random tree (default 1)");
  cmd->add_option("--topology-points", a->topology_points,
                  "lrf: where CLNJ's vertex distances (eq. 6.2) are measured: phalanges (thesis16: at the centres of "
                  "the bones the thesis names its parts after, Fig. 6.4-6.7: P proximal, I intermediate, D distal "
                  "phalanx; the default) or parts (at the regressed joints themselves; the default for canonical21)")
      ->check(CLI::IsMember({"parts", "phalanges"}));
  cmd->add_option("--parts", a->parts,
                  "lrf: the parts searched for: thesis16 (the thesis' 16, ICVL's joints; DIPs and thumb CMC "
                  "interpolated for the 21-joint output) or canonical21")
      ->check(CLI::IsMember({"thesis16", "canonical21"}))
      ->capture_default_str();
  cmd->add_option("--min-gain", a->min_gain_mm2,
                  "lrf: a stage stops splitting when eq. 6.4's gain falls below this, mm^2 (default 100 = (10 mm)^2, §6.6)");
  cmd->add_option("--error-depth", a->error_depth, "lrf: error-regressor split layers per stage at most (default 4)");
  cmd->add_flag("--no-error-regressor", a->no_error_regressor,
                "lrf: without the cascaded error regressor of §6.5.1 (the ablation of Fig. 6.11)");
  cmd->add_flag("--all-frames-every-stage", a->all_frames_every_stage,
                "lrf: every stage learns from all frames instead of Algorithm 6's growing disjoint subsets (and so "
                "without the error regressor, which validates on the next subset)");
  cmd->add_flag("--refine-parts", a->refine_parts,
                "lrf (not in the thesis): a last stage of split layers below each part regresses its remaining offset "
                "from features around its predicted position");
  cmd->add_option("--jitters", a->jitters, "hsf: training samples per frame and node, each moved up to 5 px (§7.6.4; default 5)");
  cmd->add_option("--hso-samples", a->hso_samples,
                  "hsf: samples M per node stored as the model's default (1..1000; default 8; eval / run / bench --samples override it)");
  cmd->add_option("--hso-hypotheses", a->hso_hypotheses,
                  "hsf: full hypotheses N stored as the model's default (1..1000; default 4; eval / run / bench --hypotheses override it)");
  cmd->add_option("--stride", a->stride, "patch: test-time pixel stride in u and v (default 2)");
  cmd->add_option("--threads", a->threads, "Worker threads, 0 = all cores (the model does not depend on it)")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Training seed")->capture_default_str();
  cmd->add_option("--shard", a->shard,
                  "K/N (K 0-based): grow only trees [floor(T K / N), floor(T (K + 1) / N)) and write them as a model "
                  "shard; handforge model merge joins the N shards into the file one run writes, byte for byte "
                  "(docs/distributed.md)");
  cmd->add_option("--augment-inplane", a->augment_deg,
                  "holistic / patch / lrf: with --augment-copies K, follow every training frame with K copies rotated "
                  "about the camera's optical axis by angles uniform in [-DEG, DEG] (the thesis' ICVL protocol; the "
                  "joints rotate with the image), drawn from (--seed, frame, copy) (default 0: off)");
  cmd->add_option("--augment-copies", a->augment_copies,
                  "holistic / patch / lrf: rotated copies per training frame for --augment-inplane, 0..64 (default 0)");
  cmd->add_option("--max-memory", a->max_memory,
                  "holistic / patch / lrf: refuse, before reading any image, a run whose estimated memory exceeds this size (8G, 512M; default: "
                  "the machine's available memory, MemAvailable); the message names the --frames (or --pixels) that fits");
  cmd->add_option("--out", a->out, "Model file to write (atomically)")->required();
  cmd->add_option("--validate", a->validate,
                  "Held-out dataset (same --depth): print the mean and mean-max joint error (pose kinds) or the pixel accuracy "
                  "(segmentation) on it after training");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary");
  cmd->callback([a] { run(*a); });
});

}  // namespace
}  // namespace handforge::apps
