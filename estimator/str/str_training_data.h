#pragma once
// Reads the STR forest's training data (thesis §5.4.1) from three inputs:
//   synthetic  a generated native dataset: S, labelled (part labels, joints);
//   real       a native dataset of real frames, depth only (`dataset import` of a capture): R;
//   pairs      the folder `handforge pair` wrote from annotations of some of those real frames:
//              PAIRS/real/ frame i (the real depth, transferred labels, fitted joints) is R_l,
//              PAIRS/synthetic/ frame i its re-render at the fitted pose, and PAIRS/pairs.jsonl
//              names the real frame of pair i (docs/annotator.md, "Real-synthetic pairs").
// The real frames that no pair names are R_u, segmented from depth alone (the blob of
// estimator/eval/hand_segmenter.h, as `eval --segment blob` does at test time). Without a pairs
// folder ("") no real frame is labelled: R_l and Psi are empty and every real frame is R_u (the
// 0 % point of the labelled-fraction experiment).
//
// Patches (§5.4.2.1, Girshick et al. 2011): per frame a reservoir sample of its hand pixels, seeded
// by (seed, frame, domain). A pair's patches are drawn from the pixels that are hand in both halves
// with the same part label, and the real and the synthetic patch at each drawn pixel form one pair
// of Psi (eq. 5.2: "two patches ... describing the same hand pose").
//
// Bad input is refused with one line before anything is sampled: all four datasets must share one
// camera, the real set must hold frames, every pair must name a real frame and exist in both halves.
// `handforge pair` writes no empty folder, so 0 labelled frames is "no pairs folder", not an empty one.
#include <cstdint>
#include <string>

#include "estimator/str/str_training_set.h"
#include "estimator/training/training_frames.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

inline constexpr double kMaxRealWeight = 1000;

struct StrDataOptions {
  DepthSource synthetic_depth = DepthSource::kClean;  // S: clean or noisy depth
  int pixels_per_frame = 100;   // patches per frame (a pair: per half)
  size_t synthetic_frames = 0;  // first N synthetic frames, 0 = all
  uint64_t seed = 0;
  int threads = 0;              // 0 = all cores (the data do not depend on it)
  bool progress = false;
  // Weight of a labelled real patch against a synthetic one's 1, in Q_a, Q_p, Q_j and the leaves (not in
  // the thesis, whose L counts each patch once): with a few hundred labelled real frames beside
  // thousands of synthetic ones, R_l is ~4 % of L, and a leaf's votes are mostly synthetic even
  // where the test frames' real appearance leads (docs/reproduction/str.md, "Weighting R_l").
  double real_weight = 1.0;
  void validate() const;        // throws Error naming the field
};

struct StrDataSummary {
  size_t synthetic_frames = 0, pairs = 0, unlabelled_frames = 0;
  size_t skipped = 0;  // frames without hand pixels
  uint64_t synthetic_patches = 0, labelled_patches = 0, unlabelled_patches = 0;
  double read_seconds = 0;
};

struct StrData {
  StrTrainingSet data;
  render::CameraIntrinsics camera;
  StrDataSummary summary;
};

StrData read_str_data(const std::string& synthetic_dir, const std::string& real_dir, const std::string& pairs_dir,
                      const StrDataOptions& options);

}  // namespace handforge::estimator
