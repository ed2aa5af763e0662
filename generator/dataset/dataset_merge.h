#pragma once
// `handforge dataset merge OUT SHARD_DIR...`: joins the finished outputs of the shards K/N of one
// run into the dataset a single run writes (same files, same bytes, same order). Shards must share
// the generator config (fingerprint) and N, and their frame ranges must tile [0, count) exactly:
// a shard of another run, a duplicate, a missing shard (gap) or an overlap is refused before
// anything is written. Native shards: files are hard-linked (copied across file systems) and the
// records streamed through DatasetWriter, so an interrupted merge resumes like a generate run.
// Webdataset shards: the tar files are copied as they are (shard boundaries never split a tar).
#include <cstdint>
#include <string>
#include <vector>

namespace handforge::generator {

struct MergeSummary {
  uint64_t frames = 0;
  int shards = 0;
  std::string fingerprint;
};

MergeSummary merge_datasets(const std::string& out, const std::vector<std::string>& shard_dirs);

}  // namespace handforge::generator
