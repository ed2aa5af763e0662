#include "annotator/track/annotate_dataset.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "annotator/click/centre_offset.h"
#include "annotator/click/click_file.h"
#include "annotator/track/subject_shape.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_lines.h"
#include "core/progress.h"
#include "core/resume_journal.h"
#include "generator/dataset/dataset_index.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/posedb/joints_file.h"
#include "generator/posedb/pose_database_file.h"
#include "render/hand/default_model.h"
#include "render/hand/pose_io.h"
#include "render/image/image_io.h"

namespace handforge::annotator {

namespace fs = std::filesystem;
using nlohmann::json;
using JointTargets = std::array<std::optional<Eigen::Vector3d>, render::kJointCount>;

namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One line of the joints file of IK mode (AnnotateRunOptions::joints): its frame id and joints.
std::pair<std::string, JointTargets> joints_line(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("frame") || !j.contains("joints_m"))
    throw Error(where + ": expected {\"frame\": id, \"joints_m\": {name: [x, y, z], ...} or [[x, y, z] | null x 21]}");
  std::string frame;
  if (j["frame"].is_number_unsigned()) frame = generator::frame_id(j["frame"].get<uint64_t>());
  else if (j["frame"].is_string()) frame = j["frame"].get<std::string>();
  else throw Error(where + ": frame " + j["frame"].dump() + ": expected a frame id string or index");
  // The joints part is the posedb query's observed-joints form (generator/posedb/joints_file.h).
  json joints = j;
  joints.erase("frame");
  const generator::ObservedJoints observed = generator::observed_joints_from_json(joints, where);
  JointTargets t;
  for (int k = 0; k < render::kJointCount; ++k)
    if (observed.mask & (1u << k)) t[k] = observed.xyz[k];
  return {frame, t};
}

// The joints file of IK mode: frame id -> joints.
std::map<std::string, JointTargets> read_joints_file(const std::string& path) {
  std::map<std::string, JointTargets> out;
  for (JsonLinesReader in(path, "the joints file", BlankLines::kSkip); in.next();) {
    auto [frame, t] = joints_line(in.value(), in.where());
    if (!out.emplace(frame, t).second)
      throw Error(in.where() + ": frame " + frame + ": appears on an earlier line too");
  }
  return out;
}

JointTargets dataset_joints(const generator::DatasetFrame& f) {
  JointTargets t;
  if (!f.joints) return t;
  for (int j = 0; j < render::kJointCount; ++j)
    if (f.joints->xyz_m[j].allFinite()) t[j] = f.joints->xyz_m[j];
  return t;
}

json identity_json(const AnnotateRunOptions& o, const generator::DatasetInfo& info) {
  const AnnotateOptions& a = o.annotate;
  json j = {{"dataset", info.fingerprint()},
            {"frames", info.count},
            {"clicks", o.clicks.empty() ? "" : generator::fnv1a64_hex(file_bytes(o.clicks))},
            {"posedb", o.posedb.empty() ? "" : generator::fnv1a64_hex(file_bytes(o.posedb))},
            {"joints", o.joints.empty() || o.joints == "dataset" ? o.joints : generator::fnv1a64_hex(file_bytes(o.joints))},
            {"track", o.track},
            {"starting_frame", o.starting_frame ? *o.starting_frame : ""},
            {"shape_frames", o.shape_frames},
            {"side", o.side},
            {"noisy", o.noisy},
            {"model", o.model},
            {"full_mesh_fit", o.full_mesh_fit},
            {"seed", o.seed},
            {"temporal_weight", o.temporal_weight},
            {"two_way", o.track && o.two_way},
            {"max_track_disagreement_mm", o.max_track_disagreement_mm},
            {"particles", a.fit.swarm.particles},
            {"generations", a.fit.swarm.generations},
            {"tracked_swarm", o.track ? json{o.track_particles, o.track_generations} : json()},
            {"nn_seeds", a.nn_seeds},
            {"nn_k", a.nn.k},
            {"thresholds", {a.max_energy, a.max_depth_energy, a.max_click3d_mm, a.max_click2d_px, a.min_hand_pixels}},
            {"labels", a.labels},
            {"foreground", a.foreground_name}};
  return j;
}

// A label file labels_dir/name as records name it: relative to the annotations file's folder.
std::string labels_reference(const std::string& labels_dir, const std::string& name) {
  return fs::path(labels_dir).filename().string() + "/" + name;
}

// Writes a frame's part labels as labels_dir/name and points the record at them.
void write_labels(const std::string& labels_dir, const std::string& name, const cv::Mat1b& labels,
                  AnnotationRecord& record) {
  render::write_label_png(labels_dir + "/" + name, labels);
  record.labels = labels_reference(labels_dir, name);
}

using RecordLine = std::pair<AnnotationRecord, std::string>;  // a record and its JSONL line

double mean_joint_distance_mm(const AnnotationRecord& a, const AnnotationRecord& b) {
  double sum = 0.0;
  for (int j = 0; j < render::kJointCount; ++j) sum += (a.xyz_m[j] - b.xyz_m[j]).norm();
  return 1000.0 * sum / render::kJointCount;
}

// Frames from a frame between two clicked frames to the forward track's start (the earlier clicked
// frame) and to the backward track's (the later one).
struct TrackDistances {
  size_t forward = 0, backward = 0;
};

// The pose of a frame both tracks reached, blended (AnnotateRunOptions::track_merge).
using BlendEvaluation = std::function<AnnotationRecord(size_t pos, const render::HandPose& pose)>;

// Adds the backward track's fits to `done`. Where both tracks reached a frame, its annotation is
// (track_merge "blend") the blend of the two poses weighted by the nearness of each track's clicked
// frame, re-evaluated by `blend` (energy, flags, labels at the blended pose), or ("nearer") the fit
// of the track whose clicked frame is nearer (the lower-energy one at equal distances); their
// disagreement is noted and, above max_disagreement_mm, flagged. Why not simply the lower energy: a
// track's error grows with the distance from its clicked frame while, on noisy depth, the energy of
// a drifted fit is often no higher (study B, docs/annotator.md: the lower-energy fit was the worse
// one in 40 % of the frames where it came from the backward track). Why blend: the two tracks drift
// independently, so the weighted mean of their errors partly cancels (study B: 8.56 mm nearer,
// 7.94 mm blended). A backward fit kept brings its labels (<id>.backward.png) to the frame's label
// file, atomically. Returns the backward label files, to be removed once OUT is written.
std::vector<std::string> merge_backward_track(std::map<size_t, RecordLine>& done,
                                              const std::map<size_t, RecordLine>& backward,
                                              const std::map<size_t, TrackDistances>& distances,
                                              const std::vector<generator::DatasetFrame>& frames,
                                              const std::string& labels_dir, const AnnotateRunOptions& o,
                                              const BlendEvaluation& blend) {
  std::vector<std::string> backward_labels;
  for (const auto& [pos, back] : backward) {
    const std::string id = frames[pos].id;
    if (back.first.labels) backward_labels.push_back(labels_dir + "/" + id + ".backward.png");
    auto [it, only_backward] = done.emplace(pos, back);
    AnnotationRecord& kept = it->second.first;
    if (!only_backward) {
      const double d = mean_joint_distance_mm(kept, back.first);
      const TrackDistances& t = distances.at(pos);
      if (o.track_merge == "blend") {
        // Fraction of the way from the forward fit to the backward one: 0 at the forward track's click.
        const double w = static_cast<double>(t.forward) / static_cast<double>(t.forward + t.backward);
        kept = blend(pos, render::blend_poses(kept.pose, back.first.pose, w));
        kept.track = "blend";
      } else if (t.backward < t.forward || (t.backward == t.forward && back.first.energy.total < kept.energy.total)) {
        it->second = back;
      }
      kept.tracks_disagree_mm = d;
      if (d > o.max_track_disagreement_mm) kept.flags.push_back(kFlagTracksDisagree);
    }
    if (kept.track == "backward" && kept.labels) {
      copy_atomic(labels_dir + "/" + id + ".backward.png", labels_dir + "/" + id + ".png");
      kept.labels = labels_reference(labels_dir, id + ".png");
    }
    it->second.second = record_to_json(kept).dump();
  }
  return backward_labels;
}


// Step 1 of annotate_dataset.h: the dataset and the frames' clicks or joints, checked.
struct RunInputs {
  generator::DatasetReader reader;
  generator::DatasetIndex index;
  std::map<size_t, FrameClicks> clicks_at;   // position in the dataset -> the frame's clicks
  std::map<size_t, JointTargets> joints_at;  // IK mode: position -> the frame's joints

  explicit RunInputs(const AnnotateRunOptions& o);
  const std::vector<generator::DatasetFrame>& frames() const { return index.frames(); }
  // The frame has clicks (or joints, IK mode): it starts a track or is fitted on its own.
  bool has_input(size_t pos) const { return clicks_at.count(pos) > 0 || joints_at.count(pos) > 0; }
  cv::Mat1f depth(size_t pos, bool noisy) const {
    const generator::DatasetFrame& f = frames()[pos];
    return render::read_depth_png(reader.path(noisy && f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth));
  }
  // The frame's input to FrameAnnotator, without clicks, joints and previous fit.
  FrameInput frame_input(size_t pos, bool noisy) const {
    FrameInput in;
    in.frame = frames()[pos].id;
    in.index = frames()[pos].index;
    in.depth = depth(pos, noisy);
    return in;
  }
};

std::map<size_t, FrameClicks> clicks_by_position(const std::string& path, const generator::DatasetIndex& index,
                                                 const render::CameraIntrinsics& camera) {
  std::map<size_t, FrameClicks> out;
  for (FrameClicks& c : read_clicks_file(path)) {
    const size_t pos = index.position(c.frame, c.where);
    check_clicks_inside(c, camera);
    out[pos] = std::move(c);
  }
  return out;
}

std::map<size_t, JointTargets> joints_by_position(const AnnotateRunOptions& o, const generator::DatasetIndex& index) {
  std::map<size_t, JointTargets> out;
  if (o.joints == "dataset") {
    for (size_t i = 0; i < index.frames().size(); ++i)
      if (index.frames()[i].joints) out[i] = dataset_joints(index.frames()[i]);
    if (out.empty()) throw Error("--from-joints dataset: " + o.data + " has no frame with joints");
  } else if (!o.joints.empty()) {
    for (auto& [id, t] : read_joints_file(o.joints)) out[index.position(id, o.joints)] = t;
  }
  return out;
}

RunInputs::RunInputs(const AnnotateRunOptions& o) : reader(o.data), index(reader) {
  if (!o.clicks.empty()) clicks_at = clicks_by_position(o.clicks, index, reader.info().camera);
  joints_at = joints_by_position(o, index);
}

// What every fit of the run shares: the hand's side and models, the clicks' options with the
// centre offsets measured on the model (centre_offset.h), the pose database.
struct FitSetup {
  render::Side side = render::Side::kRight;
  render::HandModel model, fitting_model;
  ClickObservationOptions click_options;
  std::optional<generator::PoseDatabase> db;
  const generator::PoseDatabase* database() const { return db ? &*db : nullptr; }
};

render::Side hand_side(const AnnotateRunOptions& o, const std::vector<generator::DatasetFrame>& frames) {
  if (o.side == "left") return render::Side::kLeft;
  if (o.side == "auto")
    for (const auto& f : frames)
      if (f.shape) return f.shape->side;
  return render::Side::kRight;
}

FitSetup load_fit_setup(const AnnotateRunOptions& o, const RunInputs& in) {
  FitSetup s;
  s.side = hand_side(o, in.frames());
  s.model = render::load_model_or_default(o.model, s.side);
  s.fitting_model = render::load_fitting_model(o.model, s.side, o.full_mesh_fit);
  s.click_options = o.annotate.clicks;
  if (o.measure_centre_offsets) s.click_options.centre_offset_m = measure_centre_offsets(s.model, s.click_options.depth);
  if (!o.posedb.empty()) {
    s.db = generator::read_pose_database(o.posedb);
    s.db->require_skeleton(generator::skeleton_identity(s.model), o.posedb, "the hand model " + s.model.source);
  }
  return s;
}

// Step 2: the frames the subject's shape is fitted to, in order of preference.
std::vector<size_t> shape_frame_positions(const AnnotateRunOptions& o, const RunInputs& in) {
  std::vector<size_t> starts;
  if (o.starting_frame) return {in.index.position(*o.starting_frame, "--starting-frame")};
  if (o.joints.empty()) {
    // The clicked frames with the most visible clicks, the earliest on ties.
    for (const auto& [pos, c] : in.clicks_at) starts.push_back(pos);
    std::stable_sort(starts.begin(), starts.end(), [&](size_t a, size_t b) {
      return in.clicks_at.at(a).visible_count() > in.clicks_at.at(b).visible_count();
    });
  } else {
    for (const auto& [pos, t] : in.joints_at) starts.push_back(pos);
  }
  if (starts.size() > static_cast<size_t>(o.shape_frames)) starts.resize(o.shape_frames);
  return starts;
}

// A frame's joints for the shape fit: its given joints, or its visible clicks in 3D.
IkTarget shape_target(const AnnotateRunOptions& o, const RunInputs& in, const FitSetup& setup, size_t pos) {
  const std::string& id = in.frames()[pos].id;
  if (!o.joints.empty()) {
    if (!in.joints_at.count(pos)) throw Error("--starting-frame " + id + ": has no joints");
    IkTarget t;
    t.joints = in.joints_at.at(pos);
    return t;
  }
  if (!in.clicks_at.count(pos)) throw Error("--starting-frame " + id + ": has no clicks");
  const FrameClicks& clicks = in.clicks_at.at(pos);
  return shape_target_of_clicks(clicks, in.depth(pos, o.noisy), in.reader.info().camera, setup.click_options,
                                setup.database(), o.annotate.nn, setup.side, clicks.where);
}

// The subject's shape (thesis §4.1.1 step 2), fitted jointly to the shape frames; the reference
// shape, with a warning, when they cannot be fitted (an error for a given starting frame).
render::HandShape fit_subject_shape(const AnnotateRunOptions& o, const RunInputs& in, const FitSetup& setup,
                                    AnnotateSummary& summary) {
  render::HandShape shape;
  shape.side = setup.side;
  std::vector<IkTarget> targets;
  std::string ids;
  for (size_t pos : shape_frame_positions(o, in)) {
    const IkTarget ik = shape_target(o, in, setup, pos);
    if (target_joint_count(ik) < 4 && !o.starting_frame) continue;  // too few to pose the hand (fit_ik)
    targets.push_back(ik);
    ids += (ids.empty() ? "" : ",") + in.frames()[pos].id;
  }
  if (targets.empty()) return shape;
  try {
    shape = fit_shape_to_frames(targets, setup.side, o.annotate.ik).shape;
    summary.starting_frame = ids;
  } catch (const Error& e) {
    if (o.starting_frame) throw Error("--starting-frame " + ids + ": " + e.what());
    summary.warnings.push_back("shape frames " + ids + ": " + e.what() + " (reference shape used)");
  }
  return shape;
}

// The per-frame options of the run: the measured click offsets, the seed, the tracking terms and
// the pose database's scale fixed to subject / database hand length.
AnnotateOptions frame_options(const AnnotateRunOptions& o, const FitSetup& setup, const render::HandShape& shape) {
  AnnotateOptions annotate = o.annotate;
  annotate.clicks = setup.click_options;
  annotate.fit.swarm.seed = o.seed;
  if (o.track) {
    annotate.fit.weights.temporal = o.temporal_weight;
    annotate.tracked_particles = o.track_particles;
    annotate.tracked_generations = o.track_generations;
  }
  if (setup.db && setup.db->shared_shape()) annotate.nn.fixed_scale = shape.hand_length / setup.db->shape(0).hand_length;
  return annotate;
}

// One unit of work: fit frame `pos` (position in the dataset's frame list), seeded by the fit of
// frame `prev` when it has one; `backward`: on a backward track (tracking).
struct FitTask {
  size_t pos;
  std::optional<size_t> prev;
  bool backward = false;
};

// Step 3: the fits to make, in order, and the frames two tracks reach.
struct WorkPlan {
  std::vector<FitTask> tasks;
  std::map<size_t, TrackDistances> track_distances;
};

// The positions of each sequence (the dataset's `sequence` ids; frames without one form a single
// sequence), in file order.
std::vector<std::vector<size_t>> sequences(const std::vector<generator::DatasetFrame>& frames) {
  std::vector<std::vector<size_t>> groups;
  std::map<int64_t, size_t> group_of;
  for (size_t i = 0; i < frames.size(); ++i) {
    auto [it, fresh] = group_of.emplace(frames[i].sequence, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

// One sequence's tracks: forward from its first clicked frame to its end; backward between
// consecutive clicked frames (two-way), then from the first clicked frame to the start.
void plan_sequence(const std::vector<size_t>& g, const RunInputs& in, bool two_way, WorkPlan& plan) {
  std::vector<size_t> clicked;  // positions within g
  for (size_t k = 0; k < g.size(); ++k)
    if (in.has_input(g[k])) clicked.push_back(k);
  if (clicked.empty()) return;
  const size_t c = clicked.front();
  for (size_t k = c; k < g.size(); ++k)
    plan.tasks.push_back({g[k], k > c ? std::optional<size_t>(g[k - 1]) : std::nullopt, false});
  if (two_way)
    for (size_t i = clicked.size(); i-- > 1;)
      for (size_t k = clicked[i]; k-- > clicked[i - 1] + 1;) {
        plan.tasks.push_back({g[k], g[k + 1], true});
        plan.track_distances[g[k]] = {k - clicked[i - 1], clicked[i] - k};
      }
  for (size_t k = c; k-- > 0;) plan.tasks.push_back({g[k], g[k + 1], true});
}

WorkPlan plan_work(const AnnotateRunOptions& o, const RunInputs& in) {
  WorkPlan plan;
  if (!o.track) {
    for (size_t i = 0; i < in.frames().size(); ++i)
      if (in.has_input(i)) plan.tasks.push_back({i, std::nullopt});
    return plan;
  }
  for (const auto& g : sequences(in.frames())) plan_sequence(g, in, o.two_way, plan);
  return plan;
}

// The run's records: pos -> record, its line, one map per track direction (untracked runs use
// `forward` only).
struct TrackFits {
  std::map<size_t, RecordLine> forward, backward;
  std::map<size_t, RecordLine>& of(bool on_backward) { return on_backward ? backward : forward; }
};

// The records an interrupted run on the same inputs and options completed (annotate_dataset.h).
TrackFits resume_fits(ResumeJournal& journal, const generator::DatasetIndex& index) {
  TrackFits fits;
  journal.resume([&](const json& j, const std::string& line, const std::string& where) {
    AnnotationRecord r = record_from_json(j, where);
    if (const std::optional<size_t> pos = index.find(r.frame)) {
      const bool backward = r.track == "backward";
      fits.of(backward)[*pos] = {std::move(r), line};
    }
  });
  return fits;
}

// The latest fit along each chain (tracking): a frame that fails keeps its predecessor's. A
// backward track starts from a frame of the forward one (a clicked frame).
struct TrackChains {
  std::map<size_t, render::HandPose> forward, backward;
  std::map<size_t, render::HandPose>& of(bool on_backward) { return on_backward ? backward : forward; }
  std::optional<render::HandPose> previous(const FitTask& task) {
    if (!task.prev) return std::nullopt;
    if (auto it = of(task.backward).find(*task.prev); it != of(task.backward).end()) return it->second;
    if (auto it = forward.find(*task.prev); task.backward && it != forward.end()) return it->second;
    return std::nullopt;
  }
};

// What fitting a frame needs besides the task: the inputs, the annotator, where labels go.
struct FrameFitting {
  const AnnotateRunOptions& o;
  const RunInputs& in;
  FrameAnnotator& annotator;
  std::string labels_dir;  // "" = labels off

  // The task's fit, its labels written (a backward fit's wait beside the forward one's until the
  // better fit is chosen); nullopt, with the reason in `why`, when the frame cannot be fitted.
  std::optional<FrameFit> fit(const FitTask& task, const std::optional<render::HandPose>& previous,
                              std::string* why) const {
    FrameInput input = in.frame_input(task.pos, o.noisy);
    if (auto c = in.clicks_at.find(task.pos); c != in.clicks_at.end()) input.clicks = &c->second;
    if (auto j = in.joints_at.find(task.pos); j != in.joints_at.end()) input.joints = j->second;
    input.previous = previous;
    std::optional<FrameFit> fit = annotator.fit(input, why);
    if (!fit) return fit;
    if (fit->record.source == "tracked") fit->record.track = task.backward ? "backward" : "forward";
    if (!labels_dir.empty())
      write_labels(labels_dir, input.frame + (task.backward ? ".backward.png" : ".png"), fit->labels, fit->record);
    return fit;
  }
  // A blended pose gets its energy, flags and labels as a fit would (recomputed on every run, so a
  // resumed run needs only the two tracks' records).
  AnnotationRecord evaluate(size_t pos, const render::HandPose& pose) const {
    const FrameInput input = in.frame_input(pos, o.noisy);
    FrameFit fit = annotator.evaluate(input, pose);
    if (!labels_dir.empty()) write_labels(labels_dir, input.frame + ".png", fit.labels, fit.record);
    return fit.record;
  }
};

// Step 4: fits the planned tasks an interrupted run did not finish, each record appended to the
// journal as its completion marker; stops early when cancelled. Returns the fits computed.
uint64_t run_tasks(const FrameFitting& fitting, const WorkPlan& plan, ResumeJournal& journal, TrackFits& fits,
                   AnnotateSummary& summary) {
  const AnnotateRunOptions& o = fitting.o;
  uint64_t already = 0;
  for (const auto& t : plan.tasks) already += fits.of(t.backward).count(t.pos);
  Progress progress("annotate", plan.tasks.size(), already, o.progress);
  uint64_t computed = 0;
  TrackChains chains;
  for (const auto& task : plan.tasks) {
    if (o.cancel && o.cancel->load()) {
      summary.stopped = "interrupted";
      break;
    }
    const std::optional<render::HandPose> previous = chains.previous(task);
    auto& chain = chains.of(task.backward);
    auto& done = fits.of(task.backward);
    if (auto it = done.find(task.pos); it != done.end()) {
      chain[task.pos] = it->second.first.pose;
      continue;
    }
    std::string why;
    std::optional<FrameFit> fit = fitting.fit(task, previous, &why);
    progress.add();
    if (!fit) {
      if (previous) chain[task.pos] = *previous;
      ++summary.skipped;
      if (summary.skip_reasons.size() < 20) summary.skip_reasons.push_back(fitting.in.frames()[task.pos].id + ": " + why);
      continue;
    }
    const std::string line = record_to_json(fit->record).dump();
    journal.append(line);
    chain[task.pos] = fit->record.pose;
    done[task.pos] = {std::move(fit->record), line};
    ++computed;
  }
  progress.finish();
  return computed;
}

// Step 5: OUT, the records in frame order, atomically; the summary's counts.
void write_annotations(const std::string& out, const std::map<size_t, RecordLine>& records,
                       AnnotateSummary& summary) {
  const std::string tmp = temporary_path(out);
  {
    std::ofstream w(tmp, std::ios::binary | std::ios::trunc);
    if (!w) throw Error(out + ": cannot write the annotations file");
    double energy = 0.0;
    for (const auto& [pos, rec] : records) {
      w << rec.second << "\n";
      summary.fitted++;
      summary.tracked += rec.first.source == "tracked";
      summary.flagged += rec.first.flagged();
      energy += rec.first.energy.total;
      for (const auto& warn : rec.first.warnings) summary.warnings.push_back(warn);
    }
    summary.mean_energy = summary.fitted ? energy / summary.fitted : 0.0;
    if (!w) throw Error(out + ": write error");
  }
  commit_temporary(tmp, out);
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Steps 2 to 5, inside the run's thread arena.
void annotate_frames(const AnnotateRunOptions& o, const RunInputs& in, const FitSetup& setup,
                     AnnotateSummary& summary) {
  summary.shape = fit_subject_shape(o, in, setup, summary);
  const AnnotateOptions annotate = frame_options(o, setup, summary.shape);
  FrameAnnotator annotator(setup.model, setup.fitting_model, summary.shape, setup.database(), in.reader.info().camera,
                           annotate);
  const WorkPlan plan = plan_work(o, in);
  const FrameFitting fitting{o, in, annotator, annotate.labels ? labels_dir_for(o.out) : ""};
  summary.labels_dir = fitting.labels_dir;
  // OUT's folder may be new (the inputs are all checked by now, so a bad command creates nothing).
  if (const fs::path parent = fs::path(o.out).parent_path(); !parent.empty()) fs::create_directories(parent);
  if (!fitting.labels_dir.empty()) fs::create_directories(fitting.labels_dir);
  ResumeJournal journal(o.out + ".partial", identity_json(o, in.reader.info()));
  TrackFits fits = resume_fits(journal, in.index);
  summary.resumed = fits.forward.size() + fits.backward.size();

  const auto fit_start = std::chrono::steady_clock::now();
  const uint64_t computed = run_tasks(fitting, plan, journal, fits, summary);
  const double fit_seconds = seconds_since(fit_start);
  summary.fits_per_second = computed > 0 && fit_seconds > 0 ? computed / fit_seconds : 0.0;
  if (!summary.stopped.empty()) return;

  const std::vector<std::string> backward_labels =
      merge_backward_track(fits.forward, fits.backward, plan.track_distances, in.frames(), fitting.labels_dir, o,
                           [&](size_t pos, const render::HandPose& pose) { return fitting.evaluate(pos, pose); });
  // Frames per second of fitting and merging, counting the share of the work done by this run.
  const double work_seconds = seconds_since(fit_start);
  if (computed > 0 && work_seconds > 0)
    summary.frames_per_second = static_cast<double>(fits.forward.size()) * computed / plan.tasks.size() / work_seconds;

  write_annotations(o.out, fits.forward, summary);
  journal.remove();
  for (const auto& l : backward_labels) fs::remove(l);
  summary.complete = true;
}

}  // namespace

void AnnotateRunOptions::validate() const {
  if (data.empty()) throw Error("--data: required (a native dataset folder)");
  if (out.empty()) throw Error("--out: required (the annotations file, e.g. annotations.jsonl)");
  if (clicks.empty() && joints.empty()) throw Error("--clicks: required (or --from-joints for IK mode)");
  if (!clicks.empty() && !joints.empty()) throw Error("--clicks and --from-joints: give one of them");
  if (!clicks.empty() && posedb.empty()) throw Error("--posedb: required with --clicks (handforge posedb build)");
  if (side != "auto" && side != "right" && side != "left")
    throw Error("--side '" + side + "': expected right, left or auto");
  if (threads < 0) throw Error("--threads " + std::to_string(threads) + ": expected >= 0 (0 = all cores)");
  if (shape_frames < 1 || shape_frames > 100)
    throw Error("--shape-frames " + std::to_string(shape_frames) + ": expected 1..100");
  if (!(temporal_weight >= 0.0 && std::isfinite(temporal_weight)))
    throw Error("temporal_weight = " + std::to_string(temporal_weight) + ": expected >= 0");
  if (track_particles < 2 || track_particles > 4096)
    throw Error("--track-particles " + std::to_string(track_particles) + ": expected 2..4096");
  if (track_generations < 0 || track_generations > 100000)
    throw Error("--track-generations " + std::to_string(track_generations) + ": expected 0..100000");
  if (track_merge != "blend" && track_merge != "nearer")
    throw Error("--track-merge '" + track_merge + "': expected blend or nearer");
  if (!(max_track_disagreement_mm > 0.0))
    throw Error("--max-track-disagreement " + std::to_string(max_track_disagreement_mm) + ": expected > 0 mm");
  annotate.validate();
}

std::string labels_dir_for(const std::string& annotations_path) {
  const fs::path p(annotations_path);
  return (p.parent_path() / (p.stem().string() + ".labels")).string();
}

std::string AnnotateSummary::brief_report() const {
  std::ostringstream s;
  s << "annotated " << fitted << " of " << dataset_frames << " frames (" << clicked_frames << " with clicks, " << tracked
    << " tracked), " << flagged << " flagged for review";
  if (resumed) s << ", " << resumed << " kept from an interrupted run";
  if (skipped) s << ", " << skipped << " could not be fitted";
  char buf[160];
  std::snprintf(buf, sizeof buf, "; mean energy %.2f; %.1f s (%.2f frames/s, %.2f fits/s)", mean_energy, seconds,
                frames_per_second, fits_per_second);
  s << buf << "\n  shape from frame(s) " << (starting_frame.empty() ? "(none: reference)" : starting_frame) << ": "
    << render::shape_to_json(shape).dump() << "\n  " << out;
  if (!labels_dir.empty()) s << "\n  " << labels_dir << "/";
  for (const auto& r : skip_reasons) s << "\n  skipped " << r;
  return s.str();
}

AnnotateSummary annotate_dataset(const AnnotateRunOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  AnnotateSummary summary;
  summary.out = o.out;
  const RunInputs inputs(o);
  summary.dataset_frames = inputs.frames().size();
  summary.clicked_frames = inputs.clicks_at.size() + inputs.joints_at.size();
  const FitSetup setup = load_fit_setup(o, inputs);
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  arena.execute([&] { annotate_frames(o, inputs, setup, summary); });
  summary.seconds = seconds_since(t0);
  return summary;
}

}  // namespace handforge::annotator
