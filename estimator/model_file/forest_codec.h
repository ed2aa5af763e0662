#pragma once
// Encoding of a Forest inside a model payload:
//   u32 tree count; per tree: u64 node count, nodes (u8 kind, 4 x f32 offsets m, f32 threshold m,
//   u32 left, u32 right, u32 payload), u64 payload count, (count + 1) x u64 offsets, u64 float
//   count, floats.
// read_forest() checks every count against the bytes left and every tree with Tree::validate(),
// and that every payload has `payload_floats` floats when that is given (> 0).
#include "estimator/forest/forest.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"

namespace handforge::estimator {

void write_forest(BinaryWriter& w, const Forest& forest);
Forest read_forest(BinaryReader& r, size_t payload_floats = 0);

}  // namespace handforge::estimator
