// The camera pose at a gaze sample's own time, and what gave it (gaze_hits.csv's pose_source):
//   tracked   interpolated between the two tracked frames around it, when they are close enough
//   imu_only  the IMU filter's pose, within a horizon after the last tracked frame (a loss, or the
//             recording's end)
//   none      neither: the sample gets no_pose
// Between good frames interpolation is preferred to the filter's forward estimate: on the
// end-to-end test's head path it is 3 mm against the filter's 9 mm.
#pragma once

#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "attention4d/core/enum_names.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

enum class SamplePoseSource { tracked, imu_only, none };
template <>
struct EnumNames<SamplePoseSource> {
    static constexpr std::pair<SamplePoseSource, const char*> names[] = {
        {SamplePoseSource::tracked, "tracked"}, {SamplePoseSource::imu_only, "imu_only"}, {SamplePoseSource::none, "none"}};
};
inline const char* to_string(SamplePoseSource source) { return enum_name(source); }

struct PoseLookup {
    const Trajectory& tracked;  // the tracked frames' poses, by time
    const Trajectory& imu;      // the filter's poses at IMU rate
    double max_gap;             // tracked frames further apart than this: no interpolation between them
    double imu_only_horizon;    // seconds after the last tracked frame the filter's pose is still taken

    std::optional<Eigen::Isometry3d> at(double t, SamplePoseSource& source) const;
};

}  // namespace a4d
