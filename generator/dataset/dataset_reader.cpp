#include "generator/dataset/dataset_reader.h"

#include <filesystem>

#include "core/error.h"
#include "generator/dataset/frame_record_checks.h"

namespace handforge::generator {

namespace {

DatasetInfo read_native_info(const std::string& dir) {
  const std::string info_path = dir + "/dataset.json";
  std::error_code ec;
  if (!std::filesystem::exists(info_path, ec))
    throw Error(info_path + ": no such file (not a finished handforge dataset)");
  DatasetInfo info = read_dataset_info(info_path);
  if (info.layout != DatasetLayout::kNative)
    throw Error(info_path + ": layout " + std::string(layout_name(info.layout)) +
                ", expected native (read webdataset shards as tar files)");
  return info;
}

}  // namespace

DatasetReader::DatasetReader(std::string dir)
    : dir_(std::move(dir)),
      info_(read_native_info(dir_)),
      frames_(frames_path(), "the frame records", BlankLines::kInvalid) {}

bool DatasetReader::next(DatasetFrame& frame) {
  if (!frames_.next()) {
    check_frame_counts(counts_, info_, frames_path());
    return false;
  }
  frame = frame_from_json(frames_.value(), frames_.where());
  check_frame_record(frame, info_, info_.first() + counts_.frames, frames_.where());
  counts_.add(frame);
  return true;
}

}  // namespace handforge::generator
