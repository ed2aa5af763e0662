#pragma once
// What a frame record of a dataset must agree with (docs/formats.md, docs/reliability.md): its
// place in frames.jsonl, the layout, noise and source of dataset.json, and the ground truth a
// generated or imported dataset carries. DatasetReader applies these to every record it returns and
// to the counts at the end of the file, so train, eval, export, merge and verify all refuse the same
// inconsistent datasets with the same line.
#include <cstdint>
#include <string>

#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_info.h"

namespace handforge::generator {

// Throws Error("WHERE: ...") unless `frame` is frame `expected_index` of the dataset `info`
// describes: its id, file names and noise kind as dataset.json's layout says, the ground truth of a
// generated frame all present, and an imported frame's joints present exactly when dataset.json
// counts them so (what every reader relies on).
void check_frame_record(const DatasetFrame& frame, const DatasetInfo& info, uint64_t expected_index,
                        const std::string& where);

// What `dataset verify` checks beyond check_frame_record(): an imported frame's source format is
// that of the import, and joints are finite, in front of the camera (z >= 1 mm: no zeroed or
// denormal label) and their uvd is their projection through the dataset's camera.
void check_frame_details(const DatasetFrame& frame, const DatasetInfo& info, const std::string& where);

// Throws Error("WHERE: ...") unless `counts`, accumulated over every record, equal dataset.json's:
// one record per frame of [first, end) and the same per-kind counts.
void check_frame_counts(const DatasetCounts& counts, const DatasetInfo& info, const std::string& where);

}  // namespace handforge::generator
