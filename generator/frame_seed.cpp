// frame_seed.h is header-only; this file keeps the generator library non-empty while its other
// units are written, and checks the mixing function at compile time.
#include "generator/frame_seed.h"

namespace handforge::generator {
static_assert(frame_seed(1, 0) != frame_seed(1, 1));
static_assert(frame_seed(1, 0) != frame_seed(2, 0));
static_assert(frame_seed(1, 0, 0) != frame_seed(1, 0, 1));
}  // namespace handforge::generator
