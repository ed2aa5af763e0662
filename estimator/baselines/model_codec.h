#pragma once
// Encodings of the option blocks the baseline models store next to their forests (so that a
// loaded model predicts exactly as the trained one did). Readers check every value.
#include "estimator/baselines/joint_votes.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"

namespace handforge::estimator {

void write_joint_offsets(BinaryWriter& w, const JointOffsets& offsets);
JointOffsets read_joint_offsets(BinaryReader& r);

void write_mean_shift_options(BinaryWriter& w, const MeanShiftOptions& o);
MeanShiftOptions read_mean_shift_options(BinaryReader& r);

void write_offset_modes_options(BinaryWriter& w, const OffsetModesOptions& o);
OffsetModesOptions read_offset_modes_options(BinaryReader& r);

void write_vote_aggregation(BinaryWriter& w, const VoteAggregation& o);
VoteAggregation read_vote_aggregation(BinaryReader& r);

}  // namespace handforge::estimator
