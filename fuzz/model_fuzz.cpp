// Model files (estimator/model_file/model_file.h) through every loader: load_estimator() for the
// pose estimators and load_segmenter() for the segmentation forest. The payload checksum is
// rewritten (checksum_fixup.h) unless the input's last byte is odd, which keeps the container's own
// checks fuzzed too.
#include "estimator/registry/load_estimator.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "fuzz/checksum_fixup.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  std::string file(fuzz::as_text(data, size));
  // Header: magic (8), version (4), kind length K (4), kind, payload size (8), checksum (8).
  if (size > 16 && data[size - 1] % 2 == 0) {
    uint32_t kind = 0;
    std::memcpy(&kind, data + 12, 4);
    if (kind < size) fuzz::fix_checksum(file, 24 + size_t{kind}, 32 + size_t{kind});
  }
  scratch.reset();
  const std::string path = scratch.write("model.hfm", file);
  fuzz::expect_errors_only([&] { estimator::load_estimator(path); });
  fuzz::expect_errors_only([&] { estimator::load_segmenter(path); });
  return 0;
}
