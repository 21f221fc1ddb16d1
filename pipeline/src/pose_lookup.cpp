#include "attention4d/pipeline/pose_lookup.hpp"

#include <algorithm>
#include <iterator>

namespace a4d {

namespace {

std::optional<Eigen::Isometry3d> between(const Trajectory& poses, double t, double max_gap) {
    Eigen::Isometry3d pose;
    if (!interpolate_pose(poses, t, pose, max_gap)) return std::nullopt;
    return pose;
}

}  // namespace

std::optional<Eigen::Isometry3d> PoseLookup::at(double t, SamplePoseSource& source) const {
    source = SamplePoseSource::none;
    if (const auto pose = between(tracked, t, max_gap)) {
        source = SamplePoseSource::tracked;
        return pose;
    }
    const auto last = std::upper_bound(tracked.begin(), tracked.end(), t, [](double x, const StampedPose& p) { return x < p.time; });
    if (last == tracked.begin() || t - std::prev(last)->time > imu_only_horizon) return std::nullopt;
    const auto pose = between(imu, t, 0.1);
    if (pose) source = SamplePoseSource::imu_only;
    return pose;
}

}  // namespace a4d
