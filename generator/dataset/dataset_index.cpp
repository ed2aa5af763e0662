#include "generator/dataset/dataset_index.h"

namespace handforge::generator {

DatasetIndex::DatasetIndex(DatasetReader& reader) : dir_(reader.dir()) {
  for (DatasetFrame f; reader.next(f);) {
    position_[f.id] = frames_.size();
    frames_.push_back(f);
  }
}

std::optional<size_t> DatasetIndex::find(const std::string& id) const {
  auto it = position_.find(id);
  if (it == position_.end()) return std::nullopt;
  return it->second;
}

size_t DatasetIndex::position(const std::string& id, const std::string& where) const {
  if (const std::optional<size_t> pos = find(id)) return *pos;
  const std::string range = frames_.empty() ? "none" : frames_.front().id + ".." + frames_.back().id;
  throw FrameNotInDataset((where.empty() ? "" : where + ": ") + "frame " + id + ": not in the dataset " + dir_ +
                          " (frames " + range + ")");
}

}  // namespace handforge::generator
