#pragma once
// The versioned store behind the annotator's browser UI (docs/annotator.md): per frame of a native dataset,
// the person's clicks, the engine's fit (an annotation_record.h record), whether it was accepted,
// and a version number. Every change is on disk before the call returns, atomically, inside the
// dataset folder:
//   DATA/annotate/frames/<id>.json   the commit record of one frame: {"frame", "version", "accepted",
//                                    "clicks": [click_file.h clicks] , "annotation": record | null}
//   DATA/annotate/clicks.jsonl       every clicked frame, the engine's clicks format (click_file.h):
//                                    `handforge annotate fit --clicks` reads it
//   DATA/annotate/annotations.jsonl  every fitted frame, the engine's annotation records, frame order:
//                                    `handforge annotate report` / `handforge pair` read it
//   DATA/annotate/annotations.labels/<id>.png       transferred part labels (8-bit), as annotate fit
//   DATA/annotate/annotations.silhouettes/<id>.png  the fitted model's rendered silhouette (0 / 255)
// A frame's own file is the commit; the two JSONL files are rewritten (atomically) after it, and
// again from the frame files when the store opens, so a crash between the two leaves nothing lost.
// A store opened on a dataset whose annotate/ folder holds only clicks.jsonl / annotations.jsonl
// (written by hand or by `annotate fit --out DATA/annotate/annotations.jsonl`) starts from them.
//
// Versioning: each change names the version it was made on; a change on an older version than the
// frame's current one is refused (StaleVersion), so two people (or two tabs) saving the same frame
// cannot silently overwrite each other. Thread-safe: readers share, writers exclude.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "annotator/click/click_file.h"
#include "annotator/track/annotation_record.h"
#include "core/error.h"
#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_index.h"
#include "generator/dataset/dataset_info.h"

namespace handforge::annotator::web {

// A change made on an outdated version (HTTP 409).
class StaleVersion : public Error {
 public:
  using Error::Error;
};
// A request naming no frame of the dataset (HTTP 404).
using UnknownFrame = generator::FrameNotInDataset;
// A request the frame's state does not allow (HTTP 409), e.g. accepting an unfitted frame.
class Conflict : public Error {
 public:
  using Error::Error;
};

// Review status, in the order a frame moves through them.
enum class FrameStatus { kNew, kClicked, kFitted, kFlagged, kAccepted };
const char* status_name(FrameStatus s);

struct FrameState {
  generator::DatasetFrame frame;  // the dataset's record (files, sequence, ...)
  uint64_t version = 0;           // 0 = never changed
  FrameClicks clicks;             // no joint clicked = none
  std::optional<AnnotationRecord> record;  // the engine's fit
  bool accepted = false;
  bool has_silhouette = false;
  FrameStatus status() const;
  nlohmann::json to_json() const;  // the API's frame document
};

class FrameStore {
 public:
  // Reads the dataset (throws Error naming it when it is not a native dataset), creates
  // DATA/annotate/ and loads what earlier sessions saved.
  explicit FrameStore(const std::string& data);

  const std::string& data() const { return data_; }
  const std::string& folder() const { return folder_; }  // DATA/annotate
  const generator::DatasetInfo& info() const { return info_; }
  size_t size() const { return order_.size(); }
  // Frame ids in dataset order.
  const std::vector<std::string>& ids() const { return order_; }

  // Throws UnknownFrame.
  FrameState get(const std::string& id) const;
  // Summary of every frame ({"id", "index", "sequence", "status", "version"}) and the counts.
  nlohmann::json list() const;
  // Frame ids following `id` in its sequence (same `sequence` id; frames without one form one
  // sequence), in dataset order.
  std::vector<std::string> following(const std::string& id) const;

  // Replaces the frame's clicks (made on `base_version`); returns the new version. Clicks outside
  // the image are refused with Error. Clears `accepted` (the fit no longer shows what was accepted).
  uint64_t set_clicks(const std::string& id, uint64_t base_version, const FrameClicks& clicks);
  // Accepts (or un-accepts) the frame's fit; accepting needs a fit. Returns the new version.
  uint64_t set_accepted(const std::string& id, uint64_t base_version, bool accepted);
  // Stores a fit made from `clicks_used` (the worker's snapshot): refused with StaleVersion when the
  // frame's clicks changed meanwhile, and with Conflict when the frame was accepted meanwhile.
  // labels / silhouette: H x W 8-bit (either may be empty). Returns the new version.
  uint64_t set_fit(const std::string& id, const FrameClicks& clicks_used, AnnotationRecord record,
                   const cv::Mat1b& labels, const cv::Mat1b& silhouette);

  std::string silhouette_path(const std::string& id) const;  // absolute
  std::string clicks_path() const { return folder_ + "/clicks.jsonl"; }
  std::string annotations_path() const { return folder_ + "/annotations.jsonl"; }

 private:
  FrameState& at(const std::string& id);
  const FrameState& at(const std::string& id) const;
  void check_version(const FrameState& s, uint64_t base_version, const char* what) const;
  // Writes the frame's commit record, then both JSONL files (caller holds the write lock).
  void persist(const FrameState& s);
  void write_aggregates();
  void load();

  std::string data_, folder_;
  generator::DatasetInfo info_;
  generator::DatasetIndex index_;
  std::vector<std::string> order_;   // frame ids in dataset order
  std::vector<FrameState> states_;   // by position in index_
  mutable std::shared_mutex mutex_;
};

}  // namespace handforge::annotator::web
