#pragma once
// Writes a dataset folder (format v1, docs/formats.md) frame by frame from any number of threads,
// resumably (docs/design.md §6 "Batch engine"):
//   1. the constructor claims the folder: it writes .parts/run.json (the run's identity: dataset.json
//      without counts) or finds the identical identity from an interrupted run; a folder holding a
//      different dataset, or anything else, is refused and left untouched, except the bare claim of
//      a run that completed no frame (run.json, empty image folders, temporaries), which any run
//      takes over, so that a command that failed at run time can be corrected;
//   2. write_frame() writes the frame's images atomically, then its record .parts/<id>.json
//      (atomically): the record is the completion marker, so a frame is complete exactly when its
//      record and files exist (frame_complete()) and a crash at any point only loses incomplete frames;
//   3. finish() streams the records in frame order into frames.jsonl (native) or the tar shards
//      (webdataset), then writes dataset.json atomically, then removes .parts.
// The finished bytes depend only on the frames' contents, never on the order frames were written in,
// on interruption or on resume.
#include <opencv2/core.hpp>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_info.h"

namespace handforge::generator {

struct FrameImages {
  cv::Mat1f depth;        // H x W clean depth, m, 0 = missing
  cv::Mat1f noisy_depth;  // H x W noisy depth, m; empty when the dataset's noise kind is none
  cv::Mat1b labels;       // H x W part labels 0..18
  cv::Mat1b mask;         // H x W hand mask 0 / 255 (EXR only)
  cv::Mat_<uint16_t> amodal;  // H x W amodal part mask (render/raycast/amodal_mask.h); empty unless written
};

class DatasetWriter {
 public:
  enum class State {
    kFresh,     // new folder (or empty one)
    kResume,    // an interrupted run of the same dataset: complete frames are kept
    kComplete,  // the finished dataset is already there: nothing to do
  };

  // `info` describes the run (counts are ignored; finish() computes them). Creates `dir` when needed.
  DatasetWriter(std::string dir, DatasetInfo info);

  State state() const { return state_; }
  const std::string& dir() const { return dir_; }
  const DatasetInfo& info() const { return info_; }

  // File names of frame `index` as they appear in its record (relative to the folder for the
  // native layout, tar member names for the webdataset layout).
  FramePaths paths(uint64_t index) const;
  // Record and files of the frame are on disk.
  bool frame_complete(uint64_t index) const;
  // Writes images then the record; `frame.files` must equal paths(frame.index). Thread-safe for
  // distinct frames.
  void write_frame(const DatasetFrame& frame, const FrameImages& images) const;
  // Merging (native layout): takes frame `frame` of the finished dataset in `source_dir` (same
  // layout) by hard-linking (or copying) its files, then writes its record.
  void adopt_frame(const DatasetFrame& frame, const std::string& source_dir) const;
  // Requires every frame of [info.first(), info.end()) complete; returns the final counts.
  DatasetCounts finish();

 private:
  std::string part(const std::string& name) const;  // dir/.parts/name
  std::string file(const std::string& relative) const;  // dir/relative (native)
  void finish_native(DatasetCounts& counts) const;
  void finish_webdataset(DatasetCounts& counts) const;
  void require_in_range(const DatasetFrame& frame) const;
  // Adds a frame this writer has just completed to the counts.
  void count(const DatasetFrame& frame) const;
  bool counted(uint64_t index) const { return counted_frame_[index - info_.first()] != 0; }

  std::string dir_;
  DatasetInfo info_;
  State state_ = State::kFresh;
  // The counts of the frames this writer wrote or adopted, so that finish() parses only the records
  // an interrupted run left (parsing every record took half of finish(), docs/PERFORMANCE.md).
  // counted_frame_ has one flag per frame of [first, end); each is set by the one thread writing it.
  mutable std::mutex counted_mutex_;
  mutable DatasetCounts counted_;
  mutable std::vector<uint8_t> counted_frame_;
};

// dataset.json without its counts: what two runs must share for one to continue the other.
nlohmann::json dataset_identity(const DatasetInfo& info);

}  // namespace handforge::generator
