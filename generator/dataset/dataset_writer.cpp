#include "generator/dataset/dataset_writer.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <new>
#include <vector>

#include "core/atomic_file.h"
#include "core/checked_file.h"
#include "core/error.h"
#include "core/json_lines.h"
#include "generator/dataset/tar_archive.h"
#include "render/hand/pose_io.h"
#include "render/image/image_io.h"

namespace handforge::generator {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

std::string read_bytes(const std::string& path) { return read_checked_file(path, "a frame file", kMaxImageFileBytes); }

void make_dir(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw Error(path + ": cannot create the folder (" + ec.message() + ")");
}

// Leftovers of writes a kill interrupted (name.tmp): never part of a finished dataset.
void remove_tmp_files(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
}

// The names a claimed folder holds before its first frame is complete: the work folder with the
// run's identity and frame records, the image folders, and temporaries of interrupted writes.
bool is_claim_entry(const fs::path& p) {
  const std::string name = p.filename().string();
  return name == ".parts" || name == "depth" || name == "label" || name == "exr" || name == "amodal" ||
         p.extension() == ".tmp";
}

// True when `dir` holds a run's claim (.parts/run.json) and no frame: no image file, no frame
// record, nothing else.
bool holds_only_a_claim(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_regular_file(dir + "/.parts/run.json", ec)) return false;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (!is_claim_entry(e.path())) return false;
  for (const char* sub : {"/.parts", "/depth", "/label", "/exr", "/amodal"})
    for (const auto& e : fs::directory_iterator(dir + sub, ec))
      if (e.path().extension() != ".tmp" && e.path().filename() != "run.json") return false;
  return true;
}

void release_claim(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) fs::remove_all(e.path(), ec);
  if (ec) throw Error(dir + ": cannot remove the claim of a run that wrote no frame (" + ec.message() + ")");
}

std::string tar_name(uint64_t shard) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "shard-%06llu.tar", static_cast<unsigned long long>(shard));
  return buffer;
}

}  // namespace

json dataset_identity(const DatasetInfo& info) {
  json j = dataset_info_to_json(info);
  j.erase("counts");
  return j;
}

DatasetWriter::DatasetWriter(std::string dir, DatasetInfo info) : dir_(std::move(dir)), info_(std::move(info)) {
  if (dir_.empty()) throw Error("--out: empty, expected an output folder");
  // Before the folder is claimed: a count this machine cannot track fails with nothing written.
  const uint64_t frames = info_.end() - info_.first();
  try {
    counted_frame_.assign(frames, 0);
  } catch (const std::bad_alloc&) {
    throw Error("count: " + std::to_string(frames) + " frames: tracking them needs " + byte_size_text(frames) +
                " of memory, more than this machine can give");
  }
  const json identity = dataset_identity(info_);
  const std::string dataset_json = dir_ + "/dataset.json", run_json = part("run.json");
  auto refuse = [&](const std::string& existing_fingerprint) {
    throw Error(dir_ + ": holds a different dataset (fingerprint " + existing_fingerprint +
                ", this run " + info_.fingerprint() +
                "; config, seed, count, camera, noise, format or shard differ): refusing to overwrite "
                "it, choose another --out or delete the folder");
  };
  auto same = [&](const std::string& path) {
    json existing;
    try {
      existing = render::read_json_file(path);
    } catch (const Error&) {
      refuse("unreadable " + path);
    }
    if (!existing.is_object()) refuse("unreadable " + path);
    existing.erase("counts");
    if (existing != identity)
      refuse(existing.contains("fingerprint") ? existing["fingerprint"].dump() : std::string("?"));
  };
  std::error_code ec;
  // A run that failed before it completed a frame (bad options found at run time) leaves only its
  // claim: the folder holds no data, so any run may take it, the corrected command included.
  if (!exists(dataset_json) && holds_only_a_claim(dir_)) release_claim(dir_);
  if (exists(dataset_json)) {
    same(dataset_json);
    state_ = exists(part("")) ? State::kResume : State::kComplete;
  } else if (exists(run_json)) {
    same(run_json);
    state_ = State::kResume;
  } else {
    if (fs::exists(dir_, ec) && !fs::is_empty(dir_, ec))
      throw Error(dir_ + ": folder is not empty and holds no handforge dataset: refusing to write "
                  "into it, choose another --out");
    make_dir(part(""));
    render::write_json_file(identity, run_json);
    state_ = State::kFresh;
  }
  if (state_ == State::kComplete) return;
  if (info_.layout == DatasetLayout::kNative) {
    make_dir(dir_ + "/depth");
    make_dir(dir_ + "/label");
    if (info_.exr) make_dir(dir_ + "/exr");
    if (info_.amodal) make_dir(dir_ + "/amodal");
  }
  if (state_ == State::kResume) {
    for (const char* sub : {"depth", "label", "exr", "amodal", ".parts", "."}) remove_tmp_files(dir_ + "/" + sub);
  }
}

std::string DatasetWriter::part(const std::string& name) const { return dir_ + "/.parts/" + name; }
std::string DatasetWriter::file(const std::string& relative) const { return dir_ + "/" + relative; }

FramePaths DatasetWriter::paths(uint64_t index) const { return frame_paths(info_, index); }

bool DatasetWriter::frame_complete(uint64_t index) const {
  const std::string id = frame_id(index);
  if (!exists(part(id + ".json"))) return false;
  const FramePaths p = paths(index);
  auto where = [&](const std::string& name) {
    return info_.layout == DatasetLayout::kNative ? file(name) : part(name);
  };
  if (!exists(where(p.depth))) return false;
  if (p.label && !exists(where(*p.label))) return false;
  if (p.depth_noisy && !exists(where(*p.depth_noisy))) return false;
  if (p.exr && !exists(where(*p.exr))) return false;
  if (p.amodal && !exists(where(*p.amodal))) return false;
  return true;
}

void DatasetWriter::write_frame(const DatasetFrame& frame, const FrameImages& images) const {
  require_in_range(frame);
  if (frame.files != paths(frame.index))
    throw Error("frame " + frame.id + ": file names differ from the dataset layout");
  const bool native = info_.layout == DatasetLayout::kNative;
  auto where = [&](const std::string& name) { return native ? file(name) : part(name); };
  const json record = frame_to_json(frame);
  render::write_depth_png(where(frame.files.depth), images.depth);
  if (frame.files.depth_noisy) {
    if (images.noisy_depth.empty()) throw Error("frame " + frame.id + ": no noisy depth for " + *frame.files.depth_noisy);
    render::write_depth_png(where(*frame.files.depth_noisy), images.noisy_depth);
  }
  if (frame.files.label) render::write_label_png(where(*frame.files.label), images.labels);
  if (frame.files.amodal) {
    if (images.amodal.empty()) throw Error("frame " + frame.id + ": no amodal part mask for " + *frame.files.amodal);
    render::write_amodal_png(where(*frame.files.amodal), images.amodal);
  }
  if (frame.files.exr) {
    if (!frame.files.label) throw Error("frame " + frame.id + ": EXR files need part labels");
    const cv::Mat1f& depth = images.noisy_depth.empty() ? images.depth : images.noisy_depth;
    render::write_exr(file(*frame.files.exr),
                      render::ExrFrame{depth, images.labels, images.mask, info_.camera, record.dump()});
  }
  // Last: the record marks the frame complete.
  render::write_json_file(record, part(frame.id + ".json"), -1);
  count(frame);
}

void DatasetWriter::require_in_range(const DatasetFrame& frame) const {
  if (frame.index < info_.first() || frame.index >= info_.end())
    throw Error("frame " + frame.id + ": index " + std::to_string(frame.index) + " outside this dataset's frames " +
                std::to_string(info_.first()) + ".." + std::to_string(info_.end() - 1));
}

void DatasetWriter::count(const DatasetFrame& frame) const {
  {
    std::lock_guard<std::mutex> lock(counted_mutex_);
    counted_.add(frame);
  }
  counted_frame_[frame.index - info_.first()] = 1;
}

void DatasetWriter::adopt_frame(const DatasetFrame& frame, const std::string& source_dir) const {
  if (info_.layout != DatasetLayout::kNative) throw Error(dir_ + ": adopt_frame needs the native layout");
  require_in_range(frame);
  if (frame.files != paths(frame.index))
    throw Error(source_dir + ": frame " + frame.id + ": file names differ from the dataset layout");
  std::vector<std::string> names = {frame.files.depth};
  if (frame.files.label) names.push_back(*frame.files.label);
  if (frame.files.depth_noisy) names.push_back(*frame.files.depth_noisy);
  if (frame.files.exr) names.push_back(*frame.files.exr);
  if (frame.files.amodal) names.push_back(*frame.files.amodal);
  for (const std::string& name : names) {
    // A hard link shares the bytes at no cost; across file systems, copy.
    copy_atomic(source_dir + "/" + name, file(name), /*hard_link=*/true);
  }
  render::write_json_file(frame_to_json(frame), part(frame.id + ".json"), -1);
  count(frame);
}

DatasetCounts DatasetWriter::finish() {
  if (state_ == State::kComplete) return info_.counts = read_dataset_info(dir_ + "/dataset.json").counts;
  for (uint64_t i = info_.first(); i < info_.end(); ++i)
    if (!counted(i) && !frame_complete(i))
      throw Error(dir_ + ": frame " + frame_id(i) + " is incomplete, cannot finish");
  DatasetCounts counts = counted_;
  if (info_.layout == DatasetLayout::kNative) finish_native(counts);
  else finish_webdataset(counts);
  info_.counts = counts;
  render::write_json_file(dataset_info_to_json(info_), dir_ + "/dataset.json");
  std::error_code ec;
  fs::remove_all(part(""), ec);
  if (ec) throw Error(part("") + ": cannot remove the work folder (" + ec.message() + ")");
  state_ = State::kComplete;
  return counts;
}

void DatasetWriter::finish_native(DatasetCounts& counts) const {
  const std::string path = dir_ + "/frames.jsonl", tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write file");
    for (uint64_t i = info_.first(); i < info_.end(); ++i) {
      const std::string record_path = part(frame_id(i) + ".json");
      std::string line = read_bytes(record_path);
      while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
      if (!counted(i))  // kept from an interrupted run
        counts.add(frame_from_json(parse_json_line(line, record_path), record_path));
      out << line << '\n';
    }
    if (!out.flush()) throw Error(path + ": write failed (disk full?)");
  }
  commit_temporary(tmp, path);
}

void DatasetWriter::finish_webdataset(DatasetCounts& counts) const {
  const uint64_t per = static_cast<uint64_t>(info_.frames_per_shard);
  if (info_.end() == info_.first()) return;
  for (uint64_t t = info_.first() / per; t <= (info_.end() - 1) / per; ++t) {
    TarWriter tar(dir_ + "/" + tar_name(t));
    for (uint64_t i = std::max(info_.first(), t * per); i < std::min(info_.end(), (t + 1) * per); ++i) {
      const std::string id = frame_id(i);
      const std::string record = read_bytes(part(id + ".json"));
      const DatasetFrame frame = frame_from_json(parse_json_line(record, part(id + ".json")), part(id + ".json"));
      if (!counted(i)) counts.add(frame);  // kept from an interrupted run
      tar.add(frame.files.depth, read_bytes(part(frame.files.depth)));
      if (frame.files.depth_noisy) tar.add(*frame.files.depth_noisy, read_bytes(part(*frame.files.depth_noisy)));
      if (frame.files.label) tar.add(*frame.files.label, read_bytes(part(*frame.files.label)));
      if (frame.files.amodal) tar.add(*frame.files.amodal, read_bytes(part(*frame.files.amodal)));
      tar.add(id + ".json", record);
    }
    tar.close();
  }
}

}  // namespace handforge::generator
