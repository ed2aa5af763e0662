// Rigged hand models through the rig loader (render/hand/rig_loader.h: `--model`), as glTF binary
// files (the format of the bundled models, assets/models/*.glb).
#include "fuzz/fuzz_support.h"
#include "render/hand/rig_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace handforge;
  static fuzz::Scratch scratch;
  scratch.reset();
  const std::string path = scratch.write("hand.glb", fuzz::as_text(data, size));
  fuzz::expect_errors_only([&] { render::load_hand_model(path); });
  return 0;
}
