// handforge dataset import: an ICVL, NYU or MSRA 2015 layout (a real capture, labelled or not, or an
// export) as a native dataset (generator/formats/dataset_import.h, docs/formats.md "Public layouts").
#include <iomanip>
#include <iostream>

#include "apps/cancel_on_interrupt.h"
#include "apps/verb.h"
#include "core/error.h"
#include "generator/formats/dataset_import.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct ImportArgs {
  ImportOptions options;
  bool quiet = false;
};

const Verb dataset_import_verb("dataset import", [](CLI::App& dataset) {
  auto a = std::make_shared<ImportArgs>();
  ImportOptions& o = a->options;
  auto* cmd = dataset.add_subcommand(
      "import",
      "Read a public layout into a native dataset (source \"imported:<format>\"): depth always, joints when "
      "the layout's label file exists (icvl labels.txt, nyu joint_data.mat, msra joint.txt, hands2017 Training_Annotation.txt), converted to "
      "the 21 canonical joints (ICVL's DIPs and thumb CMC interpolated) and kept exactly as the file had "
      "them. No part labels, pose or shape: that is the annotator's job. Resumable (run the same command "
      "again after an interruption) and atomic; bad input is one error line naming the file and line, and "
      "leaves no partial dataset.");
  cmd->add_option("SRC", o.source,
                  "Folder of the layout: icvl: holds Depth/ (and labels.txt); nyu: holds depth_<k>_%07d.png "
                  "(and joint_data.mat); msra: holds P<s>/<gesture>/ folders; hands2017: holds images/ (and "
                  "Training_Annotation.txt)")->required();
  cmd->add_option("--format", o.format, "Layout: icvl, nyu, msra or hands2017")->required();
  cmd->add_option("--out", o.out, "Native dataset folder to write (new, empty, or an interrupted import of the same)")->required();
  cmd->add_option("--camera", o.camera,
                  "Camera preset of the capture ('handforge cameras'); default the format's own: icvl, nyu, msra, hands2017");
  cmd->add_option("--nyu-camera", o.nyu_camera, "NYU: which Kinect, 1..3 (depth_<k>_*.png and camera k of joint_data.mat)")
      ->default_val(1);
  cmd->add_option("--side", o.side,
                  "ICVL: right or left hands; places the thumb CMC, which ICVL does not label (default right)")
      ->default_val("right");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary (errors are still printed)");
  cmd->callback([a] {
    a->options.progress = !a->quiet;
    const ImportSummary s = [&] {
      const CancelOnInterrupt interrupt;
      a->options.cancel = interrupt.flag();
      return import_dataset(a->options);
    }();
    if (s.stopped_early)
      throw Error(s.out + ": interrupted after " + std::to_string(s.kept + s.imported) + " of " +
                  std::to_string(s.frames) + " frames; run the same command again to resume");
    if (a->quiet) return;
    if (s.already_complete) {
      std::cout << s.out << ": already complete (" << s.frames << " frames, fingerprint " << s.fingerprint << ")\n";
      return;
    }
    std::cout << "imported " << s.frames << " " << s.format << " frames into " << s.out << " (camera " << s.camera
              << ", " << (s.joints ? "with joints" : "depth only: no label file") << "), " << s.imported
              << " converted" << (s.kept ? ", " + std::to_string(s.kept) + " kept from an interrupted run" : "");
    if (s.rounded_pixels) std::cout << ", " << s.rounded_pixels << " depth values rounded to whole mm";
    std::cout << ", " << std::fixed << std::setprecision(2) << s.seconds << " s, fingerprint " << s.fingerprint << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
