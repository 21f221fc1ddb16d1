// The camera pose at a gaze sample's own time, and what gave it (gaze_hits.csv's pose_source):
//   tracked      interpolated between the two tracked frames around it, when they are neighbours
//                (no frame between them was left untracked) or, without an IMU, close enough
//   imu_bridged  between two tracked frames with untracked frames between them (a loss, blank or
//                undecodable frames): the IMU's motion over the stretch, pinned to the tracked
//                frames at both ends — rotation from the gyro (gyro_bridge.hpp), position as the
//                straight line between the ends plus the filter's own departure from its chord,
//                which cancels the filter's drift to first order at both ends
//   imu_only     the IMU filter's pose, within a horizon after the last tracked frame (a loss not
//                yet recovered, or the recording's end)
//   none         neither: the sample gets no_pose
// Between neighbouring frames interpolation is preferred to the filter's forward estimate: on the
// end-to-end test's head path it is 3 mm against the filter's 9 mm. Across a loss it is not:
// the shortest turn between the ends is not the turn the head made.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/enum_names.hpp"
#include "attention4d/localization/gyro_bridge.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

enum class SamplePoseSource { tracked, imu_bridged, imu_only, none };
template <>
struct EnumNames<SamplePoseSource> {
    static constexpr std::pair<SamplePoseSource, const char*> names[] = {{SamplePoseSource::tracked, "tracked"},
                                                                         {SamplePoseSource::imu_bridged, "imu_bridged"},
                                                                         {SamplePoseSource::imu_only, "imu_only"},
                                                                         {SamplePoseSource::none, "none"}};
};
inline const char* to_string(SamplePoseSource source) { return enum_name(source); }

struct PoseLookup {
    const Trajectory& tracked;  // the tracked frames' poses, by time
    const Trajectory& imu;      // the filter's poses at IMU rate
    double max_gap;             // tracked frames further apart than this: no interpolation between them
    double imu_only_horizon;    // seconds after the last tracked frame the filter's pose is still taken
    // Every decoded frame's time: a frame between two tracked ones means a stretch to bridge.
    // Without it (or without `gyro`) no stretch is bridged.
    const std::vector<double>* frame_times = nullptr;
    const GyroBridge* gyro = nullptr;
    double imu_bridge_max = 2.0;  // longest stretch bridged, seconds (0: none)

    std::optional<Eigen::Isometry3d> at(double t, SamplePoseSource& source) const;

private:
    std::optional<Eigen::Isometry3d> bridged(double t, const StampedPose& a, const StampedPose& b) const;
    // The filter's position at t from its samples inside (from, to] only: the samples outside
    // belong to the posterior of another update (each tracked frame's correction lands on the
    // IMU samples after it).
    std::optional<Eigen::Vector3d> filter_position(double t, double from, double to) const;
};

}  // namespace a4d
