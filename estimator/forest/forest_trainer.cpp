#include "estimator/forest/forest_trainer.h"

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
#include "estimator/forest/reservoir.h"
#include "generator/frame_seed.h"

namespace handforge::estimator {

void ForestOptions::validate() const {
  if (trees < 1 || trees > 1024) throw Error("trees " + std::to_string(trees) + ", expected 1..1024");
  if (threads < 0) throw Error("threads " + std::to_string(threads) + ", expected >= 0 (0 = all cores)");
  shard.validate(static_cast<uint64_t>(trees), "tree");
  tree.validate();
}

Forest train_forest(const TrainingSet& data, const QualityFunction& quality, const LeafModel& leaf_model,
                    const ForestOptions& o, ForestSummary* summary) {
  o.validate();
  data.validate();
  const auto start = std::chrono::steady_clock::now();
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  const size_t n = data.samples.size();
  const size_t per_tree = o.samples_per_tree == 0 || o.samples_per_tree >= n ? n : o.samples_per_tree;

  // Progress in tree levels: every tree reports each level it finishes, and its remaining levels
  // when it stops early.
  const uint64_t levels = static_cast<uint64_t>(o.tree.max_depth) + 1;
  const int first = static_cast<int>(o.shard.first(o.trees)), end = static_cast<int>(o.shard.end(o.trees));
  Progress progress(o.progress_label, levels * (end - first), 0, o.progress);

  Forest forest;
  forest.trees.resize(end - first);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(first, end, 1), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t != r.end(); ++t) {
        const uint64_t tree_seed = generator::frame_seed(o.seed, static_cast<uint64_t>(t), 3);
        std::vector<uint32_t> all(n);
        std::iota(all.begin(), all.end(), 0u);
        std::vector<uint32_t> mine;
        if (per_tree == n) {
          mine = std::move(all);
        } else {
          generator::Rng rng(generator::frame_seed(tree_seed, 0, 4));
          mine = reservoir_sample(all, per_tree, rng);
          std::sort(mine.begin(), mine.end());
        }
        uint64_t reported = 0;
        forest.trees[t - first] = train_tree(data, std::move(mine), quality, leaf_model, o.tree, tree_seed, [&](int) {
          progress.add();
          ++reported;
        });
        progress.add(levels - std::min(levels, reported));
      }
    });
  });
  progress.finish();

  if (summary) {
    const Forest::Shape s = forest.shape();
    summary->trees = end - first;
    summary->threads = threads;
    summary->samples = n;
    summary->samples_per_tree = per_tree;
    summary->nodes = s.nodes;
    summary->leaves = s.leaves;
    summary->max_depth = s.max_depth;
    summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return forest;
}

}  // namespace handforge::estimator
