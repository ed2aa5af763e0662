// Pose databases (generator/posedb/pose_database_file.h: `posedb build` output, read by the annotator's
// fits). The payload checksum is rewritten (checksum_fixup.h) unless the input's last byte is odd.
#include "fuzz/checksum_fixup.h"
#include "fuzz/fuzz_support.h"
#include "generator/posedb/pose_database_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  std::string file(fuzz::as_text(data, size));
  // Header: magic (8), version (4), payload size (8), checksum (8), payload.
  if (size > 0 && data[size - 1] % 2 == 0) fuzz::fix_checksum(file, 20, 28);
  scratch.reset();
  const std::string path = scratch.write("poses.hfdb", file);
  fuzz::expect_errors_only([&] { generator::read_pose_database(path); });
  return 0;
}
