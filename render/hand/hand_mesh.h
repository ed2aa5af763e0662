#pragma once
// A skinned hand mesh bound to a rest skeleton (docs/design.md §4).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/hand/kinematics.h"
#include "render/hand/shape.h"

namespace handforge::render {

inline constexpr int kMaxInfluences = 4;

using VerticesF = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;      // #V x 3, m
using TrianglesI = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;   // #F x 3
using BoneIndices = Eigen::Matrix<uint8_t, Eigen::Dynamic, kMaxInfluences, Eigen::RowMajor>;
using BoneWeights = Eigen::Matrix<float, Eigen::Dynamic, kMaxInfluences, Eigen::RowMajor>;

struct HandMesh {
  VerticesF vertices;                // #V x 3, bind pose, model frame, m
  TrianglesI triangles;              // #F x 3, counter-clockwise seen from outside
  BoneIndices bone_index;            // #V x 4, canonical bones 0..15
  BoneWeights bone_weight;           // #V x 4, each row sums to 1, unused influences 0
  std::vector<uint8_t> vertex_part;  // #V, part labels 1..17
  std::vector<uint8_t> triangle_part;  // #F, part label of each triangle (its majority vertex part)

  int vertex_count() const { return static_cast<int>(vertices.rows()); }
  int triangle_count() const { return static_cast<int>(triangles.rows()); }
};

// A mesh with the skeleton it is bound to. For the parametric default model `shape` holds the
// bind shape, and other shapes pose it through bone scales; imported rigs have no shape.
struct HandModel {
  HandMesh mesh;
  RestSkeleton skeleton;                                 // the bind skeleton (zero pose)
  std::array<Eigen::Affine3d, kBoneCount> inverse_bind;  // inverse bone transforms at bind
  std::optional<HandShape> shape;                        // set for parametric models
  std::string source;                                    // file it came from, for messages

  // Sets inverse_bind from `skeleton` at the zero pose.
  void bind();
  // The rest skeleton to pose this model with: the parametric skeleton of `shape` when the model
  // is parametric, else its own (a shape given for a non-parametric model throws Error).
  RestSkeleton skeleton_for(const std::optional<HandShape>& shape) const;
};

// The same model mirrored x -> -x (right <-> left): vertices mirrored, winding flipped.
HandModel mirrored(const HandModel& model);

// Assigns triangle_part from vertex_part (majority vote, ties to the lowest vertex index).
void assign_triangle_parts(HandMesh& mesh);

}  // namespace handforge::render
