#include "annotator/web/frame_store.h"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "annotator/click/click_observation.h"
#include "core/atomic_file.h"
#include "core/json_lines.h"
#include "generator/dataset/dataset_reader.h"
#include "render/image/image_io.h"

namespace handforge::annotator::web {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The "clicks" array of a clicks line (click_file.h), the form the API and the frame files use.
json clicks_array(const FrameClicks& c) { return json::parse(clicks_line(c))["clicks"]; }

FrameClicks clicks_from_array(const std::string& frame, const json& array, const std::string& where) {
  if (!array.is_array()) fail(where, "clicks", "expected an array of {\"joint\", \"u\", \"v\", \"visible\"}");
  FrameClicks c = parse_clicks_line(json{{"frame", frame}, {"clicks", array}}.dump(), where);
  c.where = where;
  return c;
}

// The dataset's frames, and its dataset.json into `info`.
generator::DatasetIndex read_dataset(const std::string& data, generator::DatasetInfo& info) {
  generator::DatasetReader reader(data);
  info = reader.info();
  return generator::DatasetIndex(reader);
}

}  // namespace

const char* status_name(FrameStatus s) {
  switch (s) {
    case FrameStatus::kNew: return "new";
    case FrameStatus::kClicked: return "clicked";
    case FrameStatus::kFitted: return "fitted";
    case FrameStatus::kFlagged: return "flagged";
    case FrameStatus::kAccepted: return "accepted";
  }
  return "new";
}

FrameStatus FrameState::status() const {
  if (accepted) return FrameStatus::kAccepted;
  if (record) return record->flagged() ? FrameStatus::kFlagged : FrameStatus::kFitted;
  return clicks.count() > 0 ? FrameStatus::kClicked : FrameStatus::kNew;
}

json FrameState::to_json() const {
  return {{"id", frame.id},
          {"index", frame.index},
          {"sequence", frame.sequence},
          {"version", version},
          {"status", status_name(status())},
          {"accepted", accepted},
          {"clicks", clicks_array(clicks)},
          {"annotation", record ? record_to_json(*record) : json()},
          {"silhouette", has_silhouette}};
}

FrameStore::FrameStore(const std::string& data) : data_(data), index_(read_dataset(data, info_)) {
  for (const generator::DatasetFrame& f : index_.frames()) {
    order_.push_back(f.id);
    FrameState s;
    s.frame = f;
    s.clicks.frame = f.id;
    states_.push_back(std::move(s));
  }
  if (order_.empty()) fail(data + "/frames.jsonl", "no frames; expected a dataset with at least one frame");
  folder_ = data + "/annotate";
  std::error_code ec;
  fs::create_directories(folder_ + "/frames", ec);
  if (ec) fail(folder_, "cannot create the annotation folder (" + ec.message() + "): is the dataset writable?");
  load();
}

void FrameStore::load() {
  // Earlier engine files first, then the frame commit records (newer) over them.
  if (fs::exists(clicks_path()))
    for (auto& c : read_clicks_file(clicks_path()))
      if (const auto pos = index_.find(c.frame)) states_[*pos].clicks = c;
  if (fs::exists(annotations_path()))
    for (auto& r : read_annotations(annotations_path()))
      if (const auto pos = index_.find(r.frame)) states_[*pos].record = r;
  for (const auto& entry : fs::directory_iterator(folder_ + "/frames")) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".json") continue;  // *.tmp of an interrupted write
    const json j = parse_json_line(read_text(path), path);
    if (!j.is_object() || !j.contains("frame") || !j["frame"].is_string())
      fail(path, "frame", "expected the frame id string");
    const auto pos = index_.find(j["frame"].get<std::string>());
    if (!pos) continue;  // a frame of another dataset version: left alone
    FrameState& s = states_[*pos];
    s.version = j.value("version", uint64_t{0});
    s.accepted = j.value("accepted", false);
    s.clicks = clicks_from_array(s.frame.id, j.value("clicks", json::array()), path);
    s.record.reset();
    if (j.contains("annotation") && !j["annotation"].is_null()) s.record = record_from_json(j["annotation"], path);
  }
  for (FrameState& s : states_) s.has_silhouette = fs::exists(silhouette_path(s.frame.id));
  write_aggregates();
}

FrameState& FrameStore::at(const std::string& id) { return states_[index_.position(id, "")]; }
const FrameState& FrameStore::at(const std::string& id) const { return states_[index_.position(id, "")]; }

FrameState FrameStore::get(const std::string& id) const {
  std::shared_lock lock(mutex_);
  return at(id);
}

json FrameStore::list() const {
  std::shared_lock lock(mutex_);
  json frames = json::array();
  std::map<std::string, int> counts{{"new", 0}, {"clicked", 0}, {"fitted", 0}, {"flagged", 0}, {"accepted", 0}};
  for (const FrameState& s : states_) {
    const char* st = status_name(s.status());
    counts[st]++;
    frames.push_back({{"id", s.frame.id}, {"index", s.frame.index}, {"sequence", s.frame.sequence}, {"status", st},
                      {"version", s.version}});
  }
  return {{"frames", frames}, {"counts", counts}, {"total", order_.size()}};
}

std::vector<std::string> FrameStore::following(const std::string& id) const {
  std::shared_lock lock(mutex_);
  const int64_t seq = at(id).frame.sequence;
  std::vector<std::string> out;
  bool after = false;
  for (const FrameState& s : states_) {
    if (after && s.frame.sequence == seq) out.push_back(s.frame.id);
    if (s.frame.id == id) after = true;
  }
  return out;
}

void FrameStore::check_version(const FrameState& s, uint64_t base_version, const char* what) const {
  if (base_version != s.version)
    throw StaleVersion("frame " + s.frame.id + ": " + what + " made on version " + std::to_string(base_version) +
                       ", but the frame is at version " + std::to_string(s.version) +
                       " (changed elsewhere since you loaded it): reload the frame and redo the change");
}

uint64_t FrameStore::set_clicks(const std::string& id, uint64_t base_version, const FrameClicks& clicks) {
  std::unique_lock lock(mutex_);
  FrameState& s = at(id);
  check_version(s, base_version, "clicks");
  FrameClicks c = clicks;
  c.frame = id;
  check_clicks_inside(c, info_.camera);
  FrameState next = s;
  next.clicks = c;
  next.accepted = false;
  next.version = s.version + 1;
  persist(next);
  s = std::move(next);
  return s.version;
}

uint64_t FrameStore::set_accepted(const std::string& id, uint64_t base_version, bool accepted) {
  std::unique_lock lock(mutex_);
  FrameState& s = at(id);
  check_version(s, base_version, "accept");
  if (accepted && !s.record) throw Conflict("frame " + id + ": has no fit to accept; click the joints and fit first");
  FrameState next = s;
  next.accepted = accepted;
  next.version = s.version + 1;
  persist(next);
  s = std::move(next);
  return s.version;
}

uint64_t FrameStore::set_fit(const std::string& id, const FrameClicks& clicks_used, AnnotationRecord record,
                             const cv::Mat1b& labels, const cv::Mat1b& silhouette) {
  std::unique_lock lock(mutex_);
  FrameState& s = at(id);
  if (!(s.clicks == clicks_used))
    throw StaleVersion("frame " + id + ": its clicks changed while it was being fitted; the fit was discarded (fit again)");
  if (s.accepted) throw Conflict("frame " + id + ": was accepted while it was being fitted; the fit was discarded");
  if (!labels.empty()) {
    fs::create_directories(folder_ + "/annotations.labels");
    render::write_label_png(folder_ + "/annotations.labels/" + id + ".png", labels);
    record.labels = "annotations.labels/" + id + ".png";
  } else {
    record.labels.reset();
  }
  FrameState next = s;
  if (!silhouette.empty()) {
    fs::create_directories(folder_ + "/annotations.silhouettes");
    render::write_label_png(silhouette_path(id), silhouette);
    next.has_silhouette = true;
  }
  next.record = std::move(record);
  next.version = s.version + 1;
  persist(next);
  s = std::move(next);
  return s.version;
}

std::string FrameStore::silhouette_path(const std::string& id) const {
  return folder_ + "/annotations.silhouettes/" + id + ".png";
}

void FrameStore::persist(const FrameState& s) {
  const json j = {{"frame", s.frame.id},
                  {"version", s.version},
                  {"accepted", s.accepted},
                  {"clicks", clicks_array(s.clicks)},
                  {"annotation", s.record ? record_to_json(*s.record) : json()}};
  write_file_atomic(folder_ + "/frames/" + s.frame.id + ".json", j.dump() + "\n");
  // The aggregates must show the new state: the caller assigns it after this returns, so swap in.
  FrameState& live = at(s.frame.id);
  FrameState old = live;
  live = s;
  try {
    write_aggregates();
  } catch (...) {
    live = old;
    throw;
  }
}

void FrameStore::write_aggregates() {
  std::string clicks, annotations;
  for (const FrameState& s : states_) {
    if (s.clicks.count() > 0) clicks += clicks_line(s.clicks) + "\n";
    if (s.record) annotations += record_to_json(*s.record).dump() + "\n";
  }
  write_file_atomic(clicks_path(), clicks);
  write_file_atomic(annotations_path(), annotations);
}

}  // namespace handforge::annotator::web
