#pragma once
// Ray queries beyond the clean image, for the noise models (docs/design.md §5): e.g. the structured-light
// emitter's shadow test or time-of-flight supersampling at silhouette edges need rays that are not
// the camera's pixel rays, cast against the same scene the clean image was rendered from.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace handforge::render {

// A batch of rays against the scene of the last render: what noise models ask beyond the clean image.
class SceneQuery {
 public:
  virtual ~SceneQuery() = default;
  // For each ray (origin, unit-or-not direction; camera frame, m) the parametric distance t of the first
  // hit along origin + t * direction within (t_near, t_far), or +infinity. Also returns the hit label (0 = none).
  virtual void intersect(const std::vector<Eigen::Vector3f>& origins, const std::vector<Eigen::Vector3f>& directions,
                         float t_near, float t_far, std::vector<float>& t, std::vector<uint8_t>& label) const = 0;
  // What the scene knows of the last render's image, so noise models can skip rays that cannot hit:
  // for image row v, the extent [lo, hi] in u (pixels) of the projection of all geometry that can
  // occlude (everything but a background plane) meeting the line y = v (lo > hi when none does), and
  // the nearest depth (m) of that geometry. false = unknown (anything may occlude anywhere).
  virtual bool occluder_row_extent(int v, float& lo, float& hi, float& min_depth) const { return false; }
};

}  // namespace handforge::render
