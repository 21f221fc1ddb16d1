// Stage 1 of `a4d process`: scene frames → the camera's trajectory. Per frame: decode, undistort
// to the tracking camera, localize against key frames rendered from the map (the guess: the IMU
// filter's prediction when there is an IMU, else constant velocity from the last two tracked
// frames), the filter's update, and the AprilTags of tag-tracked objects; each frame's row goes
// to tracking.csv as it is done (or, with --resume, is replayed from it). Writes
// trajectory.tum and trajectory_imu.tum.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/localization/error_state_filter.hpp"
#include "attention4d/localization/gyro_bridge.hpp"
#include "attention4d/pipeline/process.hpp"
#include "attention4d/pipeline/run_scene.hpp"
#include "attention4d/pipeline/run_state.hpp"
#include "attention4d/recordings/recording.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace a4d {

// What tracking gives the later stages.
struct FrameTrack {
    PinholeIntrinsics tracking;       // the camera frames were tracked with (undistorted, at the tracking width)
    std::string nid_kernel;           // where nid computed NID (nid_kernel_name); empty for another localizer
    std::vector<double> frame_times;  // every decoded frame's time, as tracking used it (video_frame_times.hpp)
    Trajectory tracked;               // camera → world of each tracked frame
    Trajectory imu;                   // the filter's camera poses at IMU rate (its estimates as it had them)
    std::size_t imu_samples = 0;      // IMU samples the filter took
    std::optional<GyroBridge> gyro;   // the gyro over the recording (with an IMU): bridges stretches of untracked frames
    FilterStatistics filter;
    // Where the first pose came from (summary.json's first_pose: source "given", "hint search",
    // "anchor tags" or "map search", the frame, and the search's figures), and every map-wide
    // search made (for the first pose and after losses).
    nlohmann::json first_pose = nlohmann::json::object();
    nlohmann::json map_searches = nlohmann::json::array();
};

// Counts go to run.summary (frames, tracked_frames, blank_frames), warnings to run.notes; each
// tag-tracked object's track in scene.objects() is filled and smoothed. Stops early, keeping
// what it has, when options.stop is set. Throws a4d::Error naming the file or option.
FrameTrack track_frames(const Recording& recording, RunScene& scene, const ProcessOptions& options, RunState& run);

// The tracker's camera: the calibrated one undistorted and scaled to `width` pixels across.
PinholeIntrinsics tracking_intrinsics(const CalibratedCamera& camera, std::uint32_t width);

}  // namespace a4d
