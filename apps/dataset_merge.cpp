// handforge dataset merge: joins shard outputs into the dataset one run would have written.
#include <iostream>

#include "apps/verb.h"
#include "generator/dataset/dataset_merge.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

const Verb dataset_merge_verb("dataset merge", [](CLI::App& dataset) {
  auto a = std::make_shared<MergeArgs>();
  auto* merge = dataset.add_subcommand(
      "merge",
      "Join the outputs of 'handforge generate --shard K/N' (all N shards of one run) into OUT: the "
      "dataset a single run writes, same files, same bytes, same order. Shards of different runs, "
      "duplicates, gaps and overlaps are refused before anything is written.");
  merge->add_option("OUT", a->out, "Output folder (new or empty; an interrupted merge resumes)")->required();
  merge->add_option("SHARD_DIR", a->shards, "Finished shard folders, in any order")->required();
  merge->callback([a] {
    const MergeSummary s = merge_datasets(a->out, a->shards);
    std::cout << "merged " << s.shards << " shards into " << a->out << ": " << s.frames
              << " frames, fingerprint " << s.fingerprint << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
