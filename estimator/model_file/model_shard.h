#pragma once
// A shard of a forest model (`handforge train --shard K/N`, docs/distributed.md): trees
// [first, end) of a T-tree run (core/shard.h), written by an independent task, and the rest of the
// kind's payload. `handforge model merge` joins the N shards into the file the single run writes,
// byte for byte: tree t of a run depends on (seed, t) only, and every forest kind (holistic, patch,
// lrf, segmentation) encodes its forest last (forest_codec.h), after a head that does not depend on
// the trees.
//
// A model file (model_file.h) of container kind "shard"; its payload:
//   u32 version = 1, str kind, u32 K, u32 N, u32 T,
//   u64 head size H, H bytes: the kind's payload up to its forest,
//   the shard's forest (forest_codec.h).
// Readers refuse every inconsistency with one line naming the file.
#include <cstdint>
#include <string>
#include <vector>

#include "core/shard.h"
#include "estimator/forest/forest.h"

namespace handforge::estimator {

inline constexpr const char* kModelShardKind = "shard";

struct ModelShard {
  std::string kind;             // the model's kind ("holistic", "lrf", ...)
  ShardSpec shard;              // K / N
  int total_trees = 0;          // T of the whole run
  std::vector<uint8_t> head;    // the kind's payload before its forest
  Forest forest;                // trees [shard.first(T), shard.end(T))
};

// Writes shard `shard` of a `total_trees`-tree run: `payload` is the kind's whole encoding of the
// model holding only the shard's trees, `forest` those trees (it must be the payload's tail).
void write_model_shard(const std::string& path, const std::string& kind, const std::vector<uint8_t>& payload,
                       const Forest& forest, const ShardSpec& shard, int total_trees);
ModelShard read_model_shard(const std::string& path);

struct ModelMergeSummary {
  std::string kind, out;
  int shards = 0, trees = 0;
};

// Joins shards 0..N-1 of one run (given in any order) into `out`, the model file of the whole run.
// Refused before anything is written: a file that is not a shard, shards of different runs (kind,
// N, T or head differ), a shard given twice, a shard missing. Writes atomically.
ModelMergeSummary merge_model_shards(const std::vector<std::string>& shard_paths, const std::string& out);

// Throws Error naming `path` when `kind` is a shard's: it must be merged before it predicts.
void refuse_model_shard(const std::string& path, const std::string& kind);

}  // namespace handforge::estimator
