// The per-kind half of `handforge train` (apps/train_kinds.h).
#include "apps/train_kinds.h"

#include <cstdio>
#include <functional>
#include <map>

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
#include "estimator/rotation/rotation_clustered_hsf.h"
#include "estimator/str/str_forest.h"
#include "estimator/training/memory_estimate.h"

namespace handforge::apps {
namespace {

using namespace handforge::estimator;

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
TrainingFootprint admit(const TrainingFrames& frames, const FrameCost& cost, const SearchCost& search,
                        const TrainArgs& a, const std::string& samples_option = "") {
  const TrainingFootprint f = training_footprint(frames, cost, search);
  const auto available = available_memory_bytes();
  const std::optional<uint64_t> limit =
      a.max_memory.empty() ? available : std::optional<uint64_t>(parse_memory_size(a.max_memory, "--max-memory"));
  if (!limit || f.bytes() <= *limit) return f;
  const size_t copies = 1 + static_cast<size_t>(a.augment_copies);
  const size_t fit = f.frames_within(*limit) / copies;
  throw Error("training on " + std::to_string(f.frames) + " frames needs about " + memory_text(f.bytes()) + " (" +
              fixed_text(f.bytes_per_frame() / 1e3, 1) + " KB a frame, " + (cost.whole_frame ? "depth" : "hand") + " crops " + fixed_text(f.crop_bytes / 1e3, 1) +
              " KB), more than " + (a.max_memory.empty() ? "the available " : "--max-memory ") + memory_text(*limit) +
              (fit ? "; bound it with --frames " + std::to_string(fit) : "; not even the fixed part fits") +
              (samples_option.empty() || f.samples_within(*limit) == 0
                   ? std::string()
                   : " or " + samples_option + " " + std::to_string(f.samples_within(*limit))));
}

SearchCost searches(const ForestOptions& f) { return {f.threads, f.tree.node_reservoir}; }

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
TrainedModel train_str_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  if (a.real.empty())
    throw Error("--kind str needs --real DIR (the real frames; --pairs PAIRS, the folder handforge pair wrote, labels some of them)");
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
  o.forest.labelled_share_votes = a.labelled_share_votes;
  if (a.real_weight) o.data.real_weight = *a.real_weight;
  o.data.synthetic_depth = fo.depth;
  o.data.synthetic_frames = fo.max_frames;
  o.data.progress = fo.progress;
  o.posedb = a.posedb;
  if (a.posedb.empty() && !(a.refinement == RefinementOptions{}))
    throw Error("--gmm-components, --confident-distance, --reject-sigma and --bone-tolerance set the refinement: they need --posedb");
  o.refinement = a.refinement;
  o.validate();
  StrSummary s;
  auto m = train_str(a.data, a.real, a.pairs, o, &s);
  save(*m, m->kind(), o.forest.forest.shard, o.forest.forest.trees, a.out);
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
  return {std::move(m), nullptr};
}


TrainedModel train_segmentation_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  SegmentationTrainingOptions o;
  apply(a, o.forest);
  if (a.pixels) o.pixels_per_frame = *a.pixels;
  o.validate();
  SegmentationTrainingSummary s;
  const TrainingFrames frames(a.data, fo);
  const int grown = static_cast<int>(o.forest.shard.end(o.forest.trees) - o.forest.shard.first(o.forest.trees));
  const TrainingFootprint estimate =
      admit(frames, segmentation_frame_cost(o.pixels_per_frame, grown), searches(o.forest), a, "--pixels");
  auto m = train_segmentation(frames, o, &s);
  save(*m, "segmentation", o.forest.shard, o.forest.trees, a.out);
  if (!a.quiet) print_forest("segmentation forest", s.forest, s.read_seconds, s.frames, s.skipped, memory_note(estimate));
  return {nullptr, std::move(m)};
}

TrainedModel train_holistic_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  HolisticOptions o;
  apply(a, o.forest);
  if (a.leaf_bandwidth) o.leaf.mean_shift.bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
  if (a.modes) o.leaf.mean_shift.max_modes = *a.modes;
  if (a.vote_bandwidth) o.votes.mean_shift.bandwidth_m = static_cast<float>(*a.vote_bandwidth);
  o.validate();
  HolisticSummary s;
  const TrainingFrames frames(a.data, fo);
  const int grown = static_cast<int>(o.forest.shard.end(o.forest.trees) - o.forest.shard.first(o.forest.trees));
  const TrainingFootprint estimate = admit(frames, holistic_frame_cost(grown), searches(o.forest), a);
  auto m = train_holistic(frames, o, &s);
  save(*m, m->kind(), o.forest.shard, o.forest.trees, a.out);
  if (!a.quiet) print_forest("holistic forest", s.forest, s.read_seconds, s.frames, s.skipped, memory_note(estimate));
  return {std::move(m), nullptr};
}

TrainedModel train_patch_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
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
  const TrainingFootprint estimate = admit(frames, patch_frame_cost(o.pixels_per_frame, in_flight), searches(o.forest), a, "--pixels");
  auto m = train_patch(frames, o, &s);
  save(*m, m->kind(), o.forest.shard, o.forest.trees, a.out);
  if (!a.quiet) print_forest("patch forest", s.forest, s.read_seconds, s.frames, s.skipped, memory_note(estimate));
  return {std::move(m), nullptr};
}

LrfOptions lrf_options(const TrainArgs& a) {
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
  return o;
}

TrainedModel train_lrf_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  const LrfOptions o = lrf_options(a);
  LrfSummary s;
  const TrainingFrames frames(a.data, fo);
  const int grown = static_cast<int>(o.shard.end(o.trees) - o.shard.first(o.trees));
  const TrainingFootprint estimate =
      admit(frames, lrf_frame_cost(static_cast<int>(part_names(o.parts).size()), grown), {o.threads, o.node_reservoir}, a);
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
  return {std::move(m), nullptr};
}

TrainedModel train_rotation_hsf_kind(const TrainArgs& a, const TrainingFrames& frames, const HsfOptions& o,
                                     const TrainingFootprint& estimate) {
  RotationHsfSummary s;
  auto m = train_rotation_hsf(frames, o, a.rotation_clusters, &s);
  m->save(a.out);
  if (!a.quiet) {
    std::string sizes;
    for (size_t f : s.cluster_frames) sizes += (sizes.empty() ? "" : " ") + std::to_string(f);
    std::printf("trained %d rotation clusters (frames per cluster: %s), a rotation classifier of %d trees (%llu leaves) "
                "and 12 hsf nodes x %d trees per cluster (%llu nodes, %llu leaves in all), from %zu frames%s; read %s, "
                "grown %s on %d threads, %s\n",
                a.rotation_clusters, sizes.c_str(), s.classifier.trees, static_cast<unsigned long long>(s.classifier.leaves),
                s.forests.trees, static_cast<unsigned long long>(s.forests.nodes),
                static_cast<unsigned long long>(s.forests.leaves), s.forests.frames,
                s.forests.skipped ? (" (" + std::to_string(s.forests.skipped) + " without hand pixels skipped)").c_str() : "",
                format_duration(s.forests.read_seconds).c_str(),
                format_duration(s.forests.train_seconds + s.classifier.seconds).c_str(), s.forests.threads,
                memory_note(estimate).c_str());
  }
  return {std::move(m), nullptr};
}

TrainedModel train_hsf_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  HsfOptions o;
  apply(a, o.forest);
  apply(a, o.wrist_forest);
  if (a.leaf_bandwidth) o.leaf.mean_shift.bandwidth_m = static_cast<float>(*a.leaf_bandwidth);
  if (a.jitters) o.jitters = *a.jitters;
  if (a.hso_samples) o.search.samples = *a.hso_samples;
  if (a.hso_hypotheses) o.search.hypotheses = *a.hso_hypotheses;
  o.validate();
  const TrainingFrames frames(a.data, fo);
  // Rotation clusters hold the same frames, split among the clusters (plus a copy of each frame's
  // pose record and the classifier, a few KB a frame): the plain hsf's estimate bounds them too.
  const TrainingFootprint estimate = admit(frames, hsf_frame_cost(o), hsf_search_cost(o), a);
  if (a.rotation_clusters != 1) return train_rotation_hsf_kind(a, frames, o, estimate);
  HsfSummary s;
  auto m = train_hsf(frames, o, &s);
  m->save(a.out);
  if (!a.quiet)
    std::printf("trained hierarchical sampling forests: 12 nodes x %d trees, %llu nodes, %llu leaves, max depth %u, from "
                "%zu frames%s (%llu samples); read %s, grown %s on %d threads, %s\n",
                s.trees, static_cast<unsigned long long>(s.nodes), static_cast<unsigned long long>(s.leaves),
                s.max_depth, s.frames,
                s.skipped ? (" (" + std::to_string(s.skipped) + " without hand pixels skipped)").c_str() : "",
                static_cast<unsigned long long>(s.samples), format_duration(s.read_seconds).c_str(),
                format_duration(s.train_seconds).c_str(), s.threads, memory_note(estimate).c_str());
  return {std::move(m), nullptr};
}

TrainedModel train_mean_pose_kind(const TrainArgs& a, const TrainingFrameOptions& fo) {
  MeanPoseSummary s;
  auto m = train_mean_pose(TrainingFrames(a.data, fo), &s);
  m->save(a.out);
  if (!a.quiet)
    std::printf("mean pose of %zu frames (%s), %s\n", s.frames, format_duration(s.seconds).c_str(),
                memory_note(std::nullopt).c_str());
  return {std::move(m), nullptr};
}

using KindTrainer = std::function<TrainedModel(const TrainArgs&, const TrainingFrameOptions&)>;

const std::vector<std::pair<std::string, KindTrainer>>& kind_trainers() {
  static const std::vector<std::pair<std::string, KindTrainer>> trainers = {
      {"holistic", train_holistic_kind}, {"patch", train_patch_kind}, {"lrf", train_lrf_kind},
      {"hsf", train_hsf_kind},           {"str", train_str_kind},     {"segmentation", train_segmentation_kind},
      {"mean-pose", train_mean_pose_kind}};
  return trainers;
}

// The forest options of every kind that has trees, LRF's mapped onto the same fields.
std::vector<std::pair<std::string, ForestOptions>> default_forests() {
  const LrfOptions lrf;
  ForestOptions l;
  l.trees = lrf.trees;
  l.tree.max_depth = lrf.max_stage_depth;
  l.tree.search.candidate_features = lrf.search.candidate_features;
  l.tree.search.candidate_thresholds = lrf.search.candidate_thresholds;
  l.tree.min_samples_leaf = lrf.min_samples_leaf;
  return {{"holistic", HolisticOptions{}.forest},
          {"patch", PatchOptions{}.forest},
          {"lrf", l},
          {"hsf", HsfOptions{}.forest},
          {"hsf wrist nodes", HsfOptions{}.wrist_forest},
          {"str", StrOptions{}.forest.forest},
          {"segmentation", SegmentationTrainingOptions{}.forest}};
}

int setting_of(const ForestOptions& f, ForestSetting setting) {
  switch (setting) {
    case ForestSetting::kTrees: return f.trees;
    case ForestSetting::kMaxDepth: return f.tree.max_depth;
    case ForestSetting::kFeatures: return f.tree.search.candidate_features;
    case ForestSetting::kThresholds: return f.tree.search.candidate_thresholds;
    case ForestSetting::kMinLeaf: return f.tree.min_samples_leaf;
  }
  return 0;
}

}  // namespace

const std::vector<std::string>& train_kinds() {
  static const std::vector<std::string> kinds = [] {
    std::vector<std::string> k;
    for (const auto& [name, trainer] : kind_trainers()) k.push_back(name);
    return k;
  }();
  return kinds;
}

TrainedModel train_kind(const TrainArgs& a, const TrainingFrameOptions& frames) {
  for (const auto& [name, trainer] : kind_trainers())
    if (name == a.kind) return trainer(a, frames);
  throw Error("--kind " + a.kind + ": expected " + or_list(train_kinds()));
}

std::string or_list(const std::vector<std::string>& words) {
  std::string text;
  for (size_t i = 0; i < words.size(); ++i)
    text += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return text;
}

std::string per_kind_defaults(ForestSetting setting) {
  std::string text;
  for (const auto& [kind, forest] : default_forests())
    text += (text.empty() ? "" : ", ") + kind + " " + std::to_string(setting_of(forest, setting));
  return "default: " + text;
}

}  // namespace handforge::apps
