#include "estimator/training/training_frames.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/number_text.h"
#include "core/progress.h"
#include "estimator/training/inplane_rotation.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/sampling/random.h"
#include "render/image/image_io.h"

namespace handforge::estimator {

DepthSource parse_depth_source(const std::string& name) {
  if (name == "clean") return DepthSource::kClean;
  if (name == "noisy") return DepthSource::kNoisy;
  throw Error("depth source \"" + name + "\", expected clean or noisy");
}

const char* depth_source_name(DepthSource s) { return s == DepthSource::kClean ? "clean" : "noisy"; }

void TrainingFrameOptions::validate() const {
  if (augment.copies < 0 || augment.copies > 64)
    throw Error("--augment-copies " + std::to_string(augment.copies) + ", expected 0..64");
  if (!(augment.max_deg >= 0 && augment.max_deg <= 180))
    throw Error("--augment-inplane " + number_text(augment.max_deg) + " degrees, expected 0..180");
  if (augment.copies > 0 && augment.max_deg == 0)
    throw Error("--augment-copies " + std::to_string(augment.copies) + " without --augment-inplane DEG > 0: the copies would equal their frames");
}

uint64_t LoadedFrame::seed(uint64_t run_seed, uint64_t stream) const {
  return generator::stream_seed(run_seed, record->index, stream, copy);
}

TrainingFrames::TrainingFrames(std::string dir, const TrainingFrameOptions& options)
    : dir_(std::move(dir)), options_(options) {
  options_.validate();
  generator::DatasetReader reader(dir_);
  camera_ = reader.info().camera;
  generator::DatasetFrame f;
  for (size_t skipped = 0; skipped < options_.skip_frames && reader.next(f); ++skipped) {
  }
  while ((options_.max_frames == 0 || records_.size() < options_.max_frames) && reader.next(f)) {
    const std::string where = reader.frames_path() + ":" + std::to_string(reader.line()) + " (frame " + f.id + ")";
    if (!f.files.label || !f.joints)
      throw Error(where + ": no " + std::string(!f.files.label ? "label map" : "joints") +
                  "; training needs part labels and joints (an imported capture must be annotated first)");
    if (options_.depth == DepthSource::kNoisy && !f.files.depth_noisy)
      throw Error(where + ": no noisy depth (files.depth_noisy is null: the dataset was generated with noise "
                          "\"none\"); train with --depth clean");
    records_.push_back(std::move(f));
  }
  if (records_.empty()) throw Error(reader.frames_path() + ": no frames");
  records_.shrink_to_fit();  // the records stay for the whole run: no growth slack (~2 KB a frame)
}

LoadedFrame TrainingFrames::load(size_t position) const {
  const size_t per_record = 1 + static_cast<size_t>(options_.augment.copies);
  const auto& r = records_[position / per_record];
  LoadedFrame f;
  f.record = &r;
  f.copy = position % per_record;
  const std::string depth_file = dir_ + "/" + (options_.depth == DepthSource::kNoisy ? *r.files.depth_noisy : r.files.depth);
  // Both readers check the header against the dataset's camera before decoding.
  f.depth_m = render::read_depth_png(depth_file, render::image_size(camera_));
  f.labels = render::read_label_png(dir_ + "/" + *r.files.label, render::image_size(camera_));
  f.joints = r.joints->xyz_m;
  if (f.copy > 0) rotate_inplane(f, inplane_angle_deg(options_.augment, r.index, f.copy), camera_);
  return f;
}

void TrainingFrames::for_each(const std::function<void(size_t, const LoadedFrame&)>& fn) const {
  for_each_block(size(), fn, [](size_t, size_t) {});
}

void TrainingFrames::for_each_block(size_t block, const std::function<void(size_t, const LoadedFrame&)>& fn,
                                    const std::function<void(size_t, size_t)>& block_done) const {
  Progress progress("read " + dir_, size(), 0, options_.progress);
  block = std::max<size_t>(block, 1);
  for (size_t begin = 0; begin < size(); begin += block) {
    const size_t end = std::min(size(), begin + block);
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 8), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t i = range.begin(); i != range.end(); ++i) {
        fn(i, load(i));
        progress.add();
      }
    });
    block_done(begin, end);
  }
  progress.finish();
}

}  // namespace handforge::estimator
