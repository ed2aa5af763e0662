#pragma once
// Articulation samplers (docs/design.md §6). Every sampler returns articulation only
// (identity global transform; the view sampler and the placement set it) and always a pose within
// render::within_limits (with the options' extra thumb DoF setting).
//
//  - "uniform":  each angle uniform within its limits (thesis §4.1.1: random joint angles within
//                the constraints of Pavlovic et al. 1997); thumb_mcp_abd 0 unless extra_thumb_dof.
//  - "bending":  one bending parameter b ~ U[0, 1] per finger (thesis §5.6.1: "each finger was
//                controlled by a bending parameter, such that only realistic articulations ...").
//                Long fingers: MCP flex = b * 80 deg, PIP flex = b * 100 deg + N(0, jitter),
//                DIP = 2/3 PIP (Rijpkema & Girard), MCP abd = a * (1 - b) with a ~ U[-15, 15] deg
//                (flexed fingers adduct). Thumb: CMC flex = b * 45 deg, CMC abd = lerp(a_t, 35 deg,
//                b) with a_t ~ U[-10, 50] deg, MCP flex = b * 40 deg, IP flex = b * 40 deg +
//                N(0, jitter) -- b = 0 is the open hand, b = 1 the fist posture.
//  - "postures": a named posture (render/hand/postures.h) chosen uniformly from `postures` (all
//                when empty), every core angle perturbed by N(0, posture_sigma_deg), clamped.
//  - a path ending in ".jsonl": one pose JSON per line (render/hand/pose_io.h); frame i takes line
//                i mod N; only the articulation is used. Lines must be within limits.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "generator/sampling/collision.h"
#include "generator/sampling/random.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose.h"

namespace handforge::generator {

struct PoseSamplerOptions {
  std::string sampler = "bending";       // "uniform" | "bending" | "postures" | path/to/poses.jsonl
  bool extra_thumb_dof = false;          // sample thumb_mcp_abd (the optional 27th DoF)
  bool dip_coupling = false;             // uniform: DIP = 2/3 PIP instead of an independent DIP
  double bending_jitter_deg = 6.0;       // bending: sigma of the PIP (and thumb IP) jitter, deg
  double posture_sigma_deg = 8.0;        // postures: sigma of the per-angle perturbation, deg
  std::vector<std::string> postures;     // postures: names to mix (empty = all named postures)
  bool reject_collisions = true;         // re-draw self-intersecting poses (collision.h)
  CollisionOptions collision;            // the self-intersection test
  int max_attempts = 200;                // draws before giving up on a collision-free pose

  bool operator==(const PoseSamplerOptions&) const = default;
  // Throws Error naming the field (pose.<field>): a known sampler or a .jsonl path, sigmas in
  // [0, 45] deg, known posture names, max_attempts in [1, 100000], valid collision options.
  void validate() const;
};

class PoseSampler {
 public:
  virtual ~PoseSampler() = default;
  // One articulation for frame `index` from `rng` (the list sampler uses the index only).
  virtual render::HandPose draw(uint64_t index, Rng& rng) const = 0;
  // False when re-drawing cannot change the result (the list sampler), so no rejection is tried.
  virtual bool random() const { return true; }
};

// Builds the sampler named by options.sampler (validated first). The list sampler reads its file
// here; errors name the file and the line.
std::unique_ptr<PoseSampler> make_pose_sampler(const PoseSamplerOptions& options);

// The articulation of frame `index`: attempt k draws from stream_seed(run_seed, index, stream, k)
// until a pose is collision-free for `skeleton` (when options.reject_collisions and the sampler is
// random). Throws Error after options.max_attempts draws, naming the last contact.
render::HandPose sample_pose(const PoseSampler& sampler, const PoseSamplerOptions& options,
                             const render::RestSkeleton& skeleton, uint64_t run_seed,
                             uint64_t index, uint64_t stream = kStreamPose);

}  // namespace handforge::generator
