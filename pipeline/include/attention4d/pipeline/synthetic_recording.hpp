// `a4d synth`: a recording with known truth, written in the Tobii Pro Glasses 3 layout so that it
// goes through the same readers as a real one. The world: the bundled demo room (4 × 6 m,
// furnished, generated in code), the paper's 0.24 m AprilTag board on a stand in the map or
// carried about, and optionally a walking skinned person (the project's own figure, or any glTF
// with a skin and a clip).
// The scenarios (synth_scenarios.hpp) are the paper's Table I experiments and a demo mix. Gaze at
// 100 Hz (synth_gaze_script.hpp); an IMU in the glasses frame with MEMS noise and bias; the scene
// video through the lens, with motion blur, vignetting, exposure drift and sensor noise
// (synth_camera.hpp).
//
// The recording folder: recording.g3, gazedata.gz, imudata.gz, scenevideo.mp4 (Tobii G3), map.glb
// (the world, or with map_gap the scan of it that a user's map would be),
// objects.json for `a4d process` (the carried board tracked by its AprilTags; the person driven by
// person_joints.jsonl, as a body estimator's output would), board.glb. And truth/:
//   world.glb             the world the video shows and the gaze truth is looked up in
//   camera.tum            camera → world at every frame
//   camera_at_gaze.tum    … at every gaze sample's time
//   objects.json          the objects as they really moved (board from board.tum's stream)
//   board.tum, board_poses.jsonl, person.tum   object → world over time
//   gaze.csv              per gaze sample: phase, exact and written pixel, the fixated target,
//                         the exact gaze 3D point and its object, and the floor: the written
//                         (noisy) pixel looked up with the true poses
//   initial_pose.txt, synth.json (the options, the IMU's bias and noise, the camera model, the map gap)
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Geometry>

#include "attention4d/core/imu_sample.hpp"
#include "attention4d/pipeline/synth_scenarios.hpp"
#include "attention4d/pipeline/video_file_writer.hpp"

namespace a4d {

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
    double motion_blur_ms = 8.0;  // the exposure time the video is blurred over (0: sharp)
    VideoCodec codec = VideoCodec::h264;  // the scene video's: H.264 as users' videos are, or MPEG-4 Part 2
    int b_frames = -1;                    // H.264's B-frames between references (-1: 3 for h264, 0 for mpeg4)
    bool map_gap = false;                 // map.glb as a scan of truth/world.glb (synth_map_gap.hpp), not the world itself
    std::uint64_t scan_triangles = 0;     // with map_gap: the scan as dense as a scanner's mesh, this many triangles at least
    std::string photos;                   // a folder of photographs for walls, floor and poster (synth_photographs.hpp); empty: patterns
    std::string person_model;     // glTF of a skinned person walking about, or kBuiltInFigure (empty: none)
    bool quiet = false;
};

// --person's name for the project's own skinned figure (engine's make_walking_figure), written
// into the recording as person.glb.
inline constexpr const char* kBuiltInFigure = "figure";

struct SynthSummary {
    std::uint64_t frames = 0, gaze_samples = 0, valid_gaze_samples = 0, imu_samples = 0;
    std::string initial_pose;  // "tx ty tz qx qy qz qw" of the first frame (for --initial-pose)
};

// Throws a4d::Error naming what cannot be done (unknown scenario, unwritable folder, no video encoder).
// "two-wearers": write_two_wearer_recordings().
SynthSummary write_synthetic_recording(const SynthOptions& options);

// One recording of a scenario (options.scenario is not looked at).
SynthSummary write_scenario_recording(SynthScenario scenario, const SynthOptions& options);

// The two-wearers scenario (synth_scenarios.hpp): OUT/A and OUT/B, each a recording as above with
// the other wearer in its world (truth/objects.json); OUT/study.json, a study of the two with
// their joint recording "pair" (synced by the event "sync"); OUT/truth/: joint.json (the clocks),
// social_episodes.csv and social_metrics.csv of the exact gaze (truth), and in truth/floor/ those of
// the written gaze with the true poses. The summary is A's.
SynthSummary write_two_wearer_recordings(const SynthOptions& options);

// What a noise-free IMU rigidly attached to a moving camera reads at time t: the specific force
// R^T (a − g) and the body rate, in the IMU frame (`imu_from_camera`: X_imu = T · X_cam), by
// central differences of the path (which must be smooth to its second derivative there).
ImuSample imu_on_path(const std::function<Eigen::Isometry3d(double)>& world_from_camera, double t,
                      const Eigen::Isometry3d& imu_from_camera, const Eigen::Vector3d& gravity_world);

}  // namespace a4d
