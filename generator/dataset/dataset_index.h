#pragma once
// Every frame record of a native dataset in frames.jsonl order, found by frame id: what the
// annotator's tools (annotate fit, report, pair, the browser UI's store) look their input frames up
// in, so a frame id naming no frame is refused with the one message
//   "clicks.jsonl:3: frame 00000099: not in the dataset out/seq (frames 00000000..00000011)".
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_reader.h"

namespace handforge::generator {

// A frame id naming no frame of the dataset (the browser UI answers it with HTTP 404).
class FrameNotInDataset : public Error {
 public:
  using Error::Error;
};

class DatasetIndex {
 public:
  // Reads the frames `reader` has not returned yet (all of them for a new reader).
  explicit DatasetIndex(DatasetReader& reader);

  const std::vector<DatasetFrame>& frames() const { return frames_; }
  // The position of frame `id` in frames(); nullopt when the dataset has no such frame.
  std::optional<size_t> find(const std::string& id) const;
  // The position of frame `id` in frames(). Throws FrameNotInDataset("WHERE: frame ID: not in the
  // dataset DIR (frames FIRST..LAST)"); `where` names what asked for it (file:line, option, request;
  // "" for no prefix).
  size_t position(const std::string& id, const std::string& where) const;
  const DatasetFrame& frame(const std::string& id, const std::string& where) const {
    return frames_[position(id, where)];
  }

 private:
  std::string dir_;
  std::vector<DatasetFrame> frames_;
  std::map<std::string, size_t> position_;
};

}  // namespace handforge::generator
