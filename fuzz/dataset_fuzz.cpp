// A native dataset folder (generator/dataset/dataset_reader.h, dataset_verify.h): the input holds
// dataset.json and frames.jsonl (split at fuzz_support.h's separator line); every record is read,
// then `dataset verify` runs on the folder.
#include "fuzz/fuzz_support.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_verify.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  const auto files = fuzz::split_files(fuzz::as_text(data, size), 2);
  const std::string dir = scratch.reset().string();
  scratch.write("dataset.json", files[0]);
  scratch.write("frames.jsonl", files[1]);
  fuzz::expect_errors_only([&] {
    generator::DatasetReader reader(dir);
    generator::DatasetFrame frame;
    while (reader.next(frame)) {
    }
  });
  fuzz::expect_errors_only([&] { generator::verify_dataset(dir); });
  return 0;
}
