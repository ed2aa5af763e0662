// handforge render: one posed hand rendered through a camera preset to depth, labels, EXR, JSON and
// a preview, optionally its amodal part mask.
#include <algorithm>
#include <iostream>
#include <optional>
#include <vector>

#include "apps/verb.h"
#include "core/error.h"
#include "render/hand/default_model.h"
#include "render/hand/joint_limits.h"
#include "render/hand/pose_io.h"
#include "render/hand/postures.h"
#include "render/image/frame_files.h"
#include "render/image/image_io.h"
#include "render/noise/apply_noise.h"
#include "render/raycast/hand_placement.h"
#include "render/raycast/hand_renderer.h"
#include "render/sensor/camera_presets.h"

namespace handforge::apps {
namespace {

using namespace handforge::render;

struct RenderArgs {
  std::string camera = "icvl";
  IntrinsicsOverrides overrides;
  std::string posture;
  std::string pose_file;
  std::string shape_file;
  std::string side;
  std::string model;
  std::vector<double> view;  // roll, pitch, yaw (deg)
  std::optional<double> distance;
  std::string noise = "none";
  uint64_t seed = 0;
  bool clamp = false;
  bool amodal = false;
  std::optional<double> background;
  std::vector<double> forearm;  // length m [, flexion deg [, deviation deg]]
  int threads = 1;
  std::string out;
};

void run(const RenderArgs& a) {
  const CameraPreset& preset = camera_preset(a.camera);
  const CameraIntrinsics camera = apply_overrides(preset.intrinsics, a.overrides);

  HandPose pose = a.pose_file.empty() ? posture(a.posture) : read_pose_json(a.pose_file);
  const std::string source = a.pose_file.empty() ? "posture " + a.posture : a.pose_file;
  LimitOptions limits;
  limits.extra_thumb_dof = pose.angles[kThumbMcpAbd] != 0.0;
  if (a.clamp) pose = clamp_to_limits(pose, limits);
  std::string violation;
  if (!within_limits(pose, limits, &violation))
    throw Error(source + ": " + violation + " (pass --clamp to clamp it into the limits)");

  HandShape shape = a.shape_file.empty() ? HandShape{} : read_shape_json(a.shape_file);
  if (!a.side.empty()) shape.side = side_from_name(a.side, "--side");
  const HandModel model = load_model_or_default(a.model, shape.side);
  // Shapes pose the parametric default model only; an imported rig keeps its own proportions.
  std::optional<HandShape> used_shape;
  if (model.shape) used_shape = a.shape_file.empty() && a.side.empty() ? *model.shape : shape;
  else if (!a.shape_file.empty())
    throw Error(a.shape_file + ": shape parameters apply only to the parametric default model, not "
                "to " + model.source);

  // A named posture has no global transform: it is placed by --view / --distance (default: the
  // palm centre on the optical axis, 0.5 m or inside the sensor's working range).
  std::optional<double> distance = a.distance;
  if (!distance && a.pose_file.empty())
    distance = std::clamp(0.5, preset.min_range_m + 0.05, preset.max_range_m);
  const Eigen::Vector3d rpy = a.view.empty() ? Eigen::Vector3d::Zero()
                                             : Eigen::Vector3d(a.view[0], a.view[1], a.view[2]);
  if (!a.view.empty() || distance)
    pose = place_hand(pose, model.skeleton_for(used_shape), rpy, distance);

  NoiseModel noise = preset.noise;
  noise.kind = noise_kind_from_name(a.noise);
  const NoiseKind kind = noise.kind;
  const NoiseInputs needs = noise.needs();
  HandRenderOptions options;
  options.render.threads = a.threads;
  options.render.normals = needs.normals;
  options.render.amodal = a.amodal;
  options.background_depth_m = a.background;
  if (!a.forearm.empty()) {
    ForearmParams f;
    f.length_m = a.forearm[0];
    if (a.forearm.size() > 1) f.flexion_deg = a.forearm[1];
    if (a.forearm.size() > 2) f.deviation_deg = a.forearm[2];
    options.forearm = f;
  }
  options.noise_queries = needs.occluder_extents;
  HandRenderer renderer(model);
  const HandRenderResult result = renderer.render(pose, used_shape, camera, options);

  cv::Mat1f depth = result.image.depth;
  nlohmann::json noise_json = {{"kind", noise_kind_name(kind)}};
  if (kind != NoiseKind::kNone) {
    depth = apply_noise(noise, camera, result.image.depth, result.image.labels, result.image.normals,
                        &renderer.scene(), a.seed, 0);
    noise_json["seed"] = a.seed;
    noise_json["params_of"] = preset.name;
  }

  FrameRecord record;
  record.camera_name = a.overrides.any() ? preset.name + "+overrides" : preset.name;
  record.camera = camera;
  record.pose = pose;
  record.shape = used_shape;
  record.model_source = model.source;
  record.noise = noise_json;
  record.result = &result;
  record.depth = &depth;
  std::vector<std::string> paths;
  for (const std::string& p : write_frame_files(a.out, record)) paths.push_back(p);
  if (a.amodal) {
    paths.push_back(a.out + ".amodal.png");
    write_amodal_png(paths.back(), result.image.amodal);
  }

  int visible = 0;
  for (bool v : result.visible) visible += v;
  std::cout << "rendered " << source << " through " << record.camera_name << " (" << camera.width
            << "x" << camera.height << "): " << cv::countNonZero(result.image.mask)
            << " hand pixels, " << visible << "/21 joints visible, noise " << noise_kind_name(kind)
            << "\n";
  for (const auto& p : paths) std::cout << "  " << p << "\n";
}

const Verb render_verb("render", [](CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render",
      "Render one posed hand to PREFIX.depth.png (16-bit mm), PREFIX.label.png (parts 0-18), "
      "PREFIX.exr (Z m, label, mask, intrinsics), PREFIX.json (camera, pose, shape, 21 joints with "
      "xyz, uvd, visibility) and PREFIX.preview.png; with --amodal also PREFIX.amodal.png");
  cmd->add_option("--camera", a->camera, "Camera preset (see 'handforge cameras')")->capture_default_str();
  cmd->add_option("--width", a->overrides.width, "Override the preset's image width (px)");
  cmd->add_option("--height", a->overrides.height, "Override the preset's image height (px)");
  cmd->add_option("--fx", a->overrides.fx, "Override the focal length fx (px)");
  cmd->add_option("--fy", a->overrides.fy, "Override the focal length fy (px)");
  cmd->add_option("--cx", a->overrides.cx, "Override the principal point cx (px; pixel centres at integers)");
  cmd->add_option("--cy", a->overrides.cy, "Override the principal point cy (px)");
  auto* p = cmd->add_option("--posture", a->posture, "Named posture (see 'handforge pose --list')");
  auto* f = cmd->add_option("--pose", a->pose_file,
                            "Pose JSON file (translation_m, rotation_wxyz, angles_rad|angles_deg); "
                            "its global transform is kept unless --view / --distance are given")
                ->check(CLI::ExistingFile);
  p->excludes(f);
  cmd->add_option("--shape", a->shape_file, "Shape JSON file (default: the model's bind shape)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--side", a->side, "left or right hand (overrides the shape's side)")
      ->check(CLI::IsMember({"left", "right"}));
  cmd->add_option("--model", a->model,
                  "Hand model file (glTF/FBX/Collada rig; default: $HANDFORGE_MODEL, else the bundled "
                  "models/default_hand.glb in share/handforge/ beside the installed binary, or in "
                  "assets/ of the checkout for a build-tree binary)");
  cmd->add_option("--view", a->view,
                  "ROLL,PITCH,YAW in degrees, applied to the hand about its palm centre: pitch about "
                  "the camera x axis, then yaw about y, then roll about the optical axis. 0,0,0 = "
                  "upright hand, palm towards the camera")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--distance", a->distance,
                  "Depth (m) of the palm centre, placed on the optical axis (default for a posture: "
                  "0.5 m, moved into the camera's working range)");
  cmd->add_option("--background", a->background,
                  "Add a background plane perpendicular to the optical axis at this depth (m), label 18");
  cmd->add_option("--forearm", a->forearm,
                  "Add a forearm capsule beyond the mesh's stub: LENGTH[,FLEXION[,DEVIATION]] (m from the "
                  "wrist, up to 0.5; wrist flexion towards the palm and radial deviation in degrees), label 17")
      ->delimiter(',')
      ->expected(1, 3);
  cmd->add_option("--noise", a->noise,
                  "Sensor noise on the depth: none, structured-light or tof (with the camera "
                  "preset's parameters); labels stay clean")
      ->check(CLI::IsMember({"none", "structured-light", "tof"}))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Noise seed (the result depends on it only)")->capture_default_str();
  cmd->add_flag("--amodal", a->amodal,
                "Also write PREFIX.amodal.png: 16-bit PNG whose bit k-1 is set where hand part k (1-16) "
                "projects, visible or hidden behind other parts (docs/formats.md)");
  cmd->add_flag("--clamp", a->clamp, "Clamp joint angles into the anatomical limits instead of failing");
  cmd->add_option("--threads", a->threads, "Ray-casting threads (0 = all cores); the image does not depend on it")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output path prefix, e.g. out/frame0")->required();
  cmd->callback([a] {
    if (a->posture.empty() && a->pose_file.empty())
      throw Error("render: give --posture NAME or --pose POSE.json (see --help)");
    run(*a);
  });
});

}  // namespace
}  // namespace handforge::apps
