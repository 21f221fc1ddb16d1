// A recording folder as the eye tracker's software exports it — Tobii Pro Glasses 3
// (recording.g3, gazedata.gz, imudata.gz, eventdata.gz, scenevideo.mp4) or a Pupil Cloud
// "Timeseries Data + Scene Video" export of Neon or Pupil Invisible (info.json,
// scene_camera.json, world_timestamps.csv, gaze.csv, imu.csv, the .mp4) — detected from its
// files, with the scene camera's calibration and what is missing said plainly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/engine/lens_distortion.hpp"

namespace a4d {

enum class RecordingFormat { tobii_g3, pupil_cloud };
const char* to_string(RecordingFormat format);

struct RecordingFolder {
    RecordingFormat format = RecordingFormat::tobii_g3;
    std::string folder;
    // Files (full paths); empty when the folder lacks them.
    std::string gaze_file, imu_file, events_file, video_file, frame_times_file;
    std::optional<double> duration_s;       // from recording.g3 / info.json
    std::int64_t start_time_ns = 0;         // Pupil: the clock's zero (UTC ns); Tobii: 0
    CalibratedCamera camera;                // the scene camera (distortion: Brown 5 for Tobii, rational 8 for Pupil)
    bool camera_calibrated = false;         // false: nominal values only (the calibration file is missing)
    Eigen::Isometry3d camera_from_glasses = Eigen::Isometry3d::Identity();  // Tobii: X_cam = R·X_glasses + position (metres)
    std::vector<std::string> warnings;      // what is missing or odd
};

// The scene frames' times from the recording's frame-time file (Pupil: world_timestamps.csv),
// seconds on its clock; empty when it has none (Tobii: the video's presentation timestamps are
// the frame times). Throws a4d::Error naming the file and line.
std::vector<double> read_frame_times(const RecordingFolder& recording);

// Detects the format and reads the metadata; throws a4d::Error naming the folder when it is no
// recording either format knows, or naming the file when its metadata is malformed.
RecordingFolder open_recording(const std::string& folder);

}  // namespace a4d
