#include "estimator/eval/estimate_benchmark.h"

#include <atomic>
#include <chrono>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "estimator/eval/dataset_depth.h"
#include "generator/dataset/dataset_reader.h"
#include "render/image/image_io.h"

namespace handforge::estimator {

void EstimateBenchmarkOptions::validate() const {
  segmentation.validate();
  if (threads < 1) throw Error("threads " + std::to_string(threads) + ", expected >= 1");
  if (!(min_seconds >= 0.0) || !std::isfinite(min_seconds))
    throw Error("min_seconds " + std::to_string(min_seconds) + ", expected >= 0");
}

EstimateBenchmarkResult run_estimate_benchmark(const Estimator& estimator, const std::string& dir,
                                               const EstimateBenchmarkOptions& o) {
  o.validate();
  generator::DatasetReader reader(dir);
  const DepthSource depth = resolve_depth_source(o.depth, reader.info(), dir);
  const render::CameraIntrinsics camera = reader.info().camera;
  std::vector<cv::Mat1f> frames;
  generator::DatasetFrame f;
  while ((o.max_frames == 0 || frames.size() < o.max_frames) && reader.next(f)) {
    const std::string where = reader.frames_path() + ":" + std::to_string(reader.line());
    const cv::Mat1f d = render::read_depth_png(reader.path(depth_file(f, depth, where)), render::image_size(camera));
    cv::Mat1b labels;
    if (o.segmentation.needs_labels()) {
      if (!f.files.label) throw Error(where + ": frame " + f.id + " has no label map, expected one for --segment labels");
      labels = render::read_label_png(reader.path(*f.files.label), render::image_size(camera));
    }
    // The hand eval and run estimate from (for the blob: cut again at a first estimate; not timed).
    frames.push_back(o.segmentation.segment_and_estimate(estimator, d, labels, camera).segmented);
  }
  if (frames.empty()) throw Error(reader.frames_path() + ": no frames to benchmark");

  EstimateBenchmarkResult r;
  r.estimator = estimator.kind();
  r.depth = depth_source_name(depth);
  r.frames = frames.size();
  r.threads = o.threads;
  r.width = camera.width;
  r.height = camera.height;
  for (size_t i = 0; i < std::min<size_t>(frames.size(), 8); ++i) estimator.estimate(frames[i], camera);  // warm-up
  tbb::task_arena arena(o.threads);
  std::atomic<uint64_t> found{0};  // keeps the estimates observable, so nothing is optimised away
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    arena.execute([&] {
      tbb::parallel_for(size_t{0}, frames.size(), [&](size_t i) {
        if (estimator.estimate(frames[i], camera).found) found.fetch_add(1, std::memory_order_relaxed);
      });
    });
    r.estimates += frames.size();
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (elapsed < o.min_seconds);
  r.seconds = elapsed;
  r.frames_per_second = r.estimates / std::max(elapsed, 1e-12);
  r.ms_per_frame = 1e3 * elapsed * o.threads / static_cast<double>(r.estimates);
  return r;
}

}  // namespace handforge::estimator
