#include "render/bench/render_benchmark.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "render/energy/render_compare.h"
#include "render/hand/kinematics.h"
#include "render/hand/postures.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::render {

void RenderBenchmarkOptions::validate() const {
  camera.validate();
  if (frames < 1) throw Error("bench: --frames = " + std::to_string(frames) + ", expected >= 1");
  if (threads < 1 || threads > 256)
    throw Error("bench: --threads = " + std::to_string(threads) + ", expected 1 .. 256");
  if (!(distance_m > 0.05 && distance_m < 20.0))
    throw Error("bench: --distance = " + std::to_string(distance_m) + " m, expected 0.05 .. 20");
}

HandPose benchmark_pose(int frame, double distance_m) {
  static const std::vector<std::string> names = posture_names();
  const HandPose a = posture(names[frame % names.size()]);
  const HandPose b = posture(names[(frame + 1) % names.size()]);
  const double t = std::fmod(frame * 0.37, 1.0);
  HandPose pose;
  for (int k = 0; k < kAngleCount; ++k) pose.angles[k] = (1 - t) * a.angles[k] + t * b.angles[k];
  // Views turn through +-60 deg of yaw and +-30 deg of pitch, so the silhouette size varies.
  const double yaw = std::sin(frame * 0.071) * 1.05, pitch = std::sin(frame * 0.113) * 0.52;
  pose.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d palm_centre(0.0, -0.045, 0.0);  // model frame, between wrist and knuckles
  pose.translation = Eigen::Vector3d(0, 0, distance_m) - pose.rotation * palm_centre;
  return pose;
}

RenderBenchmarkResult run_render_benchmark(const HandModel& model, const RenderBenchmarkOptions& o) {
  o.validate();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, o.threads);
  tbb::enumerable_thread_specific<HandRenderer> renderers([&] { return HandRenderer(model); });
  std::atomic<long> cast_pixels{0};
  auto render_frame = [&](int i) {
    HandRenderer& r = renderers.local();
    const HandPose pose = benchmark_pose(i, o.distance_m);
    const HandRenderResult out = r.render(pose, std::nullopt, o.camera);
    if (o.golden_energy) {
      // Compare a perturbed hypothesis against this frame, as a PSO particle would.
      const ObservedDepth observed(out.image.depth);
      HandPose hyp = pose;
      hyp.angles[kIndexPipFlex] += 0.1;
      hypothesis_energy(r, observed, o.camera, hyp, std::nullopt);
    }
    cast_pixels += out.image.cast_pixels;
  };
  // Warm-up: build each worker's BVH once so the timed loop measures refits.
  tbb::parallel_for(0, o.threads * 4, [&](int i) { render_frame(i); });
  cast_pixels = 0;
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(tbb::blocked_range<int>(0, o.frames, 8), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) render_frame(i);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RenderBenchmarkResult res;
  res.frames = o.frames;
  res.threads = o.threads;
  res.triangles = model.mesh.triangle_count();
  res.vertices = model.mesh.vertex_count();
  res.seconds = seconds;
  res.frames_per_second = o.frames / seconds;
  res.ms_per_frame = 1000.0 * seconds / o.frames;
  res.mean_cast_pixels = double(cast_pixels) / o.frames;
  return res;
}

}  // namespace handforge::render
