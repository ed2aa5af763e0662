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
#include "generator/dataset/dataset_index.h"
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

// An annotation record chosen for pairing, with the dataset frame it annotates.
struct PairSource {
  const AnnotationRecord* record;
  const generator::DatasetFrame* frame;
};

// The records to pair, in file order: every record must name a dataset frame; flagged ones are left
// out unless include_flagged; a chosen one must have labels.
std::vector<PairSource> choose_records(const std::vector<AnnotationRecord>& records,
                                       const generator::DatasetIndex& index, const std::string& annotations,
                                       const PairOptions& o, PairSummary& s) {
  std::vector<PairSource> chosen;
  for (const auto& r : records) {
    const generator::DatasetFrame& frame = index.frame(r.frame, annotations);
    if (r.flagged() && !o.include_flagged) {
      ++s.left_out_flagged;
      continue;
    }
    if (!r.labels)
      throw Error(annotations + ": frame " + r.frame + ": no label map (annotate fit ran without labels); pairs need them");
    chosen.push_back({&r, &frame});
  }
  if (chosen.empty()) throw Error(annotations + ": no frame to pair (" + std::to_string(s.left_out_flagged) +
                                  " flagged frames left out; --include-flagged pairs them)");
  return chosen;
}

// dataset.json of one half ("real" or "synthetic"): the source's camera, and what the pairs were
// made from as the generator identity (so a run on other inputs does not resume into the folder).
generator::DatasetInfo half_info(const std::string& half, const generator::DatasetInfo& source, uint64_t count,
                                 const std::string& annotations, const PairOptions& o) {
  generator::DatasetInfo info;
  info.source = half == "real" ? std::string(generator::kSourceImportedPrefix) + "annotated" : generator::kSourceSynthetic;
  info.camera_name = source.camera_name;
  info.camera = source.camera;
  info.noise = render::NoiseModel{};
  info.labels = true;
  info.count = count;
  info.generator = {{"pair",
                     {{"half", half},
                      {"data", source.fingerprint()},
                      {"annotations", file_hash(annotations)},
                      {"include_flagged", o.include_flagged},
                      {"noisy", o.noisy},
                      {"model", o.model}}}};
  return info;
}

// What both halves of pair i record: the fitted pose and shape, the source's sequence, the fitted
// pose's viewpoint in the thesis grid (generator/sampling/viewpoint.h) and its palm.
generator::DatasetFrame pair_frame(uint64_t i, const PairSource& p, const render::CameraIntrinsics& camera) {
  const AnnotationRecord& r = *p.record;
  generator::DatasetFrame base;
  base.id = generator::frame_id(i);
  base.index = i;
  base.pose = r.pose;
  base.shape = r.shape;
  base.sequence = p.frame->sequence;
  base.frame_in_sequence = p.frame->frame_in_sequence;
  generator::FrameView view;
  generator::view_angles(r.pose.rotation.toRotationMatrix(), view.roll_deg, view.pitch_deg, view.yaw_deg);
  view.view_class = generator::view_class(generator::ViewOptions{}, view.roll_deg, view.pitch_deg, view.yaw_deg);
  base.view = view;
  Eigen::Vector3d palm = r.xyz_m[render::kWrist];
  for (int j : {render::kIndexMcp, render::kMiddleMcp, render::kRingMcp, render::kLittleMcp}) palm += r.xyz_m[j];
  palm /= 5.0;
  const Eigen::Vector2d palm_uv = camera.project(palm);
  base.palm = generator::FramePalm{palm_uv.x(), palm_uv.y(), palm.z()};
  return base;
}

// The synthetic half: the clean depth and labels rendered at the fit, with the renderer's joints.
void write_synthetic_half(generator::DatasetWriter& synthetic, generator::DatasetFrame syn,
                          const render::HandRenderResult& rendered) {
  syn.files = synthetic.paths(syn.index);
  syn.joints = joints_of(rendered);
  generator::FrameImages images;
  images.depth = rendered.image.depth;
  images.labels = rendered.image.labels;
  images.mask = rendered.image.mask;
  synthetic.write_frame(syn, images);
}

// The real half: the depth the fit used, the labels annotate fit transferred, the fitted joints
// with the synthetic render's visibility.
void write_real_half(generator::DatasetWriter& real, generator::DatasetFrame rl, const PairSource& p,
                     const render::HandRenderResult& rendered, const generator::DatasetReader& reader,
                     const std::string& annotations_dir, const PairOptions& o) {
  const AnnotationRecord& r = *p.record;
  const generator::DatasetFrame& f = *p.frame;
  const std::string depth_file = o.noisy && f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth;
  rl.files = real.paths(rl.index);
  generator::FrameSource origin;  // where the real half came from (the annotated dataset's frame)
  origin.format = "annotated";
  origin.file = depth_file;
  rl.source = origin;
  generator::FrameJoints joints;
  joints.xyz_m = r.xyz_m;
  joints.uvd = r.uvd;
  joints.visible = rendered.visible;
  rl.joints = joints;
  generator::FrameImages images;
  images.depth = render::read_depth_png(reader.path(depth_file));
  images.labels = render::read_label_png((fs::path(annotations_dir) / *r.labels).string());
  if (images.labels.size() != images.depth.size())
    throw Error(*r.labels + ": label map size differs from the frame's depth");
  images.mask = images.labels > 0;
  real.write_frame(rl, images);
}

// preview.png: contact sheets of both halves side by side (left real, right synthetic).
void write_preview(const std::string& out_dir, int frames) {
  generator::ContactSheetOptions sheet;
  sheet.frames = frames;
  sheet.columns = 1;
  const cv::Mat3b left = generator::make_contact_sheet(out_dir + "/real", sheet);
  const cv::Mat3b right = generator::make_contact_sheet(out_dir + "/synthetic", sheet);
  cv::Mat3b both;
  cv::hconcat(left, right, both);
  render::write_rgb_png(out_dir + "/preview.png", both);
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
  const generator::DatasetIndex index(reader);
  const generator::DatasetInfo& source = reader.info();
  const std::vector<AnnotationRecord> records = read_annotations(annotations);
  const std::string annotations_dir = fs::path(annotations).parent_path().string();
  PairSummary s;
  s.out = out_dir;
  const std::vector<PairSource> chosen = choose_records(records, index, annotations, o, s);

  fs::create_directories(out_dir);
  generator::DatasetWriter real(out_dir + "/real", half_info("real", source, chosen.size(), annotations, o));
  generator::DatasetWriter synthetic(out_dir + "/synthetic", half_info("synthetic", source, chosen.size(), annotations, o));
  const bool done = real.state() == generator::DatasetWriter::State::kComplete &&
                    synthetic.state() == generator::DatasetWriter::State::kComplete;
  std::map<render::Side, std::unique_ptr<render::HandRenderer>> renderers;
  Progress progress("pair", chosen.size(), 0, o.progress);
  std::ostringstream pairs;
  for (uint64_t i = 0; i < chosen.size(); ++i) {
    const AnnotationRecord& r = *chosen[i].record;
    pairs << json{{"pair", i}, {"frame", r.frame}, {"index", r.index}, {"flags", r.flags}}.dump() << "\n";
    progress.add();
    if (done || (real.frame_complete(i) && synthetic.frame_complete(i))) continue;
    auto& renderer = renderers[r.shape.side];
    if (!renderer)
      renderer = std::make_unique<render::HandRenderer>(render::load_model_or_default(o.model, r.shape.side));
    const std::optional<render::HandShape> shape =
        renderer->model().shape ? std::optional<render::HandShape>(r.shape) : std::nullopt;
    const render::HandRenderResult rendered = renderer->render(r.pose, shape, source.camera);
    const generator::DatasetFrame base = pair_frame(i, chosen[i], source.camera);
    if (!synthetic.frame_complete(i)) write_synthetic_half(synthetic, base, rendered);
    if (!real.frame_complete(i)) write_real_half(real, base, chosen[i], rendered, reader, annotations_dir, o);
  }
  progress.finish();
  if (real.state() != generator::DatasetWriter::State::kComplete) real.finish();
  if (synthetic.state() != generator::DatasetWriter::State::kComplete) synthetic.finish();
  write_file_atomic(out_dir + "/pairs.jsonl", pairs.str());
  if (o.preview_frames > 0) write_preview(out_dir, o.preview_frames);
  s.pairs = chosen.size();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace handforge::annotator
