#pragma once
// A small software renderer for pictures of the hand mesh (docs/, `model build --picture`):
// orthographic z-buffer triangle rasteriser, Lambert shading, coloured by the part palette
// (part_palette.h). Not the depth renderer (that is Embree, render/raycast): this only has to show
// what the mesh looks like, without a window or a GPU.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/hand/hand_mesh.h"

namespace handforge::render {

// One view of posed vertices (#V x 3, m, model/camera frame as produced by pose_mesh): the points
// are rotated by `view` and projected orthographically along +z (camera looks along +z, image y
// down), `pixels_per_metre` around `centre` (m, after rotation) at the image centre.
// Returns an 8-bit BGR image of width x height, white background.
cv::Mat render_mesh_view(const HandMesh& mesh, const VerticesF& posed, const Eigen::Matrix3d& view,
                         const Eigen::Vector3d& centre, double pixels_per_metre, int width,
                         int height);

struct PostureSheetOptions {
  std::vector<std::string> postures = {"open", "fist", "point", "spread", "pinch"};
  int tile = 360;  // pixels, square tile per posture and view
};

// A sheet of the model in the named postures (render/hand/postures.h), one column per posture:
// top row the palm view (the camera view at identity rotation), bottom row seen from the thumb
// side at 3/4. Each tile is labelled with its posture name.
cv::Mat render_posture_sheet(const HandModel& model, const PostureSheetOptions& options = {});

// Writes an 8-bit BGR image as PNG through OpenImageIO, atomically (path.tmp, then rename).
void write_png(const cv::Mat& bgr, const std::string& path);

}  // namespace handforge::render
