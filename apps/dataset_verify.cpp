// handforge dataset verify: checks a finished dataset file by file.
#include <iostream>

#include "apps/verb.h"
#include "generator/dataset/dataset_verify.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct VerifyArgs {
  std::string dir;
  bool quiet = false;
};

const Verb dataset_verify_verb("dataset verify", [](CLI::App& dataset) {
  auto a = std::make_shared<VerifyArgs>();
  auto* verify = dataset.add_subcommand(
      "verify",
      "Check a finished dataset: dataset.json valid, frames.jsonl (or the tar shards) holding every "
      "frame in order, every image present and readable with the camera's size and bit depth, "
      "labels in 0..18, counts matching. Exit 1 with one line naming the first bad file.");
  verify->add_option("DIR", a->dir, "Dataset folder")->required();
  verify->add_flag("--quiet", a->quiet, "Print nothing on success");
  verify->callback([a] {
    const VerifySummary s = verify_dataset(a->dir);
    if (!a->quiet)
      std::cout << a->dir << ": OK, " << s.frames << " frames, " << s.files << " files, " << s.bytes
                << " bytes\n";
  });
});

}  // namespace
}  // namespace handforge::apps
