#include "estimator/forest/tree_trainer.h"

#include <algorithm>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "estimator/forest/node_key.h"
#include "estimator/forest/reservoir.h"
#include "generator/frame_seed.h"

namespace handforge::estimator {

void TreeOptions::validate() const {
  if (max_depth < 0 || max_depth > 64) throw Error("max_depth " + std::to_string(max_depth) + ", expected 0..64");
  if (min_samples_leaf < 1) throw Error("min_samples_leaf " + std::to_string(min_samples_leaf) + ", expected >= 1");
  if (node_reservoir < 0) throw Error("node_reservoir " + std::to_string(node_reservoir) + ", expected >= 0");
  if (!(min_gain >= 0)) throw Error("min_gain " + std::to_string(min_gain) + ", expected >= 0");
  search.validate();
}

namespace {

struct Pending {
  uint32_t node;
  uint64_t key;
  size_t begin, end;  // range of the tree's sample index array
  int depth;
};

struct Decision {
  bool split = false;
  DepthFeature feature;
  float threshold = 0;
  size_t middle = 0;  // first sample of the right child
};

Decision decide(const TrainingSet& data, std::vector<uint32_t>& index, const Pending& p, const QualityFunction& quality,
                const TreeOptions& o, uint64_t seed) {
  Decision d;
  const size_t n = p.end - p.begin;
  if (p.depth >= o.max_depth || n < 2 * static_cast<size_t>(o.min_samples_leaf)) return d;
  generator::Rng rng(generator::frame_seed(seed, p.key, 1));
  std::span<const uint32_t> all(index.data() + p.begin, n);
  std::vector<uint32_t> subset;
  std::span<const uint32_t> search = all;
  if (o.node_reservoir > 0 && n > static_cast<size_t>(o.node_reservoir)) {
    Reservoir<uint32_t> r(o.node_reservoir, rng);
    for (uint32_t s : all) r.add(s);
    subset = std::move(r.items());
    std::sort(subset.begin(), subset.end());  // sample order, not reservoir order: rows are summed in it
    search = subset;
  }
  const auto objective = quality.objective(data, search, rng);
  SplitSearchOptions so = o.search;
  // Scale the child minimum to the searched subset.
  so.min_child_samples = std::max<int>(1, static_cast<int>(static_cast<double>(o.min_samples_leaf) * search.size() / n));
  const SplitCandidate best = find_best_split(data, *objective, search, so, rng);
  if (!best.valid || !(best.gain > o.min_gain)) return d;

  auto first = index.begin() + p.begin, last = index.begin() + p.end;
  const auto mid = std::stable_partition(first, last, [&](uint32_t s) {
    return !(data.response(s, best.feature) > best.threshold);  // left: h(x) = 0
  });
  const size_t left = mid - first, right = n - left;
  if (left < static_cast<size_t>(o.min_samples_leaf) || right < static_cast<size_t>(o.min_samples_leaf)) {
    // The reservoir's estimate of the sides was wrong for the whole node: keep it a leaf (its
    // samples stay in the partitioned order, which is as deterministic as the original one).
    return d;
  }
  d.split = true;
  d.feature = best.feature;
  d.threshold = best.threshold;
  d.middle = p.begin + left;
  return d;
}

}  // namespace

Tree train_tree(const TrainingSet& data, std::vector<uint32_t> index, const QualityFunction& quality,
                const LeafModel& leaf_model, const TreeOptions& o, uint64_t seed,
                const std::function<void(int)>& on_level) {
  o.validate();
  if (index.empty()) throw Error("train_tree: no samples");
  Tree tree;
  tree.nodes.emplace_back();
  std::vector<Pending> frontier{{0, 1, 0, index.size(), 0}};
  std::vector<Pending> leaves;
  int level = 0;
  while (!frontier.empty()) {
    std::vector<Decision> decisions(frontier.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frontier.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) decisions[i] = decide(data, index, frontier[i], quality, o, seed);
    });
    std::vector<Pending> next;
    for (size_t i = 0; i < frontier.size(); ++i) {
      const Pending& p = frontier[i];
      const Decision& d = decisions[i];
      if (!d.split) {
        leaves.push_back(p);
        continue;
      }
      TreeNode& n = tree.nodes[p.node];
      n.kind = NodeKind::kSplit;
      n.feature = d.feature;
      n.threshold = d.threshold;
      n.left = static_cast<uint32_t>(tree.nodes.size());
      n.right = n.left + 1;
      const uint32_t l = n.left, r = n.right;
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
      next.push_back({l, child_key(p.key, 0), p.begin, d.middle, p.depth + 1});
      next.push_back({r, child_key(p.key, 1), d.middle, p.end, p.depth + 1});
    }
    frontier = std::move(next);
    if (on_level) on_level(level);
    ++level;
  }

  // Leaves in node order, fitted in parallel, payloads appended in that order.
  std::sort(leaves.begin(), leaves.end(), [](const Pending& a, const Pending& b) { return a.node < b.node; });
  std::vector<std::vector<float>> payloads(leaves.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      generator::Rng rng(generator::frame_seed(seed, leaves[i].key, 2));
      payloads[i] = leaf_model.fit(data, {index.data() + leaves[i].begin, leaves[i].end - leaves[i].begin}, rng);
    }
  });
  // Sized once: the payloads are most of a grown forest's memory, and appending them one by one
  // would leave up to as much again of spare capacity in every tree (docs/reproduction/scaling.md,
  // section 2).
  size_t values = 0;
  for (const auto& p : payloads) values += p.size();
  tree.payload_data.reserve(values);
  tree.payload_offsets.reserve(leaves.size() + 1);
  tree.nodes.shrink_to_fit();
  for (size_t i = 0; i < leaves.size(); ++i) {
    TreeNode& n = tree.nodes[leaves[i].node];
    n.kind = NodeKind::kLeaf;
    n.payload = tree.add_payload(payloads[i]);
  }
  return tree;
}

}  // namespace handforge::estimator
