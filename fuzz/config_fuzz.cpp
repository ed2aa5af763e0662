// Generator configs (generator/batch/generator_config.h: `handforge generate --config`), with the
// sampling, camera and noise sections they hold.
#include "fuzz/fuzz_support.h"
#include "generator/batch/generator_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  scratch.reset();
  const std::string path = scratch.write("config.json", fuzz::as_text(data, size));
  fuzz::expect_errors_only([&] { generator::read_generator_config(path); });
  return 0;
}
