// handforge dataset: operations on generated datasets (merge of shard outputs, verification).
#include <iostream>

#include "apps/verb.h"
#include "generator/dataset/dataset_merge.h"
#include "generator/dataset/dataset_verify.h"
#include "render/error.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct DatasetArgs {
  std::string merge_out;
  std::vector<std::string> merge_shards;
  std::string verify_dir;
  bool quiet = false;
};

const Verb verb("dataset", [](CLI::App& app) {
  auto a = std::make_shared<DatasetArgs>();
  auto* cmd = app.add_subcommand("dataset", "Operations on generated datasets (docs/formats.md)");
  cmd->require_subcommand(1);

  auto* merge = cmd->add_subcommand(
      "merge",
      "Join the outputs of 'handforge generate --shard K/N' (all N shards of one run) into OUT: the "
      "dataset a single run writes, same files, same bytes, same order. Shards of different runs, "
      "duplicates, gaps and overlaps are refused before anything is written.");
  merge->add_option("OUT", a->merge_out, "Output folder (new or empty; an interrupted merge resumes)")->required();
  merge->add_option("SHARD_DIR", a->merge_shards, "Finished shard folders, in any order")->required();
  merge->callback([a] {
    const MergeSummary s = merge_datasets(a->merge_out, a->merge_shards);
    std::cout << "merged " << s.shards << " shards into " << a->merge_out << ": " << s.frames
              << " frames, fingerprint " << s.fingerprint << "\n";
  });

  auto* verify = cmd->add_subcommand(
      "verify",
      "Check a finished dataset: dataset.json valid, frames.jsonl (or the tar shards) holding every "
      "frame in order, every image present and readable with the camera's size and bit depth, "
      "labels in 0..18, counts matching. Exit 1 with one line naming the first bad file.");
  verify->add_option("DIR", a->verify_dir, "Dataset folder")->required();
  verify->add_flag("--quiet", a->quiet, "Print nothing on success");
  verify->callback([a] {
    const VerifySummary s = verify_dataset(a->verify_dir);
    if (!a->quiet)
      std::cout << a->verify_dir << ": OK, " << s.frames << " frames, " << s.files << " files, "
                << s.bytes << " bytes\n";
  });
});

}  // namespace
}  // namespace handforge::apps
