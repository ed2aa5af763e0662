#include "estimator/str/str_trainer.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "core/progress.h"
#include "estimator/forest/class_histogram_leaf.h"
#include "estimator/forest/node_key.h"
#include "estimator/forest/reservoir.h"
#include "estimator/str/str_split.h"
#include "estimator/str/viewpoint.h"
#include "generator/frame_seed.h"

namespace handforge::estimator {

size_t StrLeafLayout::part_offset() { return kViewpoints; }
size_t StrLeafLayout::votes_offset() { return kViewpoints + 16; }
size_t StrLeafLayout::size(int modes) { return votes_offset() + offset_modes_payload_size(render::kJointCount, modes); }

void StrForestOptions::validate() const {
  forest.validate();
  quality.validate();
  leaf.validate();
}

namespace {

struct StrPending {
  uint32_t node;
  uint64_t key;
  size_t begin, end;
  int depth;
  StrPhase phase;  // the parent's (Algorithm 3)
};

struct StrDecision {
  bool split = false;
  StrTask task = StrTask::kViewpoint;
  StrPhase phase = StrPhase::kViewpoint;  // the node's, its children's start
  DepthFeature feature;
  float threshold = 0;
  size_t middle = 0;
};

// The node's phase from the histograms of eq. 5.6 / 5.7 over its labelled patches, and its task
// given whether Q_tss can score it.
void node_task(const StrTrainingSet& d, std::span<const uint32_t> search, const StrQualityOptions& q, StrPhase parent,
               generator::Rng& rng, StrDecision& out) {
  std::vector<double> views(kViewpoints, 0.0), parts(16, 0.0);
  uint64_t real = 0;
  for (uint32_t s : search) {
    real += d.real(s);
    if (!d.labelled(s)) continue;
    views[d.viewpoint[s]] += 1;
    parts[d.set.labels[s]] += 1;
  }
  const bool tss_possible = q.unsupervised ? real >= 2 : !whole_pairs(d, search).empty();
  out.phase = node_phase(q, parent, views, parts);
  out.task = choose_task(q, out.phase, tss_possible, rng);
}

StrDecision str_decide(const StrTrainingSet& d, std::vector<uint32_t>& index, const StrPending& p,
                       const StrForestOptions& o, uint64_t seed) {
  StrDecision out;
  const TreeOptions& t = o.forest.tree;
  const size_t n = p.end - p.begin;
  if (p.depth >= t.max_depth || n < 2 * static_cast<size_t>(t.min_samples_leaf)) return out;
  generator::Rng rng(generator::frame_seed(seed, p.key, 1));
  std::span<const uint32_t> all(index.data() + p.begin, n), search = all;
  std::vector<uint32_t> subset;
  if (t.node_reservoir > 0 && n > static_cast<size_t>(t.node_reservoir)) {
    subset = reservoir_sample(std::vector<uint32_t>(all.begin(), all.end()), t.node_reservoir, rng);
    std::sort(subset.begin(), subset.end());
    search = subset;
  }
  node_task(d, search, o.quality, p.phase, rng, out);
  SplitSearchOptions so = t.search;
  so.min_child_samples = std::max<int>(1, static_cast<int>(static_cast<double>(t.min_samples_leaf) * search.size() / n));
  const SplitCandidate best = str_best_split(d, out.task, o.quality, search, so, rng);
  if (!best.valid || !(best.gain > t.min_gain)) return out;
  const auto first = index.begin() + p.begin, last = index.begin() + p.end;
  const auto mid = std::stable_partition(first, last, [&](uint32_t s) { return !(d.set.response(s, best.feature) > best.threshold); });
  const size_t left = mid - first;
  if (left < static_cast<size_t>(t.min_samples_leaf) || n - left < static_cast<size_t>(t.min_samples_leaf)) return out;
  out.split = true;
  out.feature = best.feature;
  out.threshold = best.threshold;
  out.middle = p.begin + left;
  return out;
}

std::vector<float> str_leaf(const StrTrainingSet& d, std::span<const uint32_t> samples, const OffsetModesLeaf& votes,
                            bool labelled_share_votes, generator::Rng& rng) {
  std::vector<float> payload(kViewpoints, 0.0f);
  double weight = 0, labelled = 0;
  for (uint32_t s : samples) {
    payload[d.viewpoint[s]] += d.set.weight(s);
    weight += d.set.weight(s);
    labelled += d.labelled(s);
  }
  if (weight > 0)
    for (float& x : payload) x = static_cast<float>(x / weight);
  const std::vector<float> parts = ClassHistogramLeaf().fit(d.set, samples, rng);
  std::vector<float> modes = votes.fit(d.set, samples, rng);
  if (labelled_share_votes && !samples.empty())  // layout x, y, z, weight per mode (offset_modes_leaf.h)
    for (size_t w = 3; w < modes.size(); w += 4) modes[w] = static_cast<float>(modes[w] * labelled / samples.size());
  payload.insert(payload.end(), parts.begin(), parts.end());
  payload.insert(payload.end(), modes.begin(), modes.end());
  return payload;
}

void fit_str_leaves(const StrTrainingSet& d, const std::vector<uint32_t>& index, std::vector<StrPending>& leaves,
                    const OffsetModesLeaf& votes, bool labelled_share_votes, uint64_t seed, Tree& tree) {
  std::sort(leaves.begin(), leaves.end(), [](const StrPending& a, const StrPending& b) { return a.node < b.node; });
  std::vector<std::vector<float>> payloads(leaves.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      generator::Rng rng(generator::frame_seed(seed, leaves[i].key, 2));
      payloads[i] = str_leaf(d, {index.data() + leaves[i].begin, leaves[i].end - leaves[i].begin}, votes,
                             labelled_share_votes, rng);
    }
  });
  for (size_t i = 0; i < leaves.size(); ++i) {
    TreeNode& n = tree.nodes[leaves[i].node];
    n.kind = NodeKind::kLeaf;
    n.payload = tree.add_payload(payloads[i]);
  }
}

Tree train_str_tree(const StrTrainingSet& d, std::vector<uint32_t> index, const StrForestOptions& o, uint64_t seed,
                    StrTreeTaskCounts& tasks, const std::function<void()>& on_level) {
  Tree tree;
  tree.nodes.emplace_back();
  std::vector<StrPending> frontier{{0, 1, 0, index.size(), 0, StrPhase::kViewpoint}}, leaves;
  while (!frontier.empty()) {
    std::vector<StrDecision> decisions(frontier.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, frontier.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) decisions[i] = str_decide(d, index, frontier[i], o, seed);
    });
    std::vector<StrPending> next;
    for (size_t i = 0; i < frontier.size(); ++i) {
      const StrPending& p = frontier[i];
      const StrDecision& c = decisions[i];
      if (!c.split) {
        leaves.push_back(p);
        continue;
      }
      ++tasks.nodes[static_cast<int>(c.task)];
      TreeNode& n = tree.nodes[p.node];
      n.kind = NodeKind::kSplit;
      n.feature = c.feature;
      n.threshold = c.threshold;
      n.left = static_cast<uint32_t>(tree.nodes.size());
      n.right = n.left + 1;
      next.push_back({n.left, child_key(p.key, 0), p.begin, c.middle, p.depth + 1, c.phase});
      next.push_back({n.left + 1, child_key(p.key, 1), c.middle, p.end, p.depth + 1, c.phase});
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
    }
    frontier = std::move(next);
    on_level();
  }
  fit_str_leaves(d, index, leaves, OffsetModesLeaf(o.leaf), o.labelled_share_votes, seed, tree);
  return tree;
}

}  // namespace

Forest train_str_forest(const StrTrainingSet& data, const StrForestOptions& o, ForestSummary* summary,
                        StrTreeTaskCounts* tasks) {
  o.validate();
  data.validate();
  const auto start = std::chrono::steady_clock::now();
  const int threads = o.forest.threads > 0 ? o.forest.threads : tbb::info::default_concurrency();
  const size_t n = data.set.samples.size();
  if (n == 0) throw Error("STR training set: no patches");
  const size_t per_tree = o.forest.samples_per_tree == 0 || o.forest.samples_per_tree >= n ? n : o.forest.samples_per_tree;
  const uint64_t levels = static_cast<uint64_t>(o.forest.tree.max_depth) + 1;
  // Trees [first, end) of the T-tree run (a --shard task's); tree t is the same in every split.
  const int first = static_cast<int>(o.forest.shard.first(o.forest.trees)), end = static_cast<int>(o.forest.shard.end(o.forest.trees));
  Progress progress(o.forest.progress_label, levels * (end - first), 0, o.forest.progress);
  Forest forest;
  forest.trees.resize(end - first);
  std::vector<StrTreeTaskCounts> counts(end - first);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(first, end, 1), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t != r.end(); ++t) {
        const uint64_t tree_seed = generator::frame_seed(o.forest.seed, static_cast<uint64_t>(t), 3);
        std::vector<uint32_t> mine(n);
        std::iota(mine.begin(), mine.end(), 0u);
        if (per_tree < n) {  // §5.4.2.1: each tree from its own reservoir sample of D
          generator::Rng rng(generator::frame_seed(tree_seed, 0, 4));
          mine = reservoir_sample(mine, per_tree, rng);
          std::sort(mine.begin(), mine.end());
        }
        uint64_t reported = 0;
        forest.trees[t - first] = train_str_tree(data, std::move(mine), o, tree_seed, counts[t - first], [&] {
          progress.add();
          ++reported;
        });
        progress.add(levels - std::min(levels, reported));
      }
    });
  });
  progress.finish();
  if (tasks)
    for (const auto& c : counts)
      for (int k = 0; k < 4; ++k) tasks->nodes[k] += c.nodes[k];
  if (summary) {
    const Forest::Shape s = forest.shape();
    *summary = {end - first, threads, n, per_tree, s.nodes, s.leaves, s.max_depth,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
  }
  return forest;
}

}  // namespace handforge::estimator
