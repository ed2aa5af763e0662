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
#include "core/progress.h"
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

// The joints file of IK mode: frame id -> joints.
std::map<std::string, JointTargets> read_joints_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the joints file");
  std::map<std::string, JointTargets> out;
  std::string line;
  for (uint64_t n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(n);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::parse_error& e) {
      throw Error(where + ": not a JSON line (" + e.what() + ")");
    }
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
    if (!out.emplace(frame, t).second) throw Error(where + ": frame " + frame + ": appears on an earlier line too");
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

cv::Mat1f read_frame_depth(const generator::DatasetReader& reader, const generator::DatasetFrame& f, bool noisy) {
  return render::read_depth_png(reader.path(noisy && f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth));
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

// One unit of work: fit frame `pos` (position in the dataset's frame list), seeded by the fit of
// frame `prev` when it has one; `backward`: on a backward track (tracking).
struct Task {
  size_t pos;
  std::optional<size_t> prev;
  bool backward = false;
};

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
      const std::string file = labels_dir + "/" + id + ".png";
      const std::string tmp = temporary_path(file);
      fs::copy_file(labels_dir + "/" + id + ".backward.png", tmp, fs::copy_options::overwrite_existing);
      commit_temporary(tmp, file);
      kept.labels = fs::path(labels_dir).filename().string() + "/" + id + ".png";
    }
    it->second.second = record_to_json(kept).dump();
  }
  return backward_labels;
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

  // 1. Inputs.
  generator::DatasetReader reader(o.data);
  const render::CameraIntrinsics camera = reader.info().camera;
  std::vector<generator::DatasetFrame> frames;
  for (generator::DatasetFrame f; reader.next(f);) frames.push_back(f);
  summary.dataset_frames = frames.size();
  std::map<std::string, size_t> position;
  for (size_t i = 0; i < frames.size(); ++i) position[frames[i].id] = i;
  auto frame_range = [&] {
    return frames.empty() ? std::string("none") : frames.front().id + ".." + frames.back().id;
  };

  std::vector<FrameClicks> clicks;
  std::map<size_t, const FrameClicks*> clicks_at;
  if (!o.clicks.empty()) {
    clicks = read_clicks_file(o.clicks);
    for (const auto& c : clicks) {
      auto it = position.find(c.frame);
      if (it == position.end())
        throw Error(c.where + ": frame " + c.frame + ": not in the dataset " + o.data + " (frames " + frame_range() + ")");
      check_clicks_inside(c, camera);
      clicks_at[it->second] = &c;
    }
  }
  std::map<size_t, JointTargets> joints_at;
  if (o.joints == "dataset") {
    for (size_t i = 0; i < frames.size(); ++i)
      if (frames[i].joints) joints_at[i] = dataset_joints(frames[i]);
    if (joints_at.empty()) throw Error("--from-joints dataset: " + o.data + " has no frame with joints");
  } else if (!o.joints.empty()) {
    for (auto& [id, t] : read_joints_file(o.joints)) {
      auto it = position.find(id);
      if (it == position.end())
        throw Error(o.joints + ": frame " + id + ": not in the dataset " + o.data + " (frames " + frame_range() + ")");
      joints_at[it->second] = t;
    }
  }
  summary.clicked_frames = o.joints.empty() ? clicks_at.size() : joints_at.size();

  render::Side side = render::Side::kRight;
  if (o.side == "left") side = render::Side::kLeft;
  if (o.side == "auto")
    for (const auto& f : frames)
      if (f.shape) {
        side = f.shape->side;
        break;
      }
  const render::HandModel model = render::load_model_or_default(o.model, side);
  const render::HandModel fitting_model = render::load_fitting_model(o.model, side, o.full_mesh_fit);
  // Visible clicks become joint centres with the offsets measured on this model (centre_offset.h).
  ClickObservationOptions click_options = o.annotate.clicks;
  if (o.measure_centre_offsets) click_options.centre_offset_m = measure_centre_offsets(model, click_options.depth);
  std::optional<generator::PoseDatabase> db;
  if (!o.posedb.empty()) {
    db = generator::read_pose_database(o.posedb);
    db->require_skeleton(generator::skeleton_identity(model), o.posedb, "the hand model " + model.source);
  }

  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // 2. The subject's shape from the starting frame(s).
    std::vector<size_t> starts;
    if (o.starting_frame) {
      auto it = position.find(*o.starting_frame);
      if (it == position.end())
        throw Error("--starting-frame " + *o.starting_frame + ": not in the dataset " + o.data + " (frames " +
                    frame_range() + ")");
      starts.push_back(it->second);
    } else if (o.joints.empty()) {
      // The clicked frames with the most visible clicks, the earliest on ties.
      for (const auto& [pos, c] : clicks_at) starts.push_back(pos);
      std::stable_sort(starts.begin(), starts.end(), [&](size_t a, size_t b) {
        return clicks_at.at(a)->visible_count() > clicks_at.at(b)->visible_count();
      });
    } else {
      for (const auto& [pos, t] : joints_at) starts.push_back(pos);
    }
    if (!o.starting_frame && starts.size() > static_cast<size_t>(o.shape_frames)) starts.resize(o.shape_frames);
    // A frame's joints for the shape fit: its given joints, or its visible clicks in 3D.
    auto shape_target = [&](size_t pos) {
      if (!o.joints.empty()) {
        if (!joints_at.count(pos)) throw Error("--starting-frame " + frames[pos].id + ": has no joints");
        IkTarget t;
        t.joints = joints_at[pos];
        return t;
      }
      if (!clicks_at.count(pos)) throw Error("--starting-frame " + frames[pos].id + ": has no clicks");
      return shape_target_of_clicks(*clicks_at[pos], read_frame_depth(reader, frames[pos], o.noisy), camera,
                                    click_options, db ? &*db : nullptr, o.annotate.nn, side, clicks_at[pos]->where);
    };
    render::HandShape shape;
    shape.side = side;
    std::vector<IkTarget> targets;
    std::string ids;
    for (size_t pos : starts) {
      const IkTarget ik = shape_target(pos);
      if (target_joint_count(ik) < 4 && !o.starting_frame) continue;  // too few to pose the hand (fit_ik)
      targets.push_back(ik);
      ids += (ids.empty() ? "" : ",") + frames[pos].id;
    }
    if (!targets.empty()) {
      try {
        shape = fit_shape_to_frames(targets, side, o.annotate.ik).shape;
        summary.starting_frame = ids;
      } catch (const Error& e) {
        if (o.starting_frame) throw Error("--starting-frame " + ids + ": " + e.what());
        summary.warnings.push_back("shape frames " + ids + ": " + e.what() + " (reference shape used)");
      }
    }
    summary.shape = shape;
    AnnotateOptions annotate = o.annotate;
    annotate.clicks = click_options;
    annotate.fit.swarm.seed = o.seed;
    if (o.track) {
      annotate.fit.weights.temporal = o.temporal_weight;
      annotate.tracked_particles = o.track_particles;
      annotate.tracked_generations = o.track_generations;
    }
    if (db && db->shared_shape()) annotate.nn.fixed_scale = shape.hand_length / db->shape(0).hand_length;
    FrameAnnotator annotator(model, fitting_model, shape, db ? &*db : nullptr, camera, annotate);

    // 3. The work list.
    std::vector<Task> tasks;
    std::map<size_t, TrackDistances> track_distances;  // frames on two tracks
    auto has_input = [&](size_t pos) { return o.joints.empty() ? clicks_at.count(pos) > 0 : joints_at.count(pos) > 0; };
    if (!o.track) {
      for (size_t i = 0; i < frames.size(); ++i)
        if (has_input(i)) tasks.push_back({i, std::nullopt});
    } else {
      std::vector<std::vector<size_t>> groups;
      std::map<int64_t, size_t> group_of;
      for (size_t i = 0; i < frames.size(); ++i) {
        auto [it, fresh] = group_of.emplace(frames[i].sequence, groups.size());
        if (fresh) groups.emplace_back();
        groups[it->second].push_back(i);
      }
      for (const auto& g : groups) {
        std::vector<size_t> clicked;  // positions within g
        for (size_t k = 0; k < g.size(); ++k)
          if (has_input(g[k])) clicked.push_back(k);
        if (clicked.empty()) continue;
        const size_t c = clicked.front();
        for (size_t k = c; k < g.size(); ++k)
          tasks.push_back({g[k], k > c ? std::optional<size_t>(g[k - 1]) : std::nullopt, false});
        // Backward tracks: between consecutive clicked frames (two-way), then before the first one.
        if (o.two_way)
          for (size_t i = clicked.size(); i-- > 1;)
            for (size_t k = clicked[i]; k-- > clicked[i - 1] + 1;) {
              tasks.push_back({g[k], g[k + 1], true});
              track_distances[g[k]] = {k - clicked[i - 1], clicked[i] - k};
            }
        for (size_t k = c; k-- > 0;) tasks.push_back({g[k], g[k + 1], true});
      }
    }

    // Resume.
    const std::string partial = o.out + ".partial";
    const std::string labels_dir = annotate.labels ? labels_dir_for(o.out) : "";
    summary.labels_dir = labels_dir;
    const json identity = identity_json(o, reader.info());
    // pos -> record, its line: one map per track direction (untracked runs use `done` only).
    std::map<size_t, RecordLine> done, done_backward;
    auto done_for = [&](bool backward) -> std::map<size_t, RecordLine>& { return backward ? done_backward : done; };
    if (fs::exists(partial)) {
      std::ifstream in(partial);
      std::string line;
      bool same = false;
      if (std::getline(in, line)) {
        try {
          same = json::parse(line).value("identity", json()) == identity;
        } catch (const json::parse_error&) {
        }
      }
      if (same)
        for (uint64_t n = 2; std::getline(in, line); ++n) {
          try {
            AnnotationRecord r = record_from_json(json::parse(line), partial + ":" + std::to_string(n));
            auto it = position.find(r.frame);
            if (it != position.end()) {
              const bool backward = r.track == "backward";
              done_for(backward)[it->second] = {std::move(r), line};
            }
          } catch (const std::exception&) {
            break;  // a torn last line from the interruption
          }
        }
      if (!same) fs::remove(partial);
    }
    summary.resumed = done.size() + done_backward.size();
    // OUT's folder may be new (the inputs are all checked by now, so a bad command creates nothing).
    if (const fs::path parent = fs::path(o.out).parent_path(); !parent.empty()) fs::create_directories(parent);
    if (!labels_dir.empty()) fs::create_directories(labels_dir);
    if (!fs::exists(partial)) {
      std::ofstream(partial, std::ios::trunc) << json{{"identity", identity}}.dump() << "\n";
    } else {
      // Rewrite the kept records, dropping any torn line, before appending.
      const std::string tmp = temporary_path(partial);
      {
        std::ofstream w(tmp, std::ios::trunc);
        w << json{{"identity", identity}}.dump() << "\n";
        for (const auto* m : {&done, &done_backward})
          for (const auto& [pos, rec] : *m) w << rec.second << "\n";
      }
      commit_temporary(tmp, partial);
    }
    std::ofstream append(partial, std::ios::app);
    if (!append) throw Error(partial + ": cannot write");

    uint64_t already = 0;
    for (const auto& t : tasks) already += done_for(t.backward).count(t.pos);
    Progress progress("annotate", tasks.size(), already, o.progress);
    const auto fit_start = std::chrono::steady_clock::now();
    uint64_t computed = 0;
    // The latest fit along each chain (tracking): a frame that fails keeps its predecessor's. A
    // backward track starts from a frame of the forward one (a clicked frame).
    std::map<size_t, render::HandPose> chain_pose, chain_backward;
    auto chain_for = [&](bool backward) -> std::map<size_t, render::HandPose>& {
      return backward ? chain_backward : chain_pose;
    };
    for (const auto& task : tasks) {
      if (o.cancel && o.cancel->load()) {
        summary.stopped = "interrupted";
        break;
      }
      std::optional<render::HandPose> previous;
      if (task.prev) {
        if (auto it = chain_for(task.backward).find(*task.prev); it != chain_for(task.backward).end())
          previous = it->second;
        else if (auto jt = chain_pose.find(*task.prev); task.backward && jt != chain_pose.end())
          previous = jt->second;
      }
      auto& chain = chain_for(task.backward);
      auto& done_here = done_for(task.backward);
      if (auto it = done_here.find(task.pos); it != done_here.end()) {
        chain[task.pos] = it->second.first.pose;
        continue;
      }
      const generator::DatasetFrame& f = frames[task.pos];
      FrameInput in;
      in.frame = f.id;
      in.index = f.index;
      in.depth = read_frame_depth(reader, f, o.noisy);
      if (auto c = clicks_at.find(task.pos); c != clicks_at.end()) in.clicks = c->second;
      if (auto j = joints_at.find(task.pos); j != joints_at.end()) in.joints = j->second;
      in.previous = previous;
      std::string why;
      std::optional<FrameFit> fit = annotator.fit(in, &why);
      progress.add();
      if (!fit) {
        if (previous) chain[task.pos] = *previous;
        ++summary.skipped;
        if (summary.skip_reasons.size() < 20) summary.skip_reasons.push_back(f.id + ": " + why);
        continue;
      }
      if (fit->record.source == "tracked") fit->record.track = task.backward ? "backward" : "forward";
      if (!labels_dir.empty()) {
        // A backward fit's labels wait beside the forward one's until the better fit is chosen.
        const std::string name = f.id + (task.backward ? ".backward.png" : ".png");
        render::write_label_png(labels_dir + "/" + name, fit->labels);
        fit->record.labels = fs::path(labels_dir).filename().string() + "/" + name;
      }
      const std::string line = record_to_json(fit->record).dump();
      append << line << "\n";
      append.flush();
      if (!append) throw Error(partial + ": write error");
      chain[task.pos] = fit->record.pose;
      done_here[task.pos] = {std::move(fit->record), line};
      ++computed;
    }
    progress.finish();
    append.close();
    const double fit_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
    summary.fits_per_second = computed > 0 && fit_seconds > 0 ? computed / fit_seconds : 0.0;
    if (!summary.stopped.empty()) return;

    // A blended pose gets its energy, flags and labels as a fit would (recomputed on every run, so
    // a resumed run needs only the two tracks' records).
    auto blend = [&](size_t pos, const render::HandPose& pose) {
      const generator::DatasetFrame& f = frames[pos];
      FrameInput in;
      in.frame = f.id;
      in.index = f.index;
      in.depth = read_frame_depth(reader, f, o.noisy);
      FrameFit fit = annotator.evaluate(in, pose);
      if (!labels_dir.empty()) {
        render::write_label_png(labels_dir + "/" + f.id + ".png", fit.labels);
        fit.record.labels = fs::path(labels_dir).filename().string() + "/" + f.id + ".png";
      }
      return fit.record;
    };
    const std::vector<std::string> backward_labels =
        merge_backward_track(done, done_backward, track_distances, frames, labels_dir, o, blend);
    // Frames per second of fitting and merging, counting the share of the work done by this run.
    const double work_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
    if (computed > 0 && work_seconds > 0)
      summary.frames_per_second = static_cast<double>(done.size()) * computed / tasks.size() / work_seconds;

    // 4. OUT in frame order, atomically.
    const std::string tmp = temporary_path(o.out);
    {
      std::ofstream w(tmp, std::ios::binary | std::ios::trunc);
      if (!w) throw Error(o.out + ": cannot write the annotations file");
      double energy = 0.0;
      for (const auto& [pos, rec] : done) {
        w << rec.second << "\n";
        summary.fitted++;
        summary.tracked += rec.first.source == "tracked";
        summary.flagged += rec.first.flagged();
        energy += rec.first.energy.total;
        for (const auto& warn : rec.first.warnings) summary.warnings.push_back(warn);
      }
      summary.mean_energy = summary.fitted ? energy / summary.fitted : 0.0;
      if (!w) throw Error(o.out + ": write error");
    }
    commit_temporary(tmp, o.out);
    fs::remove(partial);
    for (const auto& l : backward_labels) fs::remove(l);
    summary.complete = true;
  });
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace handforge::annotator
