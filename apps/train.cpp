// handforge train: grows a forest estimator (or the mean-pose reference) from a native dataset
// and writes it as one model file (estimator/model_file/); optionally reports held-out errors.
// This file is the command line; apps/train_kinds.cpp trains each kind.
#include <cstdio>
#include <iostream>

#include "apps/refinement_options.h"
#include "apps/train_kinds.h"
#include "apps/verb.h"
#include "core/error.h"
#include "core/memory.h"
#include "core/shard.h"
#include "estimator/training/heldout_error.h"

namespace handforge::apps {
namespace {

using namespace handforge::estimator;

// The kinds each kind-specific option applies to: given to another kind, it is refused rather
// than ignored. Options absent here (--data, --depth, --frames, --threads, --seed, --out,
// --validate, --quiet) apply to every kind.
struct OptionKinds {
  std::vector<std::string> options, kinds;
};

const std::vector<OptionKinds>& option_kinds() {
  static const std::vector<OptionKinds> table = {
      {{"--trees", "--depth-max", "--features", "--thresholds", "--min-leaf", "--node-reservoir", "--samples", "--radius"},
       {"holistic", "patch", "lrf", "hsf", "str", "segmentation"}},
      {{"--pixels"}, {"patch", "str", "segmentation"}},
      {{"--modes"}, {"holistic", "patch", "str"}},
      {{"--leaf-bandwidth"}, {"holistic", "patch", "lrf", "hsf", "str"}},
      {{"--vote-bandwidth"}, {"holistic", "patch", "lrf", "str"}},
      {{"--vote-radius", "--stride"}, {"patch", "str"}},
      {{"--objective"}, {"patch"}},
      {{"--topology", "--topology-seed", "--topology-points", "--parts", "--min-gain", "--error-depth",
        "--no-error-regressor", "--all-frames-every-stage", "--refine-parts"},
       {"lrf"}},
      {{"--jitters", "--hso-samples", "--hso-hypotheses", "--rotation-clusters"}, {"hsf"}},
      {{"--real", "--pairs", "--posedb", "--tss-probability", "--t-alpha", "--t-beta", "--omega", "--no-unsupervised",
        "--labelled-share-votes", "--real-weight", "--gmm-components", "--confident-distance", "--reject-sigma",
        "--bone-tolerance"},
       {"str"}},
      // hsf's 12 node forests train in one run.
      {{"--shard"}, {"holistic", "patch", "lrf", "segmentation", "str"}},
      {{"--augment-inplane", "--augment-copies"}, {"holistic", "patch", "lrf"}},
      // The trainers whose memory is estimated from the crops (estimator/training/memory_estimate.h).
      {{"--max-memory"}, {"holistic", "patch", "lrf", "hsf", "segmentation"}},
  };
  return table;
}

void check_options_apply(const CLI::App& cmd, const std::string& kind) {
  for (const auto& [options, kinds] : option_kinds())
    for (const auto& option : options)
      if (cmd.count(option) > 0 && std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
        throw Error(option + " applies to --kind " + or_list(kinds) + ", not " + kind);
}

std::string held_out_text(const TrainedModel& m, const TrainingFrames& held_out) {
  return m.pose ? brief(heldout_error(*m.pose, held_out)) : brief(segmentation_accuracy(*m.segmenter, held_out));
}

void run(const TrainArgs& a) {
  if (!a.shard.empty() && !a.validate.empty())
    throw Error("--validate needs the whole model, not a --shard: validate the merged model with handforge eval");
  TrainingFrameOptions fo;
  fo.depth = parse_depth_source(a.depth);
  fo.max_frames = a.frames;
  fo.progress = !a.quiet;
  fo.augment = {a.augment_deg, a.augment_copies, a.seed};
  if (!a.max_memory.empty()) parse_memory_size(a.max_memory, "--max-memory");
  fo.validate();
  // Options are validated before any frame is read, so a typo fails at once.
  const TrainedModel model = train_kind(a, fo);
  if (!a.quiet)
    std::printf("wrote %s%s\n", a.out.c_str(),
                a.shard.empty() ? "" : (" (model shard " + parse_shard(a.shard).text() +
                                        ": join the shards with handforge model merge)").c_str());
  if (!a.validate.empty()) {
    TrainingFrameOptions vo;
    vo.depth = fo.depth;
    const TrainingFrames held_out(a.validate, vo);
    std::printf("held-out %s (%s depth): %s\n", a.validate.c_str(), a.depth.c_str(), held_out_text(model, held_out).c_str());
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
      "(handforge pair); with --posedb its joints are refined by the pose database (eq. 5.10-5.15; handforge model refine fits that to a trained model). The same --seed gives the same model bytes at any --threads.");
  cmd->add_option("--kind,--method", a->kind, or_list(train_kinds()))->required()->check(CLI::IsMember(train_kinds()));
  cmd->add_option("--data,--synthetic", a->data, "Training dataset folder (native format); str: the synthetic frames S")->required();
  cmd->add_option("--real", a->real,
                  "str: native dataset of real frames, depth only (dataset import); those no pair names are the "
                  "unlabelled R_u, segmented from depth (the blob of eval --segment blob)");
  cmd->add_option("--pairs", a->pairs,
                  "str: the folder handforge pair wrote from annotations of --real frames (PAIRS/real, PAIRS/synthetic, "
                  "PAIRS/pairs.jsonl): the labelled real frames R_l and their synthetic twins, paired patch by patch (eq. 5.2); "
                  "without it no real frame is labelled (every --real frame is R_u)");
  cmd->add_option("--posedb", a->posedb,
                  "str: pose database (handforge posedb build) whose per-viewpoint GMMs refine the joints and reject "
                  "impossible ones (eq. 5.10-5.15); without it the densest vote mode is the estimate");
  cmd->add_option("--tss-probability", a->tss_probability, "str: chance that a node learns Q_tss instead of Q_apj (eq. 5.3; default 0.5)");
  cmd->add_option("--t-alpha", a->t_alpha, "str: viewpoint margin below which a node classifies viewpoints (eq. 5.8; default 0.5)");
  cmd->add_option("--t-beta", a->t_beta, "str: part margin below which a node classifies parts (eq. 5.9; default 0.5)");
  cmd->add_option("--omega", a->omega, "str: exponent w of the transductive term in Q_tss = Q_t^w Q_u (eq. 5.3; default 1)");
  cmd->add_flag("--no-unsupervised", a->no_unsupervised, "str: Q_u fixed to 1 (transductive term only; the ablation of Fig. 5.5)");
  cmd->add_flag("--labelled-share-votes", a->labelled_share_votes,
                "str: weight each leaf's votes by the share of labelled patches in the leaf, so leaves of mostly unlabelled "
                "real patches vote weakly (not in the thesis, whose leaves vote by their labelled patches alone; default off)");
  cmd->add_option("--real-weight", a->real_weight,
                  "str: weight of a labelled real patch (a --pairs frame) against a synthetic one in Q_a, Q_p, Q_j and the leaves, "
                  "so that a few labelled real frames are not outvoted by many synthetic ones (not in the thesis; "
                  "default 1; docs/reproduction/str.md uses 10)");
  add_refinement_options(*cmd, a->refinement, "str, with --posedb: ");
  cmd->add_option("--depth", a->depth, "Train on clean depth (files.depth) or noisy depth (files.depth_noisy)")
      ->check(CLI::IsMember({"clean", "noisy"}))
      ->capture_default_str();
  cmd->add_option("--frames", a->frames, "Use the first N frames of the dataset (0 = all)")->capture_default_str();
  cmd->add_option("--trees", a->trees, "Trees T (" + per_kind_defaults(ForestSetting::kTrees) + "; hsf: per node)");
  cmd->add_option("--depth-max", a->max_depth, "Maximum tree depth, root = 0; lrf: split layers per stage (" + per_kind_defaults(ForestSetting::kMaxDepth) + ")");
  cmd->add_option("--features", a->features, "Candidate features per node (" + per_kind_defaults(ForestSetting::kFeatures) + ")");
  cmd->add_option("--thresholds", a->thresholds, "Candidate thresholds per feature (" + per_kind_defaults(ForestSetting::kThresholds) + ")");
  cmd->add_option("--min-leaf", a->min_leaf, "Fewest training samples in a child of a split (" + per_kind_defaults(ForestSetting::kMinLeaf) + ")");
  cmd->add_option("--samples", a->samples,
                  "Training samples (lrf: frames) per tree, a reservoir sample of all samples (thesis §5.4.2.1); 0 = all (default 0)");
  cmd->add_option("--node-reservoir", a->node_reservoir,
                  "Samples a node's split search evaluates at most (reservoir; all samples are still partitioned); "
                  "0 = all (default 20000; lrf 5000)");
  cmd->add_option("--pixels", a->pixels, "patch / str / segmentation: pixels (str: patches) sampled per training frame (default: patch 100, str 100, segmentation 200)");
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
  cmd->add_option("--rotation-clusters", a->rotation_clusters,
                  "hsf: K >= 2 quantises the frames' global rotations into K clusters (k-means on the wrist's "
                  "quaternions), trains a rotation classifier and one set of hsf forests per cluster, and writes an "
                  "hsf-rotation model (thesis §7.7.2, Fig. 7.11; docs/reproduction/hso.md section 5); each cluster "
                  "needs >= 10 frames. 1..256, default 1: a plain hsf model");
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
                  "holistic / patch / lrf / hsf / segmentation: refuse, before reading any image, a run whose estimated memory exceeds this size (8G, 512M; default: "
                  "the machine's available memory, MemAvailable); the message names the --frames (or --pixels) that fits");
  cmd->add_option("--out", a->out, "Model file to write (atomically)")->required();
  cmd->add_option("--validate", a->validate,
                  "Held-out dataset (same --depth): print the mean and mean-max joint error (pose kinds) or the pixel accuracy "
                  "(segmentation) on it after training");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary");
  cmd->callback([a, cmd] {
    check_options_apply(*cmd, a->kind);
    run(*a);
  });
});

}  // namespace
}  // namespace handforge::apps
