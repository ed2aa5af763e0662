#include "render/raycast/amodal_mask.h"

#include "core/error.h"

namespace handforge::render {

void require_amodal_parts(const std::vector<uint8_t>& triangle_part, const std::string& source) {
  for (size_t i = 0; i < triangle_part.size(); ++i)
    if (triangle_part[i] > kPartForearm)
      throw Error(source + ": triangle " + std::to_string(i) + " has part label " +
                  std::to_string(triangle_part[i]) + ", expected 1.." + std::to_string(kPartForearm) +
                  " for an amodal mask (16 bits, one per hand part 1..16; 17 the forearm)");
}

}  // namespace handforge::render
