// handforge cameras: the camera presets (intrinsics, noise model, working range).
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/verb.h"
#include "render/sensor/camera_presets.h"

namespace handforge::apps {
namespace {

using namespace handforge::render;

nlohmann::json preset_json(const CameraPreset& p) {
  const CameraIntrinsics& k = p.intrinsics;
  nlohmann::json noise = {{"kind", noise_kind_name(p.noise.kind)}};
  if (p.noise.kind == NoiseKind::kStructuredLight) {
    const StructuredLightParams& s = p.noise.structured_light;
    noise["baseline_m"] = s.baseline_m;
    noise["disparity_step_px"] = s.disparity_step_px;
    noise["sigma_base_m"] = s.sigma_base_m;
    noise["sigma_quad_m"] = s.sigma_quad_m;
    noise["sigma_z0_m"] = s.sigma_z0_m;
  } else if (p.noise.kind == NoiseKind::kTimeOfFlight) {
    const TofParams& t = p.noise.tof;
    noise["supersample"] = t.supersample;
    noise["sigma_base_m"] = t.sigma_base_m;
    noise["sigma_lin_m"] = t.sigma_lin_m;
    noise["sigma_quad_m"] = t.sigma_quad_m;
    noise["grazing_dropout_deg"] = t.grazing_dropout_deg;
  }
  return {{"name", p.name},
          {"description", p.description},
          {"width", k.width},
          {"height", k.height},
          {"fx", k.fx},
          {"fy", k.fy},
          {"cx", k.cx},
          {"cy", k.cy},
          {"noise", noise},
          {"min_range_m", p.min_range_m},
          {"max_range_m", p.max_range_m}};
}

void run(bool json) {
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const CameraPreset& p : camera_presets()) out.push_back(preset_json(p));
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << std::left << std::setw(19) << "name" << std::setw(9) << "size" << std::right
            << std::setw(9) << "fx" << std::setw(9) << "fy" << std::setw(8) << "cx" << std::setw(8)
            << "cy" << "  " << std::left << std::setw(17) << "noise" << "range (m)\n";
  for (const CameraPreset& p : camera_presets()) {
    const CameraIntrinsics& k = p.intrinsics;
    std::cout << std::left << std::setw(19) << p.name << std::setw(9)
              << (std::to_string(k.width) + "x" + std::to_string(k.height)) << std::right
              << std::fixed << std::setprecision(2) << std::setw(9) << k.fx << std::setw(9) << k.fy
              << std::setprecision(1) << std::setw(8) << k.cx << std::setw(8) << k.cy << "  "
              << std::left << std::setw(17) << noise_kind_name(p.noise.kind)
              << std::setprecision(2) << p.min_range_m << "-" << p.max_range_m << "\n";
  }
  std::cout << "\nPass --fx --fy --cx --cy --width --height to 'handforge render' to override any of "
               "these; 'handforge cameras --json' adds the descriptions and noise parameters.\n";
}

const Verb cameras_verb("cameras", [](CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand(
      "cameras", "List the camera presets: image size, intrinsics (px), noise model, working range");
  cmd->add_flag("--json", *json, "Print JSON with descriptions and noise parameters");
  cmd->callback([json] { run(*json); });
});

}  // namespace
}  // namespace handforge::apps
