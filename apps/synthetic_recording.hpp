// `a4d synth`: a recording with known truth, written in the Tobii Pro Glasses 3 layout so that it
// goes through the same readers as a real one. Scenario "walk": the bundled demo room, the
// wearer standing still for a second (the IMU filter's start) and then walking around the table
// (up to ~1 m/s, head turns below 60°/s); gaze at 100 Hz with fixations on what is in view,
// saccades, blinks and angular noise; an IMU in the glasses frame with MEMS noise and bias; the
// scene video rendered through the demo camera's lens distortion with vignetting and sensor noise
// (a camera never sees the map's albedo). Truth in truth/: camera poses (TUM) and every gaze
// sample's target.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Geometry>

#include "attention4d/localization/imu_sample.hpp"

namespace a4d::app {

struct SynthOptions {
    std::string scenario = "walk";
    std::string out;
    std::uint32_t seed = 1;
    double duration_s = 10.0;
    std::uint32_t width = 1920, height = 1080;  // the scene camera (the demo's Tobii calibration, scaled)
    double fps = 25.0;
    double gaze_hz = 100.0;
    double imu_hz = 100.0;
    double gaze_noise_deg = 0.5;
    double gaze_bias_deg = 0.0;  // a constant calibration error, to the right
    bool quiet = false;
};

struct SynthSummary {
    std::uint64_t frames = 0, gaze_samples = 0, valid_gaze_samples = 0, imu_samples = 0;
    std::string initial_pose;  // "tx ty tz qx qy qz qw" of the first frame (for --initial-pose)
};

// Throws a4d::Error naming what cannot be done (unknown scenario, unwritable folder, no video encoder).
SynthSummary write_synthetic_recording(const SynthOptions& options);

// What a noise-free IMU rigidly attached to a moving camera reads at time t: the specific force
// R^T (a − g) and the body rate, in the IMU frame (`imu_from_camera`: X_imu = T · X_cam), by
// central differences of the path (which must be smooth to its second derivative there).
ImuSample imu_on_path(const std::function<Eigen::Isometry3d(double)>& world_from_camera, double t,
                      const Eigen::Isometry3d& imu_from_camera, const Eigen::Vector3d& gravity_world);

}  // namespace a4d::app
