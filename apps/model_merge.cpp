// handforge model merge: joins the model shards of 'handforge train --shard K/N' into the model file
// one run would have written (estimator/model_file/model_shard.h).
#include <iostream>

#include "apps/verb.h"
#include "estimator/model_file/model_shard.h"

namespace handforge::apps {
namespace {

struct ModelMergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

const Verb model_merge_verb("model merge", [](CLI::App& model) {
  auto a = std::make_shared<ModelMergeArgs>();
  auto* merge = model.add_subcommand(
      "merge",
      "Join the model shards of 'handforge train --shard K/N' (all N shards of one run, each a task of its "
      "own, e.g. a Slurm array task) into OUT: the model file a single run writes, byte for byte. Shards of "
      "different runs (other data, options, seed or tree count), duplicates and missing shards are refused "
      "before anything is written.");
  merge->add_option("OUT", a->out, "Model file to write (atomically)")->required();
  merge->add_option("SHARD", a->shards, "Model shard files, in any order")->required();
  merge->callback([a] {
    const estimator::ModelMergeSummary s = estimator::merge_model_shards(a->shards, a->out);
    std::cout << "merged " << s.shards << " " << s.kind << " shards into " << s.out << ": " << s.trees << " trees\n";
  });
});

}  // namespace
}  // namespace handforge::apps
