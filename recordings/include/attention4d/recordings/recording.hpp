// A recording, whichever eye tracker made it: what the pipeline reads from one, through one
// interface — the scene video and its frame times, the gaze stream, the IMU with its units and
// its place relative to the scene camera, the events, the scene camera's model, and the device's
// own facts. Each device's layout is one reader in a file of its own (tobii_g3_recording.cpp,
// tobii_g2_recording.cpp, pupil_cloud_recording.cpp, neon_native_recording.cpp,
// pupil_player_recording.cpp); open_recording()
// tells them apart from the folder's files.
// Everything streams: a stream's samples go to a callback one at a time, so an hour of 200 Hz
// gaze is never held whole.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/recordings/event_readers.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/imu_readers.hpp"

namespace a4d {

enum class RecordingFormat { tobii_g3, tobii_g2, pupil_cloud, neon_native, pupil_player };
const char* to_string(RecordingFormat format);

// What the user says about a recording beyond its folder.
struct RecordingOptions {
    // The scene camera's calibration (camera_file.hpp: an OpenCV camera matrix + distortion JSON,
    // or Pupil's .intrinsics). Given, it replaces whatever calibration the folder has (a Pupil
    // Player export has none); a file that cannot be read is an error naming it.
    std::string camera_file;
};

// The files a recording's streams are in (full paths; empty where the folder lacks one).
struct RecordingFiles {
    std::string gaze, imu, events, video, frame_times;
};

class Recording {
public:
    virtual ~Recording() = default;

    RecordingFormat format() const { return format_; }
    // The device that made it, in words ("Tobii Pro Glasses 3", "Pupil Labs Neon", …).
    const std::string& device() const { return device_; }
    const std::string& folder() const { return folder_; }
    const RecordingFiles& files() const { return files_; }
    // The recording's length from its metadata (none: it has none; the gaze span is then the
    // best guess).
    std::optional<double> duration_s() const { return duration_s_; }
    // The scene camera: intrinsics and distortion (Brown 5 for Tobii, rational 8 for Pupil), and
    // whether they are a calibration (the device's, or RecordingOptions::camera_file) or nominal
    // values (no calibration file).
    const CalibratedCamera& camera() const { return camera_; }
    bool camera_calibrated() const { return camera_calibrated_; }
    // What is missing or odd, said when the recording was opened.
    const std::vector<std::string>& warnings() const { return warnings_; }

    // The scene frames' times in seconds on the recording's clock, when the recording keeps them
    // beside the video (Pupil: world_timestamps.csv); empty when the video's own presentation
    // timestamps are the frame times (Tobii G3 and G2: the G2 reader puts gaze and IMU on the
    // video's clock). Throws a4d::Error naming the file and line.
    virtual std::vector<double> frame_times() const = 0;

    // Every gaze sample, in file order, on the recording's clock (gaze_readers.hpp says how
    // malformed lines are told and delivered).
    virtual GazeReadStatistics read_gaze(const GazeCallback& callback, const MalformedLineCallback& on_malformed = {}) const = 0;
    // The rate the device records gaze at, Hz (for progress estimates only; the stream's own
    // times are what counts).
    virtual double nominal_gaze_rate_hz() const = 0;

    // The IMU's samples in SI units in the IMU's own axes (device_imu.hpp); none when there is no
    // IMU file (files().imu empty).
    virtual ImuReadStatistics read_imu(const ImuCallback& callback) const = 0;
    // The scene camera in the IMU's frame (the filter's camera–IMU extrinsics); none when the
    // device's is not known here, in which case the IMU cannot help the tracking.
    virtual std::optional<Eigen::Isometry3d> imu_from_camera() const = 0;

    // The recording's events on the gaze stream's clock; malformed lines go to `on_malformed`
    // and are skipped. Nothing when there is no events file (files().events empty).
    virtual EventReadStatistics read_events(const EventCallback& callback, const MalformedLineCallback& on_malformed) const = 0;

protected:
    Recording(RecordingFormat format, std::string folder) : format_(format), folder_(std::move(folder)) {}

    RecordingFormat format_;
    std::string device_;
    std::string folder_;
    RecordingFiles files_;
    std::optional<double> duration_s_;
    CalibratedCamera camera_;
    bool camera_calibrated_ = false;
    std::vector<std::string> warnings_;

    // Replaces the camera with the one in `options.camera_file`, when given (the reader's size
    // stands unless the file has its own); calls after the reader has set its own camera.
    void use_camera_file(const RecordingOptions& options);
};

// Detects the layout from the folder's files and reads its metadata. Throws a4d::Error naming the
// folder when no reader knows it, or naming the file when its metadata (or options.camera_file)
// is malformed or missing.
std::unique_ptr<Recording> open_recording(const std::string& folder, const RecordingOptions& options = {});

}  // namespace a4d
