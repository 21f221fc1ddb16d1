#include "attention4d/pipeline/pose_lookup.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace a4d {

namespace {

std::optional<Eigen::Isometry3d> between(const Trajectory& poses, double t, double max_gap) {
    Eigen::Isometry3d pose;
    if (!interpolate_pose(poses, t, pose, max_gap)) return std::nullopt;
    return pose;
}

constexpr double kSameTime = 1e-9;  // seconds: a frame time repeated in another list

}  // namespace

std::optional<Eigen::Vector3d> PoseLookup::filter_position(double t, double from, double to) const {
    const auto first = std::upper_bound(imu.begin(), imu.end(), from, [](double x, const StampedPose& p) { return x < p.time; });
    const auto end = std::upper_bound(imu.begin(), imu.end(), to, [](double x, const StampedPose& p) { return x < p.time; });
    if (std::distance(first, end) < 2) return std::nullopt;
    // The two samples around t, or the two nearest at either end (extrapolated linearly: at most
    // one IMU period).
    auto hi = std::upper_bound(first, end, t, [](double x, const StampedPose& p) { return x < p.time; });
    if (hi == first) ++hi;
    if (hi == end) --hi;
    const StampedPose& p = *std::prev(hi);
    const StampedPose& q = *hi;
    if (q.time - p.time > 0.1) return std::nullopt;  // dropped samples
    const double w = (t - p.time) / (q.time - p.time);
    return Eigen::Vector3d((1 - w) * p.pose.translation() + w * q.pose.translation());
}

std::optional<Eigen::Isometry3d> PoseLookup::bridged(double t, const StampedPose& a, const StampedPose& b) const {
    const Eigen::Quaterniond ra(a.pose.linear()), rb(b.pose.linear());
    const std::optional<Eigen::Quaterniond> rotation = gyro->rotation_at(t, a.time, ra, b.time, rb);
    if (!rotation) return std::nullopt;
    const double w = (t - a.time) / (b.time - a.time);
    Eigen::Vector3d position = (1 - w) * a.pose.translation() + w * b.pose.translation();
    const auto fa = filter_position(a.time, a.time, b.time), fb = filter_position(b.time, a.time, b.time), ft = filter_position(t, a.time, b.time);
    if (fa && fb && ft) position += *ft - ((1 - w) * *fa + w * *fb);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = rotation->toRotationMatrix();
    pose.translation() = position;
    return pose;
}

std::optional<Eigen::Isometry3d> PoseLookup::at(double t, SamplePoseSource& source) const {
    source = SamplePoseSource::none;
    const auto after = std::upper_bound(tracked.begin(), tracked.end(), t, [](double x, const StampedPose& p) { return x < p.time; });
    if (after != tracked.begin() && after != tracked.end() && std::abs(std::prev(after)->time - t) > kSameTime) {
        const StampedPose& a = *std::prev(after);
        const StampedPose& b = *after;
        // An untracked frame between them: the stretch is bridged by the IMU where it can be.
        bool stretch = false;
        if (frame_times) {
            const auto frame = std::upper_bound(frame_times->begin(), frame_times->end(), a.time + kSameTime);
            stretch = frame != frame_times->end() && *frame < b.time - kSameTime;
        }
        if (stretch && gyro && b.time - a.time <= imu_bridge_max) {
            if (auto pose = bridged(t, a, b)) {
                source = SamplePoseSource::imu_bridged;
                return pose;
            }
        }
    }
    if (const auto pose = between(tracked, t, max_gap)) {
        source = SamplePoseSource::tracked;
        return pose;
    }
    const auto last = after;
    if (last == tracked.begin() || t - std::prev(last)->time > imu_only_horizon) return std::nullopt;
    const auto pose = between(imu, t, 0.1);
    if (pose) source = SamplePoseSource::imu_only;
    return pose;
}

}  // namespace a4d
