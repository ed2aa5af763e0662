#include "generator/dataset/dataset_reader.h"

#include <filesystem>

#include "core/error.h"

namespace handforge::generator {

DatasetReader::DatasetReader(std::string dir) : dir_(std::move(dir)) {
  const std::string info_path = dir_ + "/dataset.json";
  std::error_code ec;
  if (!std::filesystem::exists(info_path, ec))
    throw Error(info_path + ": no such file (not a finished handforge dataset)");
  info_ = read_dataset_info(info_path);
  if (info_.layout != DatasetLayout::kNative)
    throw Error(info_path + ": layout " + std::string(layout_name(info_.layout)) +
                ", expected native (read webdataset shards as tar files)");
  in_.open(frames_path(), std::ios::binary);
  if (!in_) throw Error(frames_path() + ": cannot open file");
}

bool DatasetReader::next(DatasetFrame& frame) {
  std::string line;
  if (!std::getline(in_, line)) return false;
  ++line_;
  const std::string source = frames_path() + ":" + std::to_string(line_);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(source + ": invalid JSON (" + std::string(e.what()) + ")");
  }
  frame = frame_from_json(j, source);
  return true;
}

}  // namespace handforge::generator
