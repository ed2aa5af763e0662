#pragma once
// The end-to-end render benchmark behind `handforge bench render`: pose -> FK -> skin -> refit ->
// rays -> labels for a sequence of varying poses, one HandRenderer per worker thread.
#include <string>

#include "render/camera/camera.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/pose.h"

namespace handforge::render {

struct RenderBenchmarkOptions {
  CameraIntrinsics camera;
  int frames = 2000;          // frames rendered after warm-up
  int threads = 1;            // worker threads; each renders whole frames (>= 1)
  double distance_m = 0.45;   // palm centre on the optical axis at this depth
  bool golden_energy = false; // also time one golden-energy evaluation per frame (PSO's inner loop)
  void validate() const;      // throws Error naming the field
};

struct RenderBenchmarkResult {
  int frames = 0;
  int threads = 0;
  int triangles = 0;
  int vertices = 0;
  double seconds = 0.0;
  double frames_per_second = 0.0;
  double ms_per_frame = 0.0;      // wall time / frames (so with 2 threads, half the latency)
  double mean_cast_pixels = 0.0;  // rays cast per frame (pixels inside the coverage)
};

// The pose of benchmark frame i: postures blended pairwise and turned through views, deterministic.
HandPose benchmark_pose(int frame, double distance_m);

RenderBenchmarkResult run_render_benchmark(const HandModel& model, const RenderBenchmarkOptions& options);

}  // namespace handforge::render
