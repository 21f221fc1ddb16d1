// Writes a Tobii Pro Glasses 3 recording folder (recording.g3, gazedata.gz, imudata.gz) the way
// the glasses do (docs/formats.md), so recordings made here — synthetic ones with known truth — go
// through exactly the readers real ones go through. The scene video is the caller's to write
// (scenevideo.mp4 in the same folder).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/core/imu_sample.hpp"

namespace a4d {

class TobiiRecordingWriter {
public:
    // `camera_from_glasses`: X_cam = R·X_glasses + position (recording.g3's rotation and position,
    // the latter written in mm). Creates the folder; throws a4d::Error naming what cannot be written.
    TobiiRecordingWriter(const std::string& folder, const CalibratedCamera& camera, const Eigen::Isometry3d& camera_from_glasses);
    ~TobiiRecordingWriter();

    // A gaze sample at `time` (s from the start): the gaze point in pixels of the distorted scene
    // image, or none (a blink or lost eyes: "data":{}). Times must not decrease.
    void add_gaze(double time, const std::optional<Eigen::Vector2d>& pixel);
    // An IMU sample in the glasses frame, SI units (written in deg/s and m/s²).
    void add_imu(const ImuSample& sample);
    // An API event, as a study's software sends the glasses one (eventdata.gz: type "event",
    // data.tag).
    void add_event(double time, const std::string& tag);
    // Closes the streams and writes recording.g3 with the counts and `duration_s`.
    void finish(double duration_s);

private:
    struct Streams;
    std::string folder_;
    CalibratedCamera camera_;
    Eigen::Isometry3d camera_from_glasses_;
    std::unique_ptr<Streams> streams_;
    std::uint64_t gaze_samples_ = 0, valid_gaze_samples_ = 0;
    double last_gaze_time_ = -1e300;
};

}  // namespace a4d
