#pragma once
// `handforge annotate fit`: annotates the frames of a native dataset (a real capture imported with
// `handforge dataset import`, or any generated one) from a person's clicks (or from given 3D joints,
// IK mode), optionally tracking through sequences (docs/design.md §7 step 6).
//
// Order of work:
//   1. Inputs are checked before anything is fitted: clicks naming unknown frames, clicks outside
//      the image, a joints file naming unknown frames, a pose database built for another skeleton
//      are refused with one line naming the file (and line).
//   2. The subject's shape (thesis §4.1.1 step 2): fitted by IK to the visible clicks of the
//      starting frame (`starting_frame`), or by default jointly to the `shape_frames` clicked frames
//      with the most visible clicks (the earliest on ties; fit_shape_to_frames: one frame's click
//      and depth noise would bias the bones), or to the given joints of the first frames in joints
//      mode. The pose database's scale is then fixed to subject / database hand length.
//   3. Frames. Without tracking: every frame with clicks (or joints), independently. With tracking:
//      each sequence (the dataset's `sequence` ids; frames without one form a single sequence in
//      file order) holding at least one clicked frame is fitted from its first clicked frame to its
//      end, each frame seeded by the previous frame's fit plus its own clicks' NN matches, then
//      backwards from there to the sequence's start. Two-way (the default): the frames between two
//      clicked frames are also tracked backwards from the later one, so each has two fits, one per
//      direction. They are blended (track_merge, the default): the pose a fraction f / (f + b) of
//      the way from the forward fit to the backward one, f and b the frames to each track's clicked
//      frame, with its energy, flags and labels evaluated at that pose; or the fit of the nearer
//      track is kept. Where the two fits disagree by more than max_track_disagreement_mm (mean joint
//      distance) the frame is flagged "tracks-disagree": a drifted track rarely drifts the same way
//      from both ends, while the fit energy of a drifted fit on noisy depth is often no higher than
//      a good one's. Frames whose energy or click
//      residual is high are flagged too (annotation_record.h), for a person to correct.
//   4. Output: OUT (JSONL, one annotation_record.h line per fitted frame, in frame order) and the
//      transferred part labels as 8-bit PNGs in OUT's folder: <stem>.labels/<id>.png (the dataset
//      itself is left untouched, so read-only captures and shared datasets can be annotated).
// Resumable: each fitted frame's labels are written atomically, then its record is appended to
// OUT.partial (core/resume_journal.h; the record is the completion marker); a run on the same inputs and options continues
// after the last complete record, an interrupted run's changed inputs start over. OUT is written
// atomically at the end. The bytes depend on inputs and seed only, at any thread count.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "annotator/track/frame_annotator.h"
#include "annotator/track/subject_shape.h"

namespace handforge::annotator {

struct AnnotateRunOptions {
  std::string data;        // native dataset folder
  std::string clicks;      // clicks file (click_file.h); required unless joints is set
  std::string posedb;      // pose database file (`handforge posedb build`); required with clicks
  std::string out;         // annotations file, e.g. out/annotations.jsonl
  // IK mode: "dataset" = each frame's own joints (imported labels), or a JSONL file, one line per
  // frame: {"frame": "00000042", "joints_m": {"wrist": [x, y, z], ...}} (or "joints_m": [[x, y, z] |
  // null x 21]; m, camera frame; the observed-joints form of generator/posedb/joints_file.h).
  std::string joints;
  bool track = false;
  std::optional<std::string> starting_frame;  // frame id for the shape (step 2 above)
  int shape_frames = kDefaultShapeFrames;     // frames the shape is fitted to without starting_frame, >= 1
  std::string side = "auto";  // right | left | auto (the dataset's recorded side, else right)
  bool noisy = true;          // fit the noisy depth where a frame has one (synthetic tests: the sensor's view)
  std::string model;          // hand model file ("" = the default hand)
  // Render the PSO's hypotheses with `model` itself rather than the bundled fitting mesh (used for
  // the default hand only, render::load_fitting_model).
  bool full_mesh_fit = false;
  int threads = 0;            // 0 = all cores
  uint64_t seed = 1;          // the swarm's seed
  bool progress = true;
  const std::atomic<bool>* cancel = nullptr;  // stop after the current frame
  AnnotateOptions annotate;
  // Replace annotate.clicks.centre_offset_m by the offsets measured on the model
  // (click/centre_offset.h); false keeps the given ones.
  bool measure_centre_offsets = true;
  // Tracking: the temporal term's weight (pose_fitter.h, per mm of joint motion) for tracked runs.
  double temporal_weight = 0.05;
  // Tracking: the swarm of the frames without clicks of their own (annotate.tracked_*), smaller than
  // the clicked frames' 64 x 30: seeded by the previous fit, a track needs less search, and the
  // two tracks' blend averages out their jitter (study B, docs/annotator.md: 7.64 mm at 4.7
  // frames/s against 7.94 mm at 1.5 with 64 x 30).
  int track_particles = 32, track_generations = 15;
  // Tracking: also track backwards between clicked frames (step 3 above); false = one track.
  bool two_way = true;
  // Tracking, two-way: a frame both tracks reached is annotated with "blend" (the two poses blended
  // by the nearness of each track's clicked frame, then re-evaluated) or "nearer" (the fit of the
  // track whose clicked frame is nearer). Not part of the resume identity: merging happens at the end.
  std::string track_merge = "blend";
  double max_track_disagreement_mm = 10.0;  // flag where the two tracks' fits differ more, mm

  void validate() const;  // throws Error naming the option (--data, --clicks, ...)
};

struct AnnotateSummary {
  std::string out;
  std::string labels_dir;        // where the label PNGs went ("" when labels are off)
  uint64_t dataset_frames = 0;
  uint64_t clicked_frames = 0;   // frames with clicks (or joints)
  uint64_t fitted = 0;           // records in OUT
  uint64_t tracked = 0;          // of which fitted without clicks of their own
  uint64_t flagged = 0;          // with a review flag
  uint64_t resumed = 0;          // records kept from an interrupted run
  uint64_t skipped = 0;          // frames that could not be fitted (see skip_reasons)
  std::vector<std::string> skip_reasons;  // "00000003: ..." (at most 20)
  std::vector<std::string> warnings;      // clicks demoted to occluded, ...
  std::string starting_frame;  // the frame ids the shape was fitted to, comma-separated
  render::HandShape shape;       // the subject's shape used
  double mean_energy = 0.0;
  double seconds = 0.0;
  // Fits computed per second of fitting, and frames annotated per second: tracking fits the frames
  // between two clicked frames twice (two-way), so frames/s = fits/s x frames / fits.
  double fits_per_second = 0.0;
  double frames_per_second = 0.0;
  bool complete = false;         // OUT written
  std::string stopped;           // "interrupted" when cancelled
  std::string brief_report() const;  // a few lines for people
};

AnnotateSummary annotate_dataset(const AnnotateRunOptions& options);

// "<dir>/<stem>.labels" for an annotations file "<dir>/<stem>.jsonl" (any extension).
std::string labels_dir_for(const std::string& annotations_path);

}  // namespace handforge::annotator
