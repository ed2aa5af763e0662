#include "annotator/web/fit_jobs.h"

#include <tbb/task_arena.h>

#include <chrono>

#include "annotator/click/centre_offset.h"
#include "annotator/click/click_observation.h"
#include "annotator/fit/ik_fit.h"
#include "annotator/nn/nn_fit.h"
#include "annotator/track/frame_annotator.h"
#include "annotator/track/subject_shape.h"
#include "generator/posedb/pose_database_file.h"
#include "render/hand/default_model.h"
#include "render/image/image_io.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::annotator::web {

using nlohmann::json;

namespace {

const char* job_state_name(JobState s) {
  switch (s) {
    case JobState::kQueued: return "queued";
    case JobState::kRunning: return "running";
    case JobState::kDone: return "done";
    case JobState::kFailed: return "failed";
    case JobState::kCancelled: return "cancelled";
  }
  return "queued";
}

// The depth the person sees and the engine fits: the noisy one where a (synthetic) frame has it,
// as `annotate fit` does by default.
cv::Mat1f frame_depth(const FrameStore& store, const generator::DatasetFrame& f) {
  return render::read_depth_png(store.data() + "/" + (f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth));
}

}  // namespace

json Job::to_json() const {
  return {{"id", id},
          {"kind", kind},
          {"frame", frame},
          {"state", job_state_name(state)},
          {"fitted", fitted},
          {"next_flagged", next_flagged ? json(*next_flagged) : json()},
          {"message", message},
          {"seconds", seconds}};
}

// Everything loaded once: the model, the pose database, the click model; the per-shape annotator.
struct FitJobs::Engine {
  render::Side side;
  render::HandModel model;
  render::HandModel fitting_model;  // renders the PSO's hypotheses
  generator::PoseDatabase db;
  render::CameraIntrinsics camera;
  AnnotateOptions options;
  std::string shape_key;  // starting frame id + its clicks line: when it changes the shape is refitted
  std::unique_ptr<FrameAnnotator> annotator;
  std::unique_ptr<render::HandRenderer> renderer;  // silhouettes
  std::unique_ptr<tbb::task_arena> arena;

  Engine(const FrameStore& store, const FitJobOptions& o)
      : side(side_of(store)), model(render::load_model_or_default("", side)),
        fitting_model(render::load_fitting_model("", side, o.full_mesh_fit)), db(generator::read_pose_database(o.posedb)), camera(store.info().camera) {
    db.require_skeleton(generator::skeleton_identity(model), o.posedb, "the hand model " + model.source);
    options.clicks.centre_offset_m = measure_centre_offsets(model, options.clicks.depth);
    options.fit.swarm.seed = o.seed;
    options.fit.swarm.particles = o.particles;
    options.fit.swarm.generations = o.generations;
    options.fit.weights.temporal = 0.05;  // used only when a frame is seeded by its predecessor
    options.max_energy = o.max_energy;
    options.max_depth_energy = o.max_depth_energy;
    options.max_click3d_mm = o.max_click3d_mm;
    options.max_click2d_px = o.max_click2d_px;
    options.foreground = o.foreground;
    options.foreground_name = o.foreground_name;
    options.validate();
    renderer = std::make_unique<render::HandRenderer>(model);
    arena = std::make_unique<tbb::task_arena>(o.threads > 0 ? o.threads : int{tbb::task_arena::automatic});
  }

  // The dataset's recorded side (synthetic frames), else right: `annotate fit --side auto`.
  static render::Side side_of(const FrameStore& store) {
    for (const auto& id : store.ids()) {
      const FrameState s = store.get(id);
      if (s.frame.shape) return s.frame.shape->side;
    }
    return render::Side::kRight;
  }

  // The annotator for the current subject shape (thesis §4.1.1 step 2, over the clicked frames with
  // the most visible clicks, as `annotate fit`): refitted when those frames or their clicks change.
  FrameAnnotator& annotator_for(const FrameStore& store) {
    std::vector<FrameState> starts;
    for (const auto& id : store.ids()) {
      FrameState s = store.get(id);
      if (s.clicks.count() > 0) starts.push_back(std::move(s));
    }
    std::stable_sort(starts.begin(), starts.end(), [](const FrameState& a, const FrameState& b) {
      return a.clicks.visible_count() > b.clicks.visible_count();
    });
    if (starts.size() > static_cast<size_t>(kDefaultShapeFrames)) starts.resize(kDefaultShapeFrames);
    std::string key;
    for (const FrameState& s : starts) key += s.frame.id + clicks_line(s.clicks) + "\n";
    if (annotator && key == shape_key) return *annotator;
    render::HandShape shape;
    shape.side = side;
    AnnotateOptions o = options;
    std::vector<IkTarget> targets;
    for (const FrameState& s : starts) {
      IkTarget t = shape_target_of_clicks(s.clicks, frame_depth(store, s.frame), camera, o.clicks, &db, o.nn, side,
                                          "frame " + s.frame.id);
      if (target_joint_count(t) >= 4) targets.push_back(std::move(t));
    }
    if (!targets.empty()) {
      try {
        shape = fit_shape_to_frames(targets, side, o.ik).shape;
      } catch (const Error&) {
        // Too few visible clicks to measure the hand yet: the reference shape until there are.
      }
    }
    if (db.shared_shape()) o.nn.fixed_scale = shape.hand_length / db.shape(0).hand_length;
    annotator = std::make_unique<FrameAnnotator>(model, fitting_model, shape, &db, camera, o);
    shape_key = key;
    return *annotator;
  }
};

FitJobs::FitJobs(FrameStore& store, const FitJobOptions& options)
    : store_(store), options_(options), engine_(std::make_unique<Engine>(store, options)) {
  if (options.max_track_frames < 1) fail("--max-track", std::to_string(options.max_track_frames) + ": expected >= 1");
  worker_ = std::thread([this] { run(); });
}

FitJobs::~FitJobs() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    cancel_running_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

uint64_t FitJobs::submit(const std::string& kind, const std::string& frame) {
  if (kind != "fit" && kind != "track") fail("job kind '" + kind + "'", "expected fit or track");
  store_.get(frame);  // UnknownFrame for a bad id, before anything is queued
  std::lock_guard lock(mutex_);
  Job j;
  j.id = next_id_++;
  j.kind = kind;
  j.frame = frame;
  jobs_[j.id] = j;
  queue_.push_back(j.id);
  // Keep the last 1000 jobs' status.
  while (jobs_.size() > 1000 && jobs_.begin()->first != running_) jobs_.erase(jobs_.begin());
  wake_.notify_one();
  return j.id;
}

std::optional<Job> FitJobs::job(uint64_t id) const {
  std::lock_guard lock(mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  return it->second;
}

std::optional<Job> FitJobs::latest() const {
  std::lock_guard lock(mutex_);
  if (jobs_.empty()) return std::nullopt;
  return jobs_.rbegin()->second;
}

bool FitJobs::cancel(uint64_t id) {
  std::lock_guard lock(mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return false;
  if (it->second.state == JobState::kQueued) {
    it->second.state = JobState::kCancelled;
    it->second.message = "cancelled before it started";
  } else if (id == running_) {
    cancel_running_ = true;
  }
  return true;
}

void FitJobs::update(const Job& job) {
  std::lock_guard lock(mutex_);
  jobs_[job.id] = job;
}

void FitJobs::run() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      const uint64_t id = queue_.front();
      queue_.pop_front();
      auto it = jobs_.find(id);
      if (it == jobs_.end() || it->second.state != JobState::kQueued) continue;
      it->second.state = JobState::kRunning;
      running_ = id;
      cancel_running_ = false;
      job = it->second;
    }
    const auto t0 = std::chrono::steady_clock::now();
    try {
      engine_->arena->execute([&] { execute(job); });
      if (job.state == JobState::kRunning) job.state = cancel_running_ ? JobState::kCancelled : JobState::kDone;
    } catch (const std::exception& e) {
      job.state = JobState::kFailed;
      job.message = e.what();
    }
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard lock(mutex_);
    jobs_[job.id] = job;
    running_ = 0;
  }
}

void FitJobs::execute(Job& job) {
  Engine& e = *engine_;
  // Fits one frame; returns its record (nullopt with `why` when the engine cannot fit it).
  auto fit_one = [&](const std::string& id, const std::optional<render::HandPose>& previous,
                     std::string* why) -> std::optional<AnnotationRecord> {
    FrameAnnotator& annotator = e.annotator_for(store_);
    const FrameState s = store_.get(id);
    FrameInput in;
    in.frame = id;
    in.index = s.frame.index;
    in.depth = frame_depth(store_, s.frame);
    if (s.clicks.count() > 0) in.clicks = &s.clicks;
    in.previous = previous;
    std::optional<FrameFit> fit = annotator.fit(in, why);
    if (!fit) return std::nullopt;
    const cv::Mat1b silhouette =
        e.renderer->render(fit->record.pose, fit->record.shape, e.camera).image.mask.clone();
    store_.set_fit(id, s.clicks, fit->record, fit->labels, silhouette);
    job.fitted.push_back(id);
    update(job);
    return store_.get(id).record;
  };

  std::string why;
  std::optional<render::HandPose> previous;
  const FrameState start = store_.get(job.frame);
  if (job.kind == "fit" || !start.record) {
    if (start.accepted) fail("frame " + job.frame, "is accepted; un-accept it to fit it again");
    const auto r = fit_one(job.frame, std::nullopt, &why);
    if (!r) fail("frame " + job.frame, why);
    previous = r->pose;
    if (job.kind == "fit") {
      job.message = "fitted " + job.frame + (r->flagged() ? " (flagged for review)" : "");
      return;
    }
  } else {
    previous = start.record->pose;
  }
  // Track forward.
  int n = 0;
  for (const auto& id : store_.following(job.frame)) {
    if (cancel_running_) {
      job.message = "cancelled after " + std::to_string(job.fitted.size()) + " frames";
      return;
    }
    if (n++ >= options_.max_track_frames) {
      job.message = "stopped after " + std::to_string(options_.max_track_frames) + " frames (--max-track)";
      return;
    }
    if (store_.get(id).accepted) {
      job.message = "stopped at accepted frame " + id;
      return;
    }
    const auto r = fit_one(id, previous, &why);
    if (!r) {
      job.message = "stopped at frame " + id + ": " + why;
      return;
    }
    previous = r->pose;
    if (r->flagged()) {
      job.next_flagged = id;
      job.message = "stopped at flagged frame " + id;
      return;
    }
  }
  job.message = "tracked to the end of the sequence (" + std::to_string(job.fitted.size()) + " frames fitted)";
}

}  // namespace handforge::annotator::web
