#include "core/shard.h"

#include <regex>

#include "core/error.h"

namespace handforge {

namespace {
// floor(items * k / n) without overflow: items = q n + r, and r k < n^2 fits in 64 bits.
uint64_t split_point(uint64_t items, uint64_t k, uint64_t n) { return items / n * k + items % n * k / n; }
}  // namespace

uint64_t ShardSpec::first(uint64_t items) const { return split_point(items, index, count); }
uint64_t ShardSpec::end(uint64_t items) const { return split_point(items, index + 1, count); }

void ShardSpec::validate(uint64_t items, const std::string& unit) const {
  if (count < 1 || index < 0 || index >= count)
    throw Error("--shard " + text() + ": expected K/N with 0 <= K < N (K is 0-based)");
  if (static_cast<uint64_t>(count) > items)
    throw Error("--shard " + text() + ": " + std::to_string(count) + " shards of " + std::to_string(items) + " " + unit +
                "s, expected at most one shard per " + unit);
}

ShardSpec parse_shard(const std::string& text) {
  static const std::regex pattern(R"(^\s*(\d{1,9})\s*/\s*(\d{1,9})\s*$)");
  std::smatch m;
  const std::string expected = ": expected K/N with 0 <= K < N (K is 0-based, e.g. 0/4 .. 3/4)";
  if (!std::regex_match(text, m, pattern)) throw Error("--shard '" + text + "'" + expected);
  ShardSpec s{std::stoi(m[1]), std::stoi(m[2])};
  if (s.count < 1 || s.index >= s.count) throw Error("--shard '" + text + "'" + expected);
  return s;
}

}  // namespace handforge
