#pragma once
// Reads a finished native dataset folder (format v1, docs/formats.md): dataset.json up front, then
// frames.jsonl streamed one line at a time (memory does not grow with the frame count). Every record
// is checked against dataset.json before it is returned (frame_record_checks.h: order, ids, files,
// noise, ground truth present), and the counts when the file ends, so no reader processes a
// duplicated, swapped, missing or inconsistent record. Errors name the file and line:
// "out/frames.jsonl:17: joints.uvd: expected 21 [x, y, z] triples".
#include <cstdint>
#include <string>

#include "core/json_lines.h"
#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_info.h"

namespace handforge::generator {

class DatasetReader {
 public:
  // Throws Error when dir/dataset.json is missing or invalid, or the layout is not native (tar
  // shards are read with read_tar()).
  explicit DatasetReader(std::string dir);

  const DatasetInfo& info() const { return info_; }
  const std::string& dir() const { return dir_; }
  // Next frame of frames.jsonl; false at the end of the file. Throws Error naming the file and
  // line for a record that disagrees with dataset.json, and at the end when the counts do.
  bool next(DatasetFrame& frame);
  // 1-based number of the line next() returned last.
  uint64_t line() const { return frames_.line(); }
  // Absolute path of a file named in a frame record.
  std::string path(const std::string& relative) const { return dir_ + "/" + relative; }
  std::string frames_path() const { return dir_ + "/frames.jsonl"; }

 private:
  std::string dir_;
  DatasetInfo info_;
  JsonLinesReader frames_;
  DatasetCounts counts_;  // of the records returned so far
};

}  // namespace handforge::generator
