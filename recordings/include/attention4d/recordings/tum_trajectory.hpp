// Trajectories in the TUM format: "timestamp tx ty tz qx qy qz qw" per line, '#' comments.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace a4d {

struct StampedPose {
    double time = 0;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<StampedPose>;

// The pose at time t, linear in position and spherical-linear in rotation between the two
// poses around t; false when t is outside the trajectory (which must be sorted by time), or
// when those two poses are more than `max_gap` seconds apart (a pose at exactly t is always used).
bool interpolate_pose(const Trajectory& trajectory, double t, Eigen::Isometry3d& pose,
                      double max_gap = std::numeric_limits<double>::infinity());

// Throws a4d::Error naming the file and line on a malformed line.
Trajectory read_tum(const std::string& path);
// Throws a4d::Error naming the file when it cannot be written.
void write_tum(const Trajectory& trajectory, const std::string& path);

// A pose as a TUM line writes it, "tx ty tz qx qy qz qw" (nanometre digits; also what
// `a4d process --initial-pose` reads).
std::string tum_pose_text(const Eigen::Isometry3d& pose);

}  // namespace a4d
