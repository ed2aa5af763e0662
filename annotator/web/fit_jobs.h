#pragma once
// The annotator's fit worker (docs/annotator.md "Fit" and "Track forward"): one background thread runs the
// engine (annotator/track/frame_annotator.h, the same per-frame fit as `handforge annotate fit`) so
// the HTTP threads stay free to serve frames while a fit takes its ~2 s. Jobs run one at a time in
// submission order; the page polls a job's status.
//   fit   F: fits frame F from its own clicks (pose database NN seeds + PSO), stores the record,
//            the transferred labels and the rendered silhouette (frame_store.h).
//   track F: fits F first when it has no fit, then the frames following it in its sequence, each
//            seeded by its predecessor's fit (and its own clicks, if any) with the temporal term;
//            stops at the first flagged frame (the one to look at next), at an accepted frame (a
//            person's result is never overwritten), at the sequence end, after `max_track_frames`,
//            or when cancelled.
// The subject's hand shape (thesis §4.1.1 step 2) is fitted by IK to the visible clicks of the
// clicked frame with the most visible clicks (the earliest on ties), as `annotate fit` does, and
// refitted when those clicks change.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "annotator/track/frame_annotator.h"
#include "annotator/web/frame_store.h"

namespace handforge::annotator::web {

struct FitJobOptions {
  std::string posedb;         // pose database file (`handforge posedb build`)
  int threads = 0;            // engine threads, 0 = all cores
  uint64_t seed = 1;          // the swarm's seed
  int max_track_frames = 100; // frames one "track forward" fits at most
  int particles = 64, generations = 30;  // PSO (pose_fitter.h)
  // Review thresholds (AnnotateOptions): a fit above any is flagged.
  double max_energy = 40.0, max_depth_energy = 30.0, max_click3d_mm = 12.0, max_click2d_px = 10.0;
  bool full_mesh_fit = false;  // PSO hypotheses on the full mesh, not the fitting mesh (render::load_fitting_model)
  // Learned foreground before the blob (AnnotateOptions::foreground; `--segment-model`), none if empty.
  ForegroundFunction foreground;
  std::string foreground_name;
};

enum class JobState { kQueued, kRunning, kDone, kFailed, kCancelled };

struct Job {
  uint64_t id = 0;
  std::string kind;   // fit | track
  std::string frame;  // the frame it was started on
  JobState state = JobState::kQueued;
  std::vector<std::string> fitted;       // frames fitted so far, in order
  std::optional<std::string> next_flagged;  // track: the flagged frame it stopped at
  std::string message;                   // why it stopped / failed, for people
  double seconds = 0.0;
  nlohmann::json to_json() const;
};

class FitJobs {
 public:
  // Loads the pose database and the hand model now, so a bad --posedb fails at start (Error naming
  // the file). The store must outlive this.
  FitJobs(FrameStore& store, const FitJobOptions& options);
  ~FitJobs();  // cancels the running job and joins the worker

  // Queues a job; returns its id. kind: "fit" or "track".
  uint64_t submit(const std::string& kind, const std::string& frame);
  // nullopt for an unknown id.
  std::optional<Job> job(uint64_t id) const;
  // Asks a queued or running job to stop (a running fit finishes its current frame).
  bool cancel(uint64_t id);
  // The job most recently submitted, if any.
  std::optional<Job> latest() const;

 private:
  struct Engine;
  void run();
  void execute(Job& job);
  void update(const Job& job);

  FrameStore& store_;
  FitJobOptions options_;
  std::unique_ptr<Engine> engine_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<uint64_t> queue_;
  std::map<uint64_t, Job> jobs_;
  std::map<uint64_t, bool> cancelled_;
  uint64_t next_id_ = 1;
  bool stopping_ = false;
  std::atomic<bool> cancel_running_{false};
  uint64_t running_ = 0;
  std::thread worker_;
};

}  // namespace handforge::annotator::web
