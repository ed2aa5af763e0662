#include "generator/dataset/dataset_merge.h"

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_writer.h"
#include "render/hand/pose_io.h"

namespace handforge::generator {

namespace fs = std::filesystem;

namespace {

struct Shard {
  std::string dir;
  DatasetInfo info;
};

}  // namespace

MergeSummary merge_datasets(const std::string& out, const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw Error("dataset merge: no shard folders given, expected OUT SHARD_DIR...");
  std::vector<Shard> shards;
  for (const std::string& d : dirs) {
    const std::string path = d + "/dataset.json";
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path + ": no such file (shard not finished? run its generate command again)");
    if (fs::exists(d + "/.parts", ec)) throw Error(d + "/.parts: shard not finished (run its generate command again)");
    shards.push_back({d, read_dataset_info(path)});
    const DatasetInfo& info = shards.back().info;
    if (!info.shard) throw Error(path + ": not a shard output (no shard K/N), nothing to merge");
    const DatasetInfo& a = shards.front().info;
    if (info.fingerprint() != a.fingerprint() || info.generator != a.generator)
      throw Error(path + ": fingerprint " + info.fingerprint() + " differs from " + shards.front().dir +
                  " (" + a.fingerprint() + "): shards of different runs");
    if (dataset_identity(info).value("handforge_version", "") != dataset_identity(a).value("handforge_version", ""))
      throw Error(path + ": written by another handforge version than " + shards.front().dir);
    if (info.shard->count != a.shard->count)
      throw Error(path + ": shard " + std::to_string(info.shard->index) + "/" + std::to_string(info.shard->count) +
                  ", but " + shards.front().dir + " is of N = " + std::to_string(a.shard->count));
  }
  std::sort(shards.begin(), shards.end(), [](const Shard& x, const Shard& y) {
    return x.info.shard->first != y.info.shard->first ? x.info.shard->first < y.info.shard->first
                                                      : x.info.shard->index < y.info.shard->index;
  });
  const uint64_t count = shards.front().info.count;
  const int n = shards.front().info.shard->count;
  uint64_t next = 0;
  for (size_t k = 0; k < shards.size(); ++k) {
    const ShardRange& r = *shards[k].info.shard;
    if (k > 0 && r.index == shards[k - 1].info.shard->index)
      throw Error(shards[k].dir + ": shard " + std::to_string(r.index) + "/" + std::to_string(n) +
                  " given twice (also " + shards[k - 1].dir + ")");
    if (r.first > next)
      throw Error(shards[k].dir + ": frames " + std::to_string(next) + ".." + std::to_string(r.first - 1) +
                  " missing before it (gap: a shard of " + std::to_string(n) + " not given)");
    if (r.first < next)
      throw Error(shards[k].dir + ": frames from " + std::to_string(r.first) + " overlap the previous shard");
    next = r.end;
  }
  if (next != count)
    throw Error(shards.back().dir + ": frames " + std::to_string(next) + ".." + std::to_string(count - 1) +
                " missing after it (gap: a shard of " + std::to_string(n) + " not given)");
  if (static_cast<int>(shards.size()) != n)
    throw Error("dataset merge: " + std::to_string(shards.size()) + " shard folders for N = " + std::to_string(n) +
                ", expected each shard 0.." + std::to_string(n - 1) + " once");

  DatasetInfo merged = shards.front().info;
  merged.shard.reset();
  merged.counts = {};
  DatasetWriter writer(out, merged);
  MergeSummary summary{count, n, merged.fingerprint()};
  if (writer.state() == DatasetWriter::State::kComplete) return summary;
  if (merged.layout == DatasetLayout::kNative) {
    for (const Shard& s : shards) {
      // The reader refuses records out of order and a frame count other than dataset.json's.
      DatasetReader reader(s.dir);
      for (DatasetFrame frame; reader.next(frame);)
        if (!writer.frame_complete(frame.index)) writer.adopt_frame(frame, s.dir);
    }
    writer.finish();
    return summary;
  }
  // Webdataset: the tars of each shard are the run's tars of its frame range.
  const uint64_t per = static_cast<uint64_t>(merged.frames_per_shard);
  DatasetCounts counts;
  for (const Shard& s : shards) {
    if (s.info.end() > s.info.first())
      for (uint64_t t = s.info.first() / per; t <= (s.info.end() - 1) / per; ++t) {
        char name[32];
        std::snprintf(name, sizeof name, "shard-%06llu.tar", static_cast<unsigned long long>(t));
        copy_atomic(s.dir + "/" + name, out + "/" + name);
      }
    const DatasetCounts& c = s.info.counts;
    counts.frames += c.frames;
    counts.right += c.right;
    counts.left += c.left;
    counts.with_forearm += c.with_forearm;
    counts.with_background += c.with_background;
    counts.outside_grid += c.outside_grid;
    for (size_t i = 0; i < counts.view_classes.size(); ++i) counts.view_classes[i] += c.view_classes[i];
  }
  merged.counts = counts;
  render::write_json_file(dataset_info_to_json(merged), out + "/dataset.json");
  std::error_code ec;
  fs::remove_all(out + "/.parts", ec);
  return summary;
}

}  // namespace handforge::generator
