#include "attention4d/recordings/tum_trajectory.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "attention4d/core/error.hpp"

namespace a4d {

Trajectory read_tum(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot be opened (missing or unreadable)");
    Trajectory trajectory;
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
        ++number;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream fields(line);
        double v[8];
        for (double& value : v) {
            if (!(fields >> value)) {
                throw Error(path + ":" + std::to_string(number) + ": expected 8 numbers (timestamp tx ty tz qx qy qz qw)");
            }
        }
        Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
        if (q.norm() < 1e-9) throw Error(path + ":" + std::to_string(number) + ": the quaternion is zero");
        StampedPose pose;
        pose.time = v[0];
        pose.pose.linear() = q.normalized().toRotationMatrix();
        pose.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
        trajectory.push_back(pose);
    }
    return trajectory;
}

bool interpolate_pose(const Trajectory& trajectory, double t, Eigen::Isometry3d& pose, double max_gap) {
    if (trajectory.empty() || t < trajectory.front().time || t > trajectory.back().time) return false;
    auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                  [](const StampedPose& p, double time) { return p.time < time; });
    if (after == trajectory.begin() || after->time == t) {
        pose = after->pose;
        return true;
    }
    const StampedPose& a = *std::prev(after);
    const StampedPose& b = *after;
    if (b.time - a.time > max_gap) return false;
    const double w = (t - a.time) / (b.time - a.time);
    const Eigen::Quaterniond qa(a.pose.linear()), qb(b.pose.linear());
    pose = Eigen::Isometry3d::Identity();
    pose.linear() = qa.slerp(w, qb).toRotationMatrix();
    pose.translation() = (1 - w) * a.pose.translation() + w * b.pose.translation();
    return true;
}

void write_tum(const Trajectory& trajectory, const std::string& path) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) throw Error(path + ": cannot open the trajectory file for writing");
    std::fprintf(out, "# timestamp tx ty tz qx qy qz qw\n");
    for (const auto& p : trajectory) std::fprintf(out, "%.9f %s\n", p.time, tum_pose_text(p.pose).c_str());
    if (std::fclose(out) != 0) throw Error(path + ": writing the trajectory failed");
}

std::string tum_pose_text(const Eigen::Isometry3d& pose) {
    const Eigen::Quaterniond q(pose.linear());
    const Eigen::Vector3d t = pose.translation();
    char text[256];
    std::snprintf(text, sizeof text, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f", t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    return text;
}

}  // namespace a4d
