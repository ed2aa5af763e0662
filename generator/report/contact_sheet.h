#pragma once
// `handforge dataset preview DIR --out sheet.png`: a contact sheet of N frames of a native dataset,
// for people to see at a glance what a corpus holds. Each tile is the single-frame preview of
// render/image/preview.h (colour-mapped depth | part labels in the thesis palette | skeleton over
// grey depth), scaled to the tile height, with a caption strip below it (frame id, view class, side).
// Frames without labels or joints (imported real captures) show their depth only: when none of the
// chosen frames has labels the tiles are depth panels alone, otherwise the missing panels stay dark.
//
// Sheet geometry (px): tiles are tile_width x tile_height (image tile_image_height + caption),
// laid out in `rows` rows and `columns` columns with kSheetGap between tiles and around the sheet:
//   width  = columns * tile_width  + (columns + 1) * kSheetGap
//   height = rows    * tile_height + (rows + 1)    * kSheetGap
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handforge::generator {

inline constexpr int kSheetGap = 4;  // px between tiles

enum class FrameSelection {
  kSpread,  // N frames evenly spread over the dataset: positions floor(j n / N)
  kEvery,   // every K-th frame from the first: positions 0, K, 2K, ...
  kRandom,  // N distinct frames drawn uniformly with `seed` (then shown in frame order)
};

struct ContactSheetOptions {
  int frames = 12;        // tiles (fewer when the dataset or the --every stride has fewer), >= 1
  int columns = 3;        // tiles per row, >= 1 (fewer when there are fewer tiles)
  FrameSelection selection = FrameSelection::kSpread;
  uint64_t every = 1;     // kEvery: the stride K >= 1
  uint64_t seed = 0;      // kRandom
  bool noisy = false;     // show the noisy depth instead of the clean one (needs noisy files)
  // Height of each tile's image, px (the preview is scaled to it, aspect kept); 0 = the camera's
  // height, at most 240. Range 0 or 32..2048.
  int tile_image_height = 0;
  // Throws Error naming the option: frames >= 1 ("--frames 0: expected at least 1"), columns >= 1,
  // every >= 1, tile height in range.
  void validate() const;
};

struct ContactSheetSummary {
  std::string out;
  std::vector<uint64_t> frames;  // global frame indices shown, in tile order
  int rows = 0, columns = 0;
  int tile_width = 0, tile_height = 0;  // px, caption included
  int width = 0, height = 0;            // px of the sheet
  bool panels = true;                   // depth | labels | skeleton (false: depth only)
};

// The sheet as an RGB image (channel order R, G, B). Throws Error naming the file when DIR is not
// a readable native dataset or a chosen frame's image is bad.
cv::Mat3b make_contact_sheet(const std::string& dir, const ContactSheetOptions& options,
                             ContactSheetSummary* summary = nullptr);
// make_contact_sheet written as an RGB PNG at `out` (atomic).
ContactSheetSummary write_contact_sheet(const std::string& dir, const std::string& out,
                                        const ContactSheetOptions& options);

// Positions (0-based, within the folder's n frames, ascending) the selection picks.
std::vector<uint64_t> select_frames(uint64_t n, const ContactSheetOptions& options);

}  // namespace handforge::generator
