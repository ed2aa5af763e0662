// handforge annotate fit: annotate a dataset's frames from clicks (or 3D joints), optionally tracking.
#include <iostream>

#include "annotator/track/annotate_dataset.h"
#include "apps/cancel_on_interrupt.h"
#include "apps/segment_model_option.h"
#include "apps/verb.h"
#include "core/error.h"

namespace handforge::apps {
namespace {

using namespace handforge::annotator;

struct FitArgs {
  AnnotateRunOptions options;
  std::string starting_frame, segment_model;
  bool quiet = false, clean = false, no_labels = false, forward_only = false;
};

const Verb annotate_fit_verb("annotate fit", [](CLI::App& annotate) {
  auto a = std::make_shared<FitArgs>();
  AnnotateRunOptions& o = a->options;
  AnnotateOptions& f = o.annotate;
  auto* cmd = annotate.add_subcommand(
      "fit",
      "Fit the hand model to a dataset's frames from a person's clicks (thesis §4.1.1): visible clicks -> 3D "
      "joints (depth under the click), nearest pose in the database over those joints (ties broken by the "
      "occluded clicks' 2D positions), segmentation with a wrist cut, PSO refinement (golden energy + click "
      "residuals + limit / collision penalties), label transfer. --track carries fits through each sequence so "
      "only some frames need clicks; frames with high energy or click residual are flagged. Writes OUT (JSONL, "
      "one record per fitted frame: 21 joints xyz + uvd, pose, shape, energy terms, flags) and the part-label "
      "maps as <OUT stem>.labels/<id>.png beside it; the dataset is not modified. Resumable (run the same "
      "command again after an interruption); atomic. docs/annotator.md.");
  cmd->add_option("--data", o.data, "Native dataset (e.g. a capture imported with 'handforge dataset import')")
      ->required();
  cmd->add_option("--clicks", o.clicks,
                  "Clicks file: JSONL, one line per frame {\"frame\": id, \"clicks\": [{\"joint\": name|index, \"u\": "
                  "px, \"v\": px, \"visible\": bool}, ...]}");
  cmd->add_option("--posedb", o.posedb, "Pose database ('handforge posedb build'); needed with --clicks");
  cmd->add_option("--out", o.out, "Annotations file to write (JSONL)")->required();
  cmd->add_flag("--track", o.track,
                "Track through each sequence: every frame from the first clicked one is fitted, seeded by its "
                "predecessor's fit (then backwards to the sequence start); the frames between two clicked frames are "
                "also tracked backwards from the later one, the two fits merged (--track-merge) and the frame flagged where "
                "they disagree");
  cmd->add_flag("--forward-only", a->forward_only,
                "Tracking: one track per sequence, no backward tracks between clicked frames (half the fits)");
  cmd->add_option("--track-merge", o.track_merge,
                  "Tracking: how a frame's forward and backward fits are merged: 'blend' (the poses blended by the "
                  "nearness of each track's clicked frame, then its energy, flags and labels evaluated there) or "
                  "'nearer' (the fit from the nearer clicked frame)")
      ->default_val(o.track_merge);
  cmd->add_option("--max-track-disagreement", o.max_track_disagreement_mm,
                  "Tracking: flag frames whose forward and backward fits differ by more than this mean joint "
                  "distance, mm")
      ->default_val(o.max_track_disagreement_mm);
  cmd->add_option("--starting-frame", a->starting_frame,
                  "Frame id whose visible clicks (or joints) measure the subject's hand shape (thesis §4.1.1 step "
                  "2); default: the --shape-frames clicked frames with the most visible clicks, fitted together");
  cmd->add_option("--shape-frames", o.shape_frames,
                  "Without --starting-frame: fit the hand shape jointly to this many clicked frames (those with the "
                  "most visible clicks; 1 = the thesis' single starting frame)")
      ->default_val(o.shape_frames);
  cmd->add_option("--from-joints", o.joints,
                  "IK mode instead of clicks: 'dataset' (each frame's own joints, e.g. imported labels) or a JSONL "
                  "file, one line per frame {\"frame\": id, \"joints_m\": {\"wrist\": [x, y, z], ...}} (m, camera "
                  "frame; or an array of 21 [x, y, z] | null)");
  cmd->add_option("--side", o.side, "Side of the hand: right, left, or auto (the dataset's recorded side, else right)")
      ->default_val("auto");
  cmd->add_option("--model", o.model, "Hand model file (default: the bundled default hand)");
  cmd->add_flag("--full-mesh-fit", o.full_mesh_fit,
                "Render the PSO's hypotheses with the full default mesh (23K triangles) instead of the bundled "
                "fitting mesh (8.4K, depth within 0.4 mm of it at 95% of the pixels, ~2x faster fits); models given with --model are always used as they are");
  cmd->add_option("--threads", o.threads, "Worker threads, 0 = all cores (results do not depend on it)")->default_val(0);
  cmd->add_option("--seed", o.seed, "Seed of the particle swarm")->default_val(1);
  cmd->add_option("--particles", f.fit.swarm.particles, "PSO particles (clicked frames; tracked ones: --track-particles)")->default_val(64);
  cmd->add_option("--generations", f.fit.swarm.generations, "PSO generations (clicked frames)")->default_val(30);
  cmd->add_option("--track-particles", o.track_particles,
                  "Tracking: PSO particles for the frames without clicks of their own (--particles is for the "
                  "clicked frames)")
      ->default_val(o.track_particles);
  cmd->add_option("--track-generations", o.track_generations,
                  "Tracking: PSO generations for the frames without clicks of their own")
      ->default_val(o.track_generations);
  cmd->add_option("--nn-seeds", f.nn_seeds, "Best pose database matches seeding the swarm, 1..64")->default_val(4);
  cmd->add_option("--temporal-weight", o.temporal_weight,
                  "Tracking: weight of the temporal term (per mm of mean joint motion from the previous fit)")
      ->default_val(o.temporal_weight);
  cmd->add_option("--max-energy", f.max_energy, "Flag frames whose total fit energy exceeds this")
      ->default_val(f.max_energy);
  cmd->add_option("--max-depth-energy", f.max_depth_energy,
                  "Flag frames whose depth term (mean clamped depth error, mm per observed pixel) exceeds this")
      ->default_val(f.max_depth_energy);
  cmd->add_option("--max-click-mm", f.max_click3d_mm, "Flag frames whose fit is farther from the visible clicks, mm")
      ->default_val(f.max_click3d_mm);
  cmd->add_option("--max-click-px", f.max_click2d_px, "Flag frames whose fit is farther from the occluded clicks, px")
      ->default_val(f.max_click2d_px);
  cmd->add_option("--segment-model", a->segment_model,
                  "Segmentation forest ('handforge train --kind segmentation') applied before the blob and its wrist cut: "
                  "pixels it calls non-hand are removed first (scenes where the hand touches other objects)");
  cmd->add_flag("--no-labels", a->no_labels, "Do not render and transfer part-label maps");
  cmd->add_flag("--clean", a->clean, "Fit the clean depth even where a frame has a noisy one (synthetic datasets)");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary");
  cmd->callback([a] {
    AnnotateRunOptions& o = a->options;
    if (!a->starting_frame.empty()) o.starting_frame = a->starting_frame;
    o.noisy = !a->clean;
    o.two_way = !a->forward_only;
    if (!a->segment_model.empty()) use_segment_model(a->segment_model, o.annotate.foreground, o.annotate.foreground_name);
    o.annotate.labels = !a->no_labels;
    o.progress = !a->quiet;
    const AnnotateSummary s = [&] {
      const CancelOnInterrupt interrupt;
      o.cancel = interrupt.flag();
      return annotate_dataset(o);
    }();
    if (!s.stopped.empty())
      throw Error(o.out + ": interrupted; run the same command again to resume");
    if (a->quiet) return;
    for (const auto& w : s.warnings) std::cerr << "warning: " << w << "\n";
    std::cout << s.brief_report() << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
