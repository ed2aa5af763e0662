#include "annotator/pair/pair_dataset.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <opencv2/core.hpp>

#include "annotator/track/annotation_record.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_writer.h"
#include "generator/report/contact_sheet.h"
#include "generator/sampling/viewpoint.h"
#include "render/hand/default_model.h"
#include "render/image/image_io.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::annotator {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return generator::fnv1a64_hex(s.str());
}

generator::FrameJoints joints_of(const render::HandRenderResult& r) {
  generator::FrameJoints j;
  j.xyz_m = r.joints;
  j.uvd = r.uvd;
  j.visible = r.visible;
  return j;
}

}  // namespace

void PairOptions::validate() const {
  if (preview_frames < 0 || preview_frames > 200)
    throw Error("--preview-frames " + std::to_string(preview_frames) + ": expected 0..200");
}

std::string PairSummary::brief_report() const {
  std::ostringstream s;
  s << "wrote " << pairs << " real-synthetic pairs";
  if (left_out_flagged) s << " (" << left_out_flagged << " flagged frames left out)";
  s << " in " << format_duration(seconds) << "\n  " << out << "/real/\n  " << out << "/synthetic/\n  " << out
    << "/pairs.jsonl";
  return s.str();
}

PairSummary write_pairs(const std::string& data_dir, const std::string& annotations, const std::string& out_dir,
                        const PairOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  generator::DatasetReader reader(data_dir);
  const generator::DatasetInfo& source = reader.info();
  std::map<std::string, generator::DatasetFrame> frames;
  for (generator::DatasetFrame f; reader.next(f);) frames[f.id] = f;
  const std::vector<AnnotationRecord> records = read_annotations(annotations);
  const std::string annotations_dir = fs::path(annotations).parent_path().string();

  PairSummary s;
  s.out = out_dir;
  std::vector<const AnnotationRecord*> chosen;
  for (const auto& r : records) {
    if (!frames.count(r.frame)) throw Error(annotations + ": frame " + r.frame + ": not in the dataset " + data_dir);
    if (r.flagged() && !o.include_flagged) {
      ++s.left_out_flagged;
      continue;
    }
    if (!r.labels)
      throw Error(annotations + ": frame " + r.frame + ": no label map (annotate fit ran without labels); pairs need them");
    chosen.push_back(&r);
  }
  if (chosen.empty()) throw Error(annotations + ": no frame to pair (" + std::to_string(s.left_out_flagged) +
                                  " flagged frames left out; --include-flagged pairs them)");

  auto info_for = [&](const std::string& half) {
    generator::DatasetInfo info;
    info.source = half == "real" ? std::string(generator::kSourceImportedPrefix) + "annotated" : generator::kSourceSynthetic;
    info.camera_name = source.camera_name;
    info.camera = source.camera;
    info.noise = render::NoiseModel{};
    info.labels = true;
    info.count = chosen.size();
    info.generator = {{"pair",
                       {{"half", half},
                        {"data", source.fingerprint()},
                        {"annotations", file_hash(annotations)},
                        {"include_flagged", o.include_flagged},
                        {"noisy", o.noisy},
                        {"model", o.model}}}};
    return info;
  };
  fs::create_directories(out_dir);
  generator::DatasetWriter real(out_dir + "/real", info_for("real"));
  generator::DatasetWriter synthetic(out_dir + "/synthetic", info_for("synthetic"));

  const bool done = real.state() == generator::DatasetWriter::State::kComplete &&
                    synthetic.state() == generator::DatasetWriter::State::kComplete;
  std::map<render::Side, std::unique_ptr<render::HandRenderer>> renderers;
  Progress progress("pair", chosen.size(), 0, o.progress);
  std::ostringstream pairs;
  for (uint64_t i = 0; i < chosen.size(); ++i) {
    const AnnotationRecord& r = *chosen[i];
    const generator::DatasetFrame& f = frames.at(r.frame);
    pairs << json{{"pair", i}, {"frame", r.frame}, {"index", r.index}, {"flags", r.flags}}.dump() << "\n";
    progress.add();
    if (done || (real.frame_complete(i) && synthetic.frame_complete(i))) continue;
    auto& renderer = renderers[r.shape.side];
    if (!renderer)
      renderer = std::make_unique<render::HandRenderer>(render::load_model_or_default(o.model, r.shape.side));
    const std::optional<render::HandShape> shape =
        renderer->model().shape ? std::optional<render::HandShape>(r.shape) : std::nullopt;
    const render::HandRenderResult rendered = renderer->render(r.pose, shape, source.camera);

    generator::DatasetFrame base;
    base.id = generator::frame_id(i);
    base.index = i;
    base.pose = r.pose;
    base.shape = r.shape;
    base.sequence = f.sequence;
    base.frame_in_sequence = f.frame_in_sequence;

    // The fitted pose's viewpoint in the thesis grid (generator/sampling/viewpoint.h), and its palm.
    generator::FrameView view;
    generator::view_angles(r.pose.rotation.toRotationMatrix(), view.roll_deg, view.pitch_deg, view.yaw_deg);
    view.view_class = generator::view_class(generator::ViewOptions{}, view.roll_deg, view.pitch_deg, view.yaw_deg);
    base.view = view;
    Eigen::Vector3d palm = r.xyz_m[render::kWrist];
    for (int j : {render::kIndexMcp, render::kMiddleMcp, render::kRingMcp, render::kLittleMcp}) palm += r.xyz_m[j];
    palm /= 5.0;
    const Eigen::Vector2d palm_uv = source.camera.project(palm);
    base.palm = generator::FramePalm{palm_uv.x(), palm_uv.y(), palm.z()};

    generator::DatasetFrame syn = base;
    syn.files = synthetic.paths(i);
    syn.joints = joints_of(rendered);
    generator::FrameImages syn_images;
    syn_images.depth = rendered.image.depth;
    syn_images.labels = rendered.image.labels;
    syn_images.mask = rendered.image.mask;
    if (!synthetic.frame_complete(i)) synthetic.write_frame(syn, syn_images);

    generator::DatasetFrame rl = base;
    rl.files = real.paths(i);
    generator::FrameSource origin;  // where the real half came from (the annotated dataset's frame)
    origin.format = "annotated";
    origin.file = o.noisy && f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth;
    rl.source = origin;
    generator::FrameJoints joints;
    joints.xyz_m = r.xyz_m;
    joints.uvd = r.uvd;
    joints.visible = rendered.visible;
    rl.joints = joints;
    generator::FrameImages real_images;
    real_images.depth =
        render::read_depth_png(reader.path(o.noisy && f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth));
    real_images.labels = render::read_label_png((fs::path(annotations_dir) / *r.labels).string());
    if (real_images.labels.size() != real_images.depth.size())
      throw Error(*r.labels + ": label map size differs from the frame's depth");
    real_images.mask = real_images.labels > 0;
    if (!real.frame_complete(i)) real.write_frame(rl, real_images);
  }
  progress.finish();
  if (real.state() != generator::DatasetWriter::State::kComplete) real.finish();
  if (synthetic.state() != generator::DatasetWriter::State::kComplete) synthetic.finish();
  {
    const std::string path = out_dir + "/pairs.jsonl";
    const std::string tmp = temporary_path(path);
    std::ofstream(tmp, std::ios::binary | std::ios::trunc) << pairs.str();
    commit_temporary(tmp, path);
  }
  if (o.preview_frames > 0) {
    generator::ContactSheetOptions sheet;
    sheet.frames = o.preview_frames;
    sheet.columns = 1;
    const cv::Mat3b left = generator::make_contact_sheet(out_dir + "/real", sheet);
    const cv::Mat3b right = generator::make_contact_sheet(out_dir + "/synthetic", sheet);
    cv::Mat3b both;
    cv::hconcat(left, right, both);
    render::write_rgb_png(out_dir + "/preview.png", both);
  }
  s.pairs = chosen.size();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace handforge::annotator
