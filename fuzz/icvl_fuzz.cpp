// ICVL layout import (generator/formats/icvl_layout.cpp): the label file (labels.txt) or the depth file of a
// one-frame capture replaced by the input (layout_fuzz.h).
#include "fuzz/layout_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  handforge::fuzz::fuzz_layout({handforge::generator::PublicFormat::kIcvl, "labels.txt"}, data, size);
  return 0;
}
