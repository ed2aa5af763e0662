#pragma once
// Shared fixtures of the tracking and CLI tests, made once per test binary in a temporary folder:
// a short smooth sequence (noisy structured light, forearm, background plane, a sampled hand shape:
// not the database's reference shape), and a small pose database.
#include <filesystem>
#include <string>

#include "annotator/click/simulated_clicks.h"
#include "generator/batch/generate.h"
#include "generator/posedb/pose_database_build.h"
#include "generator/posedb/pose_database_file.h"

namespace handforge::annotator::testing {

struct SequenceFixture {
  std::string root, data, posedb;
};

inline generator::GeneratorConfig sequence_config(int frames) {
  generator::GeneratorConfig c;
  c.count = frames;
  c.seed = 5;
  c.camera = "icvl";
  c.noise = "structured-light";
  c.sampling.shape.left_fraction = 0.0;
  c.sampling.placement.distance_m = {0.45, 0.6};
  c.sampling.view.pitch_deg = {-30, 30};
  c.sampling.view.yaw_deg = {-40, 40};
  c.sampling.forearm.probability = 1.0;
  c.sampling.background.probability = 1.0;
  c.sampling.background.gap_m = {0.15, 0.3};
  c.sampling.sequence.enabled = true;
  c.sampling.sequence.frames = frames;
  return c;
}

inline const SequenceFixture& sequence_fixture() {
  static const SequenceFixture f = [] {
    SequenceFixture s;
    s.root = (std::filesystem::temp_directory_path() / ("handforge_annotate_fixture_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(s.root);
    std::filesystem::create_directories(s.root);
    s.data = s.root + "/seq";
    generator::GenerateOptions g;
    g.config = sequence_config(12);
    g.out = s.data;
    g.threads = 1;
    g.progress = false;
    generator::generate(g);
    generator::PoseDatabaseOptions d;
    d.count = 8192;
    d.seed = 2;
    s.posedb = s.root + "/db.hfdb";
    generator::write_pose_database(generator::build_pose_database(d), s.posedb);
    std::atexit([] { std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                               ("handforge_annotate_fixture_" + std::to_string(::getpid()))); });
    return s;
  }();
  return f;
}

}  // namespace handforge::annotator::testing
