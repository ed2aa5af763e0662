#pragma once
// --gmm-components, --confident-distance, --reject-sigma and --bone-tolerance: the STR kinematic
// refinement's options (estimator/str/kinematic_refinement.h, eq. 5.11-5.15), shared by the verbs
// that fit it to a pose database (train --kind str --posedb, model refine).
#include <CLI/CLI.hpp>
#include <string>

#include "estimator/str/kinematic_refinement.h"

namespace handforge::apps {

// Binds the options to `v` (whose values are the defaults shown); `scope` prefixes each description
// ("str: " where other kinds share the verb).
inline void add_refinement_options(CLI::App& cmd, estimator::RefinementOptions& v, const std::string& scope) {
  cmd.add_option("--gmm-components", v.components,
                 scope + "Gaussian components N of each viewpoint's mixture over the pose database (eq. 5.11; k-means "
                         "clusters of its poses; default " + std::to_string(v.components) + ")");
  cmd.add_option("--confident-distance", v.confident_distance_m,
                 scope + "t_q (m): a joint whose two vote modes are closer than this is high-confidence and keeps its "
                         "vote (eq. 5.13; default " + CLI::detail::to_string(v.confident_distance_m) + ")");
  cmd.add_option("--reject-sigma", v.reject_sigma,
                 scope + "a high-confidence joint further than this many standard deviations from the matched pose is "
                         "impossible: rebuilt from its parent (default " + CLI::detail::to_string(v.reject_sigma) + ")");
  cmd.add_option("--bone-tolerance", v.bone_tolerance,
                 scope + "a high-confidence joint whose bone to its parent is this fraction longer or shorter than the "
                         "matched pose's is impossible (default " + CLI::detail::to_string(v.bone_tolerance) + ")");
}

}  // namespace handforge::apps
