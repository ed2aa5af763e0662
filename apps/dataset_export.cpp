// handforge dataset export: a native dataset in the ICVL, NYU or MSRA 2015 layout
// (generator/formats/dataset_export.h, docs/formats.md "Public layouts").
#include <iomanip>
#include <iostream>

#include "apps/verb.h"
#include "generator/formats/dataset_export.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct ExportArgs {
  ExportOptions options;
  bool quiet = false;
};

const Verb dataset_export_verb("dataset export", [](CLI::App& dataset) {
  auto a = std::make_shared<ExportArgs>();
  ExportOptions& o = a->options;
  auto* cmd = dataset.add_subcommand(
      "export",
      "Write a finished native dataset in a public layout, exactly as that dataset lays out its files "
      "(docs/formats.md): icvl = Depth/<relpath> 16-bit PNG mm + labels.txt (16 joints u v d); nyu = "
      "depth_1_%07d.png (8-bit RGB, mm = G << 8 | B) + joint_data.mat (joint_names, joint_uvd, joint_xyz: "
      "cameras x frames x 36 x 3) + nyu14_uvd.txt; msra = P0/1/%06d_depth.bin (6 uint32 + float32 mm of the "
      "hand box) + joint.txt (21 joints x y z mm); hands2017 = images/image_D%08d.png (16-bit PNG mm) + "
      "Training_Annotation.txt (21 joints x y z mm, camera frame). The dataset's camera must be the "
      "format's (--camera icvl / nyu / msra / hands2017 when generating); nothing is resampled. Label files are written when every frame "
      "has joints; frames imported from the same format give back their original values. OUT appears "
      "only when complete (written as OUT.partial, then renamed).");
  cmd->add_option("DIR", o.dataset, "Finished native dataset folder (handforge generate or dataset import)")->required();
  cmd->add_option("--format", o.format, "Layout: icvl, nyu, msra or hands2017")->required();
  cmd->add_option("--out", o.out, "Output folder (must not exist or be empty)")->required();
  cmd->add_option("--depth", o.depth,
                  "Which depth to write: noisy (the sensor-noise depth) or clean (exact); default noisy when "
                  "the dataset has it, else clean");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary (errors are still printed)");
  cmd->callback([a] {
    a->options.progress = !a->quiet;
    const ExportSummary s = export_dataset(a->options);
    if (a->quiet) return;
    std::cout << "exported " << s.frames << " frames of " << a->options.dataset << " to " << s.out << " ("
              << s.format << " layout, " << s.depth << " depth, "
              << (s.joints ? "joints in" : "no joints: the dataset has none");
    for (size_t i = 0; i < s.label_files.size(); ++i) std::cout << (i ? ", " : " ") << s.label_files[i];
    std::cout << ") in " << std::fixed << std::setprecision(2) << s.seconds << " s\n";
  });
});

}  // namespace
}  // namespace handforge::apps
