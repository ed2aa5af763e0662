#pragma once
// Real-synthetic pairs (thesis §4.1.1 "Pairing data", Fig. 4.2; docs/design.md §6): for each annotated
// real frame, its fitted pose and shape re-rendered with the same camera, stored beside the real
// frame. `handforge pair --data DIR --annotations FILE --out PAIRS` writes
//   PAIRS/real/       native dataset: pair i = the real depth (the depth the fit used), the labels
//                     transferred from the fit (annotate fit's label PNG), the fitted joints (xyz,
//                     uvd; visibility from the synthetic render), pose and shape
//   PAIRS/synthetic/  native dataset: pair i = the clean depth and labels rendered at that pose and
//                     shape, with the renderer's joints and visibility
//   PAIRS/pairs.jsonl one line per pair: {"pair": i, "frame": source id, "index": source index,
//                     "flags": [...]} -- frame i of real/ and frame i of synthetic/ are one pair,
//                     the real-synthetic association (Y of thesis Ch. 5) the STR forest trains on
//   PAIRS/preview.png contact sheets of both halves side by side (left real, right synthetic)
// Records without labels (annotate fit --no-labels) are refused: a pair needs the real labels.
// Flagged frames are left out unless include_flagged. Resumable and atomic (the dataset writer).
#include <cstdint>
#include <string>

namespace handforge::annotator {

struct PairOptions {
  bool include_flagged = false;  // also pair frames flagged for review
  bool noisy = true;             // the real half's depth: the noisy depth where present (as annotate fit)
  std::string model;             // hand model ("" = default)
  int preview_frames = 8;        // pairs on the preview sheet, 0 = no sheet
  bool progress = true;
  void validate() const;
};

struct PairSummary {
  std::string out;
  uint64_t pairs = 0;
  uint64_t left_out_flagged = 0;
  double seconds = 0.0;
  std::string brief_report() const;
};

PairSummary write_pairs(const std::string& data_dir, const std::string& annotations, const std::string& out_dir,
                        const PairOptions& options = {});

}  // namespace handforge::annotator
