// The main job, `a4d process`: a recording folder and a map in, researcher-ready outputs out. It
// runs the stages of the paper's system figure, each usable alone (their headers say what goes in
// and out):
//   track_frames   scene frames → the camera's trajectory (track_frames.hpp)
//   map_gaze       gaze samples → hits, attention, rows (map_gaze.hpp)
//   copy_events    the recording's events → events.csv (write_outputs.hpp)
//   write_outputs  fixations, AOI metrics, attention pages and models, overlay, summary
// A run that stops part-way (an error, Ctrl-C, a kill) leaves whole rows and a summary.json that
// says where (run_record.hpp); --resume replays the frames tracking.csv holds (tracking_log.hpp)
// and goes on as the run would have.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "attention4d/core/error.hpp"

namespace a4d {

struct ProcessOptions {
    std::string recording, map, objects, out;
    // The other wearers of a joint recording, as objects (objects.json's format, each "wearer":
    // true): added to the scene for the gaze; the frames were tracked without them.
    std::string wearers;
    std::string map_aoi;  // AOI file for the map (its entry "map", else its only entry)
    // Without map_aoi: the map's named nodes (glTF nodes, OBJ objects and groups) are its AOIs,
    // as users name them in their scanning and modelling tools.
    bool map_aoi_from_names = true;
    // The scene camera's calibration (RecordingOptions::camera_file): needed for a Pupil Player
    // export, which has none; for another recording it replaces the folder's.
    std::string camera_file;
    std::optional<Eigen::Isometry3d> initial_pose;  // camera → world at the first frame; none: from anchor tags
    // With a search radius, initial_pose is only a hint: the first frame is tracked from poses
    // scattered within these bounds of it, and the best-matching (lowest NID) result starts the run.
    double hint_radius_m = 0;
    double hint_angle_deg = 0;
    int hint_candidates = 32;
    // Without initial_pose and without anchor tags the first frame's pose is searched for over the
    // whole map (localization/map_search.hpp), and so is a camera the tracker has lost for
    // map_search_after_loss_s (0: never after a loss). Off: a run needs one or the other.
    bool map_search = true;
    double map_search_after_loss_s = 0.5;
    double clock_offset_s = 0;                      // added to gaze times to put them on the video's clock
    // Frames are tracked at this width (aspect kept). `a4d bench process`, 1920×1080 walk: 320 px
    // tracks 2.5× faster than 640 (75 vs 255 ms a frame) within 3.0 mm mean / 6.8 mm worst of the
    // truth (640: 1.0 / 2.6 mm) — far inside what 0.5° of gaze noise moves a hit at 2 m (17 mm).
    // 0: the localizer's own default — 320 for nid, 960 (or the frame's width, if smaller) for
    // features: ORB needs pixels. Measured on scripts/table1's 1920×1080 recordings (ratio of
    // gaze APE to the floor, camera ATE): dynamic-still-1.5 at 320 px 5.6×, 0.44 m; at 960 px
    // 1.105×, 44 mm; at 1920 px 1.176×, 81 mm; static-walk at 960 px 1.000×, 1.7 mm; at 1920 px
    // 1.004×, 107 mm (1500 ORB features spread thinner over the larger frame).
    std::uint32_t tracking_width = 0;
    // "nid": the C* tracker and gaze through the ID pass; "features": the paper's baseline
    // (ORB + PnP against rendered key frames, gaze rays cast with Embree).
    std::string localizer = "nid";
    // Where nid computes NID (nid_evaluator.hpp): "auto" (native-cpu on a CPU device, the
    // shared-atomics shader on a GPU), "native-cpu", "shared-atomics" or "private-chunks".
    std::string nid_kernel = "auto";
    double max_pose_gap_s = 0.25;                   // gaze between tracked frames further apart: no_pose (or IMU only)
    double imu_only_horizon_s = 0.5;                // with an IMU: gaze up to this long after the last tracked frame gets an IMU-only pose
    double imu_bridge_max_s = 2.0;                  // with an IMU: stretches of untracked frames up to this long are bridged (pose_source imu_bridged)
    Eigen::Vector3d gravity_world = Eigen::Vector3d(0, -9.81, 0);  // the map's down (glTF: y up)
    bool use_imu = true;
    double foveal_sigma_deg = 1.0;
    double ivt_threshold_deg_s = 30.0;
    bool quiet = false;
    bool overlay = true;                            // write overlay.mp4
    bool report = true;                             // write report.html
    const std::atomic<bool>* stop = nullptr;        // set (Ctrl-C): finish the outputs and end
    // Told how far a stage is ("frames": frames done of the video's count; "gaze": samples of the
    // duration's estimate) as often as the console is, on the thread that runs the pipeline.
    std::function<void(const std::string& stage, std::uint64_t done, std::uint64_t total)> on_progress;
    // Continue the run in `out` that stopped (an error, Ctrl-C, a kill): the frames tracking.csv
    // has are replayed, not tracked again; the rest is done as in a fresh run.
    bool resume = false;

    bool stop_requested() const { return stop && stop->load(); }
};

struct ProcessSummary {
    std::uint64_t frames = 0, tracked_frames = 0, blank_frames = 0, gaze_samples = 0, rows = 0;
    bool interrupted = false;
};

// The outputs were written but the rows do not add up to the samples read (summary.json has the
// counts). Never expected; a distinct error so that scripts can tell it from bad input.
class AccountingError : public Error {
public:
    using Error::Error;
};

// `a4d process`'s exit codes (docs/cli.md).
enum ProcessExit : int { exit_done = 0, exit_error = 1, exit_accounting = 2, exit_interrupted = 3 };

// Throws a4d::Error naming the file or option when something cannot be done.
ProcessSummary run_process(const ProcessOptions& options);

}  // namespace a4d
