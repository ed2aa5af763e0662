#include "render/energy/render_compare.h"

#include "core/error.h"

namespace handforge::render {

HypothesisEnergy hypothesis_energy(HandRenderer& renderer, const ObservedDepth& observed,
                                   const CameraIntrinsics& camera, const HandPose& pose,
                                   const std::optional<HandShape>& shape, bool rasterize, double tau) {
  if (observed.depth().cols != camera.width || observed.depth().rows != camera.height)
    throw Error("golden energy: observed depth is " + std::to_string(observed.depth().cols) + "x" +
                std::to_string(observed.depth().rows) + ", expected the camera's " +
                std::to_string(camera.width) + "x" + std::to_string(camera.height));
  HandRenderOptions options;  // ray cast: culled to the hand's projected box
  options.rasterize = rasterize;
  const HandRenderResult r = renderer.render(pose, shape, camera, options);
  return {golden_energy(observed, r.image.depth, r.image.region, tau), r.image.region, r.image.cast_pixels};
}

}  // namespace handforge::render
