#include "estimator/live/live_runner.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "core/error.h"
#include "estimator/eval/pose_overlay.h"
#include "estimator/following_estimator.h"
#include "estimator/live/frame_mailbox.h"
#include "estimator/live/latency_histogram.h"
#include "generator/dataset/dataset_frame.h"

namespace handforge::estimator {
namespace {

double ms_between(LiveClock::time_point a, LiveClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

LiveSummary::Percentiles percentiles_ms(const LatencyHistogram& h) {
  return {h.quantile(0.5) * 1e3, h.quantile(0.9) * 1e3, h.quantile(0.99) * 1e3, h.mean() * 1e3, h.max() * 1e3};
}

nlohmann::ordered_json percentiles_json(const LiveSummary::Percentiles& p) {
  return {{"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}, {"mean", p.mean}, {"max", p.max}};
}

// estimates.jsonl, written to a temporary file and renamed at the end of the run.
class EstimateLog {
 public:
  explicit EstimateLog(const std::string& dir) {
    if (dir.empty()) return;
    path_ = dir + "/estimates.jsonl";
    tmp_ = temporary_path(path_);
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw Error(path_ + ": cannot create for writing");
  }
  ~EstimateLog() {
    if (!path_.empty() && !committed_) {
      out_.close();
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }
  void write(const SourceFrame& f, const JointEstimate& e, double latency_ms, double processing_ms) {
    if (path_.empty()) return;
    nlohmann::ordered_json j = {{"index", f.index}, {"name", f.name}, {"found", e.found},
                                {"latency_ms", latency_ms}, {"processing_ms", processing_ms}};
    if (e.found) {
      nlohmann::json joints = nlohmann::json::array(), conf = nlohmann::json::array();
      for (int k = 0; k < render::kJointCount; ++k) {
        joints.push_back({e.xyz_m[k].x(), e.xyz_m[k].y(), e.xyz_m[k].z()});
        conf.push_back(e.confidence[k]);
      }
      j["xyz_m"] = joints;
      j["confidence"] = conf;
    }
    out_ << j.dump() << '\n';
  }
  void commit() {
    if (path_.empty()) return;
    out_.flush();
    if (!out_) throw Error(path_ + ": write failed");
    out_.close();
    commit_temporary(tmp_, path_);
    committed_ = true;
  }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// What the source thread shares with the estimator thread.
struct SourceThread {
  FrameMailbox mailbox;
  std::atomic<bool> halt{false};  // set by either thread to stop both
  std::atomic<uint64_t> read{0};
  std::atomic<bool> hit_max{false};
  std::exception_ptr error;
};

// The source thread: frames into the mailbox until halted, the source ends or max_frames were read.
void read_frames(FrameSource& source, uint64_t max_frames, SourceThread& t) {
  try {
    while (!t.halt.load()) {
      if (max_frames && t.read.load() >= max_frames) {
        t.hit_max = true;
        break;
      }
      SourceFrame frame;
      if (!source.next(frame, t.halt)) break;
      t.read.fetch_add(1);
      t.mailbox.put(std::move(frame));
    }
  } catch (...) {
    t.error = std::current_exception();
    t.halt = true;
  }
  t.mailbox.close();
}

struct EstimateTimes {
  LatencyHistogram latency, processing;  // s
  LiveClock::time_point first{}, last{};  // first frame delivered, last estimate done
};

// Segments and estimates one frame, writes its overlay and log line, and counts it in `s`.
// With LiveOptions::temporal, `previous` is the pose chosen for the last estimated frame (none
// after a frame without a hand) and becomes this frame's.
void estimate_frame(const SourceFrame& frame, const Estimator& estimator, const LiveOptions& o,
                    const render::CameraIntrinsics& camera, EstimateLog& log, EstimateTimes& times,
                    LiveSummary& s, std::optional<render::HandPose>& previous) {
  if (s.frames_estimated == 0) times.first = frame.captured;
  const auto start = LiveClock::now();
  const std::optional<FollowingEstimator> following =
      o.temporal ? std::optional<FollowingEstimator>(std::in_place, estimator, sequence_estimator(estimator, "--temporal"), previous)
                 : std::nullopt;
  const JointEstimate e =
      o.segmentation.segment_and_estimate(following ? *following : estimator, frame.depth_m, cv::Mat1b(), camera).estimate;
  previous = e.found ? e.pose : std::nullopt;
  times.last = LiveClock::now();
  const double lat = ms_between(frame.captured, times.last), proc = ms_between(start, times.last);
  times.latency.add(lat / 1e3);
  times.processing.add(proc / 1e3);
  ++s.frames_estimated;
  if (e.found) ++s.frames_with_hand;
  if (!o.out_dir.empty()) {
    write_pose_overlay(o.out_dir + "/" + generator::frame_id(frame.index) + ".png", frame.depth_m, camera, e,
                       std::nullopt, o.overlay_scale);
    log.write(frame, e, lat, proc);
  }
}

void print_progress(const SourceThread& t, const EstimateTimes& times, const LiveSummary& s) {
  const double sec = std::max(1e-9, std::chrono::duration<double>(times.last - times.first).count());
  std::fprintf(stderr, "live: %llu read, %llu estimated (%.1f fps), %llu dropped\n",
               static_cast<unsigned long long>(t.read.load()), static_cast<unsigned long long>(s.frames_estimated),
               s.frames_estimated / sec, static_cast<unsigned long long>(t.mailbox.dropped()));
}

// The estimator thread's loop: every frame it takes until the mailbox is finished; a set
// *o.cancel halts the source. Returns whether it did.
bool estimate_frames(const Estimator& estimator, const LiveOptions& o, const render::CameraIntrinsics& camera,
                     SourceThread& t, EstimateLog& log, EstimateTimes& times, LiveSummary& s) {
  bool interrupted = false;
  LiveClock::time_point last_progress = LiveClock::now();
  std::optional<render::HandPose> previous;  // LiveOptions::temporal
  for (;;) {
    if (o.cancel && o.cancel->load() && !interrupted) {
      interrupted = true;
      t.halt = true;
    }
    std::optional<SourceFrame> frame = t.mailbox.take_for(std::chrono::milliseconds(50));
    if (!frame) {
      if (t.mailbox.finished()) break;
      continue;
    }
    estimate_frame(*frame, estimator, o, camera, log, times, s, previous);
    if (o.progress && LiveClock::now() - last_progress >= std::chrono::seconds(1)) {
      last_progress = LiveClock::now();
      print_progress(t, times, s);
    }
  }
  return interrupted;
}

// Counts, rates, percentiles and the stop reason of a finished run.
void finish_summary(FrameSource& source, const SourceThread& t, const EstimateTimes& times, bool interrupted,
                    LiveSummary& s) {
  s.frames_read = t.read.load();
  s.frames_dropped = t.mailbox.dropped();
  s.seconds = s.frames_estimated ? std::chrono::duration<double>(times.last - times.first).count() : 0.0;
  if (s.seconds > 0.0) {
    s.source_fps = s.frames_read / s.seconds;
    s.estimated_fps = s.frames_estimated / s.seconds;
  }
  s.latency_ms = percentiles_ms(times.latency);
  s.processing_ms = percentiles_ms(times.processing);
  if (interrupted) s.stop_reason = "interrupted";
  else if (t.hit_max) s.stop_reason = "max frames";
  s.warning = source.warning();
}

}  // namespace

void LiveOptions::validate() const {
  if (segmentation.needs_labels())
    throw Error("segmentation by labels: live frames have no label maps, expected blob, none or a segmentation model");
  segmentation.validate();
  if (overlay_scale < 1 || overlay_scale > 8)
    throw Error("overlay scale " + std::to_string(overlay_scale) + ", expected 1..8");
}

LiveSummary run_live(FrameSource& source, const Estimator& estimator, const LiveOptions& o) {
  o.validate();
  if (o.temporal) (void)sequence_estimator(estimator, "--temporal");  // refused before anything is read
  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) throw Error(o.out_dir + ": cannot create the output folder (" + ec.message() + ")");
  }
  const render::CameraIntrinsics camera = source.camera();
  LiveSummary s;
  s.source = source.describe();
  s.estimator = estimator.kind();
  s.segmentation = o.segmentation.describe();
  s.stop_reason = "end of source";

  EstimateLog log(o.out_dir);  // before the source thread: an error here leaves no thread to join
  SourceThread t;
  std::thread reader([&] { read_frames(source, o.max_frames, t); });
  EstimateTimes times;
  std::exception_ptr estimate_error;
  bool interrupted = false;
  try {
    interrupted = estimate_frames(estimator, o, camera, t, log, times, s);
  } catch (...) {
    estimate_error = std::current_exception();
    t.halt = true;
  }
  reader.join();
  if (t.error) std::rethrow_exception(t.error);
  if (estimate_error) std::rethrow_exception(estimate_error);
  log.commit();
  finish_summary(source, t, times, interrupted, s);
  return s;
}

nlohmann::ordered_json LiveSummary::to_json() const {
  nlohmann::ordered_json j = {{"source", source},
                              {"estimator", estimator},
                              {"segmentation", segmentation},
                              {"frames_read", frames_read},
                              {"frames_estimated", frames_estimated},
                              {"frames_dropped", frames_dropped},
                              {"frames_with_hand", frames_with_hand},
                              {"seconds", seconds},
                              {"source_fps", source_fps},
                              {"fps", estimated_fps},
                              {"latency_ms", percentiles_json(latency_ms)},
                              {"processing_ms", percentiles_json(processing_ms)},
                              {"stop_reason", stop_reason}};
  if (!warning.empty()) j["warning"] = warning;
  return j;
}

std::string LiveSummary::brief_report() const {
  char buf[512];
  std::ostringstream r;
  r << "source: " << source << "\nestimator: " << estimator << ", segmentation: " << segmentation << "\n";
  std::snprintf(buf, sizeof buf,
                "%llu frames read, %llu estimated (%llu with a hand), %llu dropped in %.2f s (%s): %.1f fps\n",
                static_cast<unsigned long long>(frames_read), static_cast<unsigned long long>(frames_estimated),
                static_cast<unsigned long long>(frames_with_hand), static_cast<unsigned long long>(frames_dropped),
                seconds, stop_reason.c_str(), estimated_fps);
  r << buf;
  std::snprintf(buf, sizeof buf, "latency ms: p50 %.2f, p90 %.2f, p99 %.2f, max %.2f (processing p50 %.2f, p99 %.2f)\n",
                latency_ms.p50, latency_ms.p90, latency_ms.p99, latency_ms.max, processing_ms.p50, processing_ms.p99);
  r << buf;
  if (!warning.empty()) r << "warning: " << warning << "\n";
  return r.str();
}

}  // namespace handforge::estimator
