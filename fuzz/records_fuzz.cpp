// The JSON and JSON-lines records people edit or tools exchange: pose and shape files
// (render/hand/pose_io.h), clicks files (annotator/click/click_file.h) and annotation files
// (annotator/track/annotation_record.h). The input's first byte chooses the reader.
#include "annotator/click/click_file.h"
#include "annotator/track/annotation_record.h"
#include "fuzz/fuzz_support.h"
#include "render/hand/pose_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  if (size == 0) return 0;
  scratch.reset();
  const std::string path = scratch.write("record.json", fuzz::as_text(data + 1, size - 1));
  fuzz::expect_errors_only([&] {
    switch (data[0] % 4) {
      case 0: render::read_pose_json(path); break;
      case 1: render::read_shape_json(path); break;
      case 2: annotator::read_clicks_file(path); break;
      default: annotator::read_annotations(path); break;
    }
  });
  return 0;
}
