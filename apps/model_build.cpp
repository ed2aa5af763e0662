// handforge model build: author the project's default skinned hand mesh (render/hand/mesh_builder)
// and write it as glTF 2 binary, optionally with a picture of it in several postures.
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "apps/verb.h"
#include "core/error.h"
#include "render/hand/gltf_writer.h"
#include "render/hand/mesh_builder.h"
#include "render/hand/mesh_snapshot.h"

namespace handforge::apps {

namespace {

using namespace handforge::render;

struct ModelBuildArgs {
  std::string out = "assets/models/default_hand.glb";
  std::string picture;
  std::vector<std::string> postures = PostureSheetOptions{}.postures;
  MeshBuildOptions mesh;
};

void run_build(const ModelBuildArgs& args) {
  MeshBuildSummary summary;
  const HandModel model = build_default_model(args.mesh, &summary);
  const std::filesystem::path out(args.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  write_glb(model, args.out);
  const auto& t = summary.topology;
  std::cout << "wrote " << args.out << "\n"
            << "  vertices      " << summary.vertices << "\n"
            << "  triangles     " << summary.triangles << "\n"
            << "  watertight    " << (t.watertight ? "yes" : "no") << " (boundary edges "
            << t.boundary_edges << ", non-manifold edges " << t.nonmanifold_edges
            << ", components " << t.components << ", Euler characteristic "
            << t.euler_characteristic << ")\n"
            << "  min triangle  " << std::setprecision(3) << t.min_triangle_area * 1e6 << " mm^2\n"
            << "  volume        " << t.signed_volume * 1e6 << " cm^3\n"
            << "  time          " << std::fixed << std::setprecision(2) << summary.total_seconds
            << " s (meshing " << summary.mesh_seconds << " s)\n";
  if (!args.picture.empty()) {
    PostureSheetOptions sheet;
    sheet.postures = args.postures;
    const std::filesystem::path pic(args.picture);
    if (pic.has_parent_path()) std::filesystem::create_directories(pic.parent_path());
    write_png(render_posture_sheet(model, sheet), args.picture);
    std::cout << "wrote " << args.picture << "\n";
  }
}

const Verb model_build_verb("model build", [](CLI::App& model) {
  auto args = std::make_shared<ModelBuildArgs>();
  auto* cmd = model.add_subcommand(
      "build",
      "Author the default skinned hand mesh: a smooth union of capsule / slab signed distance\n"
      "fields around the reference skeleton, meshed with CGAL, skinned to the 16 bones, with part\n"
      "ids 1..17, written as glTF 2 binary (.glb). Deterministic: same options, same bytes.");
  cmd->add_option("--out,-o", args->out, "output .glb path")->capture_default_str();
  cmd->add_option("--resolution", args->mesh.resolution,
                  "mesher radius bound in metres, ~ longest edge (smaller = more triangles)")
      ->capture_default_str();
  cmd->add_option("--distance-bound", args->mesh.distance_bound,
                  "max facet-to-surface distance in metres")
      ->capture_default_str();
  cmd->add_option("--finger-blend", args->mesh.finger_blend,
                  "smooth-union radius of fingers into the palm, metres")
      ->capture_default_str();
  cmd->add_option("--palm-thickness", args->mesh.palm_thickness, "palm thickness, metres")
      ->capture_default_str();
  cmd->add_option("--forearm-length", args->mesh.forearm_length,
                  "forearm stub length below the wrist, metres")
      ->capture_default_str();
  cmd->add_option("--weight-falloff", args->mesh.weight_falloff,
                  "skin-weight falloff distance, metres (larger = smoother joints)")
      ->capture_default_str();
  cmd->add_option("--picture", args->picture,
                  "also write a PNG of the model in several postures (e.g. "
                  "docs/images/default_hand_postures.png)");
  cmd->add_option("--postures", args->postures, "postures shown in the picture")
      ->capture_default_str();
  cmd->callback([args] { run_build(*args); });
});

}  // namespace
}  // namespace handforge::apps
