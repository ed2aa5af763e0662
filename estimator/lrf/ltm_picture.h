#pragma once
// Picture of a latent tree model (thesis Fig. 6.7) beside the distance matrix it was learnt from
// (Fig. 6.6): parts as filled dots in their label colours (render/hand/part_palette.h), latent
// vertices as dashed circles, the centroid as a cross; the matrix ordered like the tree's leaves,
// dark = near, so each finger shows as a block.
#include <string>

#include <Eigen/Core>

#include "estimator/lrf/latent_tree.h"

namespace handforge::estimator {

// parts: the part set (part_set.h), for the colours. Written atomically.
void write_latent_tree_png(const std::string& path, const LatentTree& tree, const Eigen::MatrixXd& distance,
                           const std::string& parts, const std::string& title);

}  // namespace handforge::estimator
