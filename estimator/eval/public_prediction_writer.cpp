#include "estimator/eval/public_prediction_writer.h"

#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/hand/joint_sets.h"

namespace handforge::estimator {

PublicPredictionWriter::PublicPredictionWriter(std::string path, const PublicFormat& format)
    : path_(std::move(path)), tmp_(temporary_path(path_)), format_(format) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error(path_ + ": cannot create for writing");
}

PublicPredictionWriter::~PublicPredictionWriter() {
  if (!finished_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void PublicPredictionWriter::write(
    const std::optional<std::array<Eigen::Vector3d, render::kJointCount>>& xyz_m, const std::string& name) {
  if (name.find_first_of(" \t\r\n") != std::string::npos)
    throw Error(path_ + ": frame name '" + name + "' contains whitespace, expected a single token");
  std::string line = name;
  const render::JointSet& set = render::joint_set(format_.joint_set);
  std::vector<Eigen::Vector3d> joints(set.joints.size(), Eigen::Vector3d::Zero());
  if (xyz_m) joints = render::map_joints(set, *xyz_m);
  char buf[96];
  for (const Eigen::Vector3d& p : joints) {
    const Eigen::Vector3d uvd = xyz_m ? public_xyz_m_to_uvd(format_, p) : Eigen::Vector3d::Zero();
    std::snprintf(buf, sizeof buf, "%s%.3f %.3f %.3f", line.empty() ? "" : " ", uvd.x(), uvd.y(), uvd.z());
    line += buf;
  }
  out_ << line << '\n';
  ++lines_;
}

void PublicPredictionWriter::finish() {
  out_.flush();
  if (!out_) throw Error(path_ + ": write failed");
  out_.close();
  commit_temporary(tmp_, path_);
  finished_ = true;
}

}  // namespace handforge::estimator
