#include "estimator/training/training_frames.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/progress.h"
#include "generator/dataset/dataset_reader.h"
#include "render/image/image_io.h"

namespace handforge::estimator {

DepthSource parse_depth_source(const std::string& name) {
  if (name == "clean") return DepthSource::kClean;
  if (name == "noisy") return DepthSource::kNoisy;
  throw Error("depth source \"" + name + "\", expected clean or noisy");
}

const char* depth_source_name(DepthSource s) { return s == DepthSource::kClean ? "clean" : "noisy"; }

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
}

void TrainingFrames::for_each(const std::function<void(size_t, const LoadedFrame&)>& fn) const {
  Progress progress("read " + dir_, records_.size(), 0, options_.progress);
  const auto path = [&](const std::string& relative) { return dir_ + "/" + relative; };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, records_.size(), 8), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const auto& r = records_[i];
      LoadedFrame f;
      f.record = &r;
      const std::string depth_file = path(options_.depth == DepthSource::kNoisy ? *r.files.depth_noisy : r.files.depth);
      f.depth_m = render::read_depth_png(depth_file, render::image_size(camera_));
      f.labels = render::read_label_png(path(*r.files.label), render::image_size(camera_));
      fn(i, f);
      progress.add();
    }
  });
  progress.finish();
}

}  // namespace handforge::estimator
