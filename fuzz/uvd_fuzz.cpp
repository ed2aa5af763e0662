// Public `u v d` result and label files (estimator/eval/uvd_file_reader.h: `eval --pred`, `compare`),
// with the joint count of the ICVL (16), MSRA (21) or NYU (14) files chosen by the input's first byte.
#include "estimator/eval/uvd_file_reader.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  if (size == 0) return 0;
  constexpr int kJoints[] = {16, 21, 14};
  scratch.reset();
  const std::string path = scratch.write("pred.txt", fuzz::as_text(data + 1, size - 1));
  fuzz::expect_errors_only([&] {
    estimator::UvdFileReader reader(path, kJoints[data[0] % 3]);
    estimator::UvdLine line;
    while (reader.next(line)) {
    }
  });
  return 0;
}
