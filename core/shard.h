#pragma once
// One task of a run split across machines (docs/distributed.md): shard K of N takes the K-th of N
// nearly equal, contiguous parts of the run's items — frames for `generate --shard`, trees for
// `train --shard` — so that the parts joined in order are exactly the single run's items.
#include <cstdint>
#include <string>

namespace handforge {

struct ShardSpec {
  int index = 0;  // K, 0-based
  int count = 1;  // N >= 1
  bool operator==(const ShardSpec&) const = default;
  bool whole() const { return count == 1; }
  // Items [first, end) of this shard of a run of `items` items: floor(items K / N) ..
  // floor(items (K + 1) / N).
  uint64_t first(uint64_t items) const;
  uint64_t end(uint64_t items) const;
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
  // Throws Error "--shard K/N: ..." unless 0 <= K < N <= items, so that no shard is empty; `unit`
  // names the items in the message ("tree").
  void validate(uint64_t items, const std::string& unit) const;
};

// Parses "K/N"; throws Error "--shard 'x': expected K/N with 0 <= K < N (K is 0-based)".
ShardSpec parse_shard(const std::string& text);

}  // namespace handforge
