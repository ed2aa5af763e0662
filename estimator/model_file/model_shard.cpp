#include "estimator/model_file/model_shard.h"

#include <algorithm>

#include "core/error.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"

namespace handforge::estimator {

namespace {

constexpr uint32_t kModelShardVersion = 1;

std::vector<uint8_t> forest_bytes(const Forest& forest) {
  BinaryWriter w;
  write_forest(w, forest);
  return std::move(w.bytes());
}

// Shards of one run agree on everything but their trees.
void require_same_run(const ModelShard& a, const std::string& a_path, const ModelShard& b, const std::string& b_path) {
  if (a.kind != b.kind || a.shard.count != b.shard.count || a.total_trees != b.total_trees || a.head != b.head)
    throw Error(b_path + ": shard " + b.shard.text() + " of another run than " + a_path +
                " (shard " + a.shard.text() + "): kind, shard count, tree count or training options differ");
}

}  // namespace

void write_model_shard(const std::string& path, const std::string& kind, const std::vector<uint8_t>& payload,
                       const Forest& forest, const ShardSpec& shard, int total_trees) {
  const std::vector<uint8_t> tail = forest_bytes(forest);
  if (payload.size() < tail.size() || !std::equal(tail.begin(), tail.end(), payload.end() - tail.size()))
    throw Error(path + ": a " + kind + " model does not end with its forest, so it cannot be written as a shard");
  BinaryWriter w;
  w.u32(kModelShardVersion);
  w.str(kind);
  w.u32(static_cast<uint32_t>(shard.index));
  w.u32(static_cast<uint32_t>(shard.count));
  w.u32(static_cast<uint32_t>(total_trees));
  const uint64_t head_size = payload.size() - tail.size();
  w.u64(head_size);
  for (uint64_t i = 0; i < head_size; ++i) w.u8(payload[i]);
  for (uint8_t b : tail) w.u8(b);
  write_model_file(path, kModelShardKind, w.bytes());
}

ModelShard read_model_shard(const std::string& path) {
  const ModelFile file = read_model_file(path);
  if (file.kind != kModelShardKind)
    throw Error(path + ": model kind \"" + file.kind + "\", expected a model shard (handforge train --shard K/N)");
  BinaryReader r(file.payload, path);
  r.in_range(r.u32("shard version"), kModelShardVersion, kModelShardVersion, "shard version");
  ModelShard s;
  s.kind = r.str("kind");
  s.shard.index = static_cast<int>(r.u32("shard index"));
  s.shard.count = static_cast<int>(r.in_range(r.u32("shard count"), 1, 1024, "shard count"));
  s.total_trees = static_cast<int>(r.in_range(r.u32("tree count"), 1, 1024, "tree count"));
  r.in_range(static_cast<uint64_t>(s.shard.index), 0, static_cast<uint64_t>(s.shard.count - 1), "shard index");
  if (s.shard.count > s.total_trees) r.fail("shard count " + std::to_string(s.shard.count) + " exceeds the tree count");
  const uint64_t head_size = r.counted(r.u64("head size"), 1, "head");
  s.head.resize(head_size);
  for (uint8_t& b : s.head) b = r.u8("head");
  s.forest = read_forest(r);
  r.expect_end();
  const uint64_t expected = s.shard.end(s.total_trees) - s.shard.first(s.total_trees);
  if (s.forest.trees.size() != expected)
    r.fail("shard " + s.shard.text() + " of a " + std::to_string(s.total_trees) + "-tree run holds " +
           std::to_string(s.forest.trees.size()) + " trees, expected " + std::to_string(expected));
  return s;
}

ModelMergeSummary merge_model_shards(const std::vector<std::string>& paths, const std::string& out) {
  if (paths.empty()) throw Error("model merge: no shard files given");
  struct Given {
    ModelShard shard;
    std::string path;
  };
  std::vector<Given> given;
  for (const std::string& path : paths) {
    given.push_back({read_model_shard(path), path});
    require_same_run(given.front().shard, given.front().path, given.back().shard, given.back().path);
  }
  std::stable_sort(given.begin(), given.end(),
                   [](const Given& a, const Given& b) { return a.shard.shard.index < b.shard.shard.index; });
  const ModelShard& run = given.front().shard;
  for (size_t i = 1; i < given.size(); ++i)
    if (given[i].shard.shard.index == given[i - 1].shard.shard.index)
      throw Error(given[i].path + ": shard " + given[i].shard.shard.text() + " is given twice (also " + given[i - 1].path + ")");
  for (int k = 0; k < run.shard.count; ++k)
    if (k >= static_cast<int>(given.size()) || given[k].shard.shard.index != k)
      throw Error("model merge: shard " + std::to_string(k) + "/" + std::to_string(run.shard.count) + " of the " +
                  run.kind + " run is missing (" + std::to_string(given.size()) + " of " +
                  std::to_string(run.shard.count) + " shards given)");
  Forest forest;
  for (Given& g : given)
    for (Tree& t : g.shard.forest.trees) forest.trees.push_back(std::move(t));
  std::vector<uint8_t> payload = run.head;
  const std::vector<uint8_t> tail = forest_bytes(forest);
  payload.insert(payload.end(), tail.begin(), tail.end());
  write_model_file(out, run.kind, payload);
  return {run.kind, out, run.shard.count, run.total_trees};
}

void refuse_model_shard(const std::string& path, const std::string& kind) {
  if (kind == kModelShardKind)
    throw Error(path + ": a model shard (handforge train --shard K/N): join all N shards with handforge model merge "
                "before using the model");
}

}  // namespace handforge::estimator
