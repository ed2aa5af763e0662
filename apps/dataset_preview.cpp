// handforge dataset preview: a contact sheet of N frames (depth | labels | skeleton, captioned)
// written as one PNG (generator/report/contact_sheet.h).
#include <iostream>
#include <optional>

#include "apps/verb.h"
#include "core/error.h"
#include "generator/report/contact_sheet.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct PreviewArgs {
  std::string dir, out;
  ContactSheetOptions options;
  std::optional<uint64_t> every, random_seed;
};

const Verb dataset_preview_verb("dataset preview", [](CLI::App& dataset) {
  auto a = std::make_shared<PreviewArgs>();
  auto* preview = dataset.add_subcommand(
      "preview",
      "Write a contact sheet of a native dataset: a grid of tiles, one per frame, each the frame's "
      "colour-mapped depth | part labels (thesis palette) | skeleton over grey depth (filled dots = "
      "visible joints, rings = occluded), captioned with frame id, view class and side. Frames without "
      "labels (imported captures) show depth only. Frames are spread evenly over the dataset unless "
      "--every or --random says otherwise.");
  preview->add_option("DIR", a->dir, "Dataset folder (native layout)")->required();
  preview->add_option("--out", a->out, "Output PNG (written atomically)")->required();
  preview->add_option("--frames", a->options.frames, "Number of tiles")->default_val(a->options.frames);
  preview->add_option("--columns", a->options.columns, "Tiles per row")->default_val(a->options.columns);
  auto* every = preview->add_option("--every", a->every, "Every K-th frame from the first (K >= 1)");
  preview->add_option("--random", a->random_seed, "N distinct frames drawn at random with this seed")->excludes(every);
  preview->add_flag("--noisy", a->options.noisy, "Show the noisy depth instead of the clean depth");
  preview->add_option("--tile-height", a->options.tile_image_height,
                      "Height of each tile's image in px (0 = the camera's height, at most 240)")
      ->default_val(a->options.tile_image_height);
  preview->callback([a] {
    if (a->every) {
      a->options.selection = FrameSelection::kEvery;
      a->options.every = *a->every;
    } else if (a->random_seed) {
      a->options.selection = FrameSelection::kRandom;
      a->options.seed = *a->random_seed;
    }
    const ContactSheetSummary s = write_contact_sheet(a->dir, a->out, a->options);
    std::cout << "wrote " << s.out << ": " << s.frames.size() << " frames in " << s.rows << " x " << s.columns
              << " tiles of " << s.tile_width << "x" << s.tile_height << " px (" << (s.panels ? "depth | labels | skeleton" : "depth only")
              << "), " << s.width << "x" << s.height << " px\n";
  });
});

}  // namespace
}  // namespace handforge::apps
