#include "estimator/live/directory_source.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "render/image/image_io.h"

namespace handforge::estimator {
namespace fs = std::filesystem;

DirectorySource::DirectorySource(std::string path, double fps, const render::CameraIntrinsics& camera,
                                 std::optional<DepthSource> depth)
    : path_(std::move(path)), fps_(fps), camera_(camera) {
  if (!(fps_ > 0.0) || !std::isfinite(fps_))
    throw Error("dir:" + path_ + ": frame rate " + std::to_string(fps) + ", expected > 0 frames per second");
  std::error_code ec;
  if (!fs::is_directory(path_, ec)) throw Error("dir:" + path_ + ": no such folder");
  if (fs::exists(path_ + "/dataset.json", ec)) {
    dataset_ = std::make_unique<generator::DatasetReader>(path_);
    camera_ = dataset_->info().camera;
    depth_ = resolve_depth_source(depth, dataset_->info(), path_);
    count_ = dataset_->info().end() - dataset_->info().first();
    return;
  }
  for (const auto& entry : fs::directory_iterator(path_, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".png") files_.push_back(entry.path().string());
  if (ec) throw Error("dir:" + path_ + ": cannot list the folder (" + ec.message() + ")");
  if (files_.empty())
    throw Error("dir:" + path_ + ": neither a handforge dataset (dataset.json) nor a folder of *.png depth frames");
  std::sort(files_.begin(), files_.end());
  count_ = files_.size();
}

bool DirectorySource::next(SourceFrame& frame, const std::atomic<bool>& stop) {
  if (stop.load() || next_ >= count_) return false;
  std::string file;
  if (dataset_) {
    generator::DatasetFrame record;
    if (!dataset_->next(record)) return false;
    const std::string where = dataset_->frames_path() + ":" + std::to_string(dataset_->line());
    file = dataset_->path(depth_file(record, depth_, where));
    frame.name = record.id;
  } else {
    file = files_[next_];
    frame.name = fs::path(file).filename().string();
  }
  frame.depth_m = render::read_depth_png(file, render::image_size(camera_));
  if (next_ == 0) start_ = LiveClock::now();
  const auto due = start_ + std::chrono::duration_cast<LiveClock::duration>(
                                std::chrono::duration<double>(static_cast<double>(next_) / fps_));
  // Sleep in short slices so that a stop request is seen promptly.
  for (auto now = LiveClock::now(); now < due; now = LiveClock::now()) {
    if (stop.load()) return false;
    std::this_thread::sleep_for(std::min<LiveClock::duration>(due - now, std::chrono::milliseconds(50)));
  }
  frame.captured = std::max(due, LiveClock::now());
  frame.index = next_++;
  return true;
}

std::string DirectorySource::describe() const {
  std::ostringstream s;
  s << "dir:" << path_ << " (" << (dataset_ ? "dataset, " + std::string(depth_source_name(depth_)) + " depth, " : "png folder, ")
    << count_ << " frames at " << fps_ << " fps, " << camera_.width << "x" << camera_.height << ")";
  return s.str();
}

}  // namespace handforge::estimator
