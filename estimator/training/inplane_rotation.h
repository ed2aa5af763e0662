#pragma once
// In-plane rotation of a training frame, the augmentation of the thesis' ICVL protocol (§4.1.1:
// 20K captured frames and their in-plane rotations make the 180K training frames). The frame is
// rotated about the camera's optical axis, the one rotation that maps a depth image to a depth
// image exactly: a point keeps its depth z and its pixel turns about the principal point, so the
// rotated joints are R_z(angle) times the recorded ones. Pixels are resampled nearest-neighbour
// (labels stay labels); pixels whose source falls outside the frame read 0 (missing, background).
#include <cstdint>

#include "estimator/training/training_frames.h"

namespace handforge::estimator {

// The angle of copy `copy` (1..K) of frame `frame_index`: uniform in [-max_deg, max_deg], drawn
// from (augmentation seed, frame index, copy) only.
double inplane_angle_deg(const InplaneAugmentation& augment, uint64_t frame_index, uint64_t copy);

// Rotates f's depth, labels and joints by angle_deg about the optical axis (positive: from +x
// towards +y, i.e. clockwise in the image, whose y points down).
void rotate_inplane(LoadedFrame& f, double angle_deg, const render::CameraIntrinsics& camera);

}  // namespace handforge::estimator
