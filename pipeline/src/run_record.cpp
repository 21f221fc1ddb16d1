#include "attention4d/pipeline/run_record.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"

namespace fs = std::filesystem;

namespace a4d {

namespace {

// The options a run's frames depend on: --resume continues only a run made with the same ones.
// (The rest — AOIs, foveal sigma, I-VT, clock offset, overlay — shape only the later stages,
// which a resumed run does again whole, so they may change.)
const char* const kFrameSettings[] = {"recording", "camera_file", "map", "objects", "localizer", "tracking_width", "use_imu", "initial_pose",
                                      "hint_radius_m", "hint_angle_deg", "hint_candidates", "gravity",
                                      "map_search", "map_search_after_loss_s"};

// The rows of a table on disk (lines after the header); 0 when it is not there.
std::uint64_t rows_on_disk(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::uint64_t lines = 0;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) lines += std::count(buffer, buffer + in.gcount(), '\n');
    return lines > 0 ? lines - 1 : 0;
}

}  // namespace

nlohmann::json run_settings(const ProcessOptions& o) {
    nlohmann::json settings;
    settings["recording"] = o.recording;
    settings["camera_file"] = o.camera_file;
    settings["map"] = o.map;
    settings["objects"] = o.objects;
    if (!o.wearers.empty()) settings["wearers"] = o.wearers;
    settings["localizer"] = o.localizer;
    settings["tracking_width"] = o.tracking_width;  // as given (0: the localizer's default)
    settings["use_imu"] = o.use_imu;
    settings["initial_pose"] = o.initial_pose ? nlohmann::json(tum_pose_text(*o.initial_pose)) : nlohmann::json();
    settings["hint_radius_m"] = o.hint_radius_m;
    settings["hint_angle_deg"] = o.hint_angle_deg;
    settings["hint_candidates"] = o.hint_candidates;
    settings["map_search"] = o.map_search;
    settings["map_search_after_loss_s"] = o.map_search_after_loss_s;
    settings["gravity"] = {o.gravity_world.x(), o.gravity_world.y(), o.gravity_world.z()};
    settings["map_aoi"] = o.map_aoi;
    settings["map_aoi_from_names"] = o.map_aoi_from_names;
    settings["clock_offset_s"] = o.clock_offset_s;
    settings["max_pose_gap_s"] = o.max_pose_gap_s;
    settings["imu_only_horizon_s"] = o.imu_only_horizon_s;
    settings["imu_bridge_max_s"] = o.imu_bridge_max_s;
    settings["foveal_sigma_deg"] = o.foveal_sigma_deg;
    settings["ivt_threshold_deg_s"] = o.ivt_threshold_deg_s;
    return settings;
}

// --resume: the run in `out` (its summary.json, when there is one) had the same frame settings.
void check_resumable(const std::string& out, const nlohmann::json& settings) {
    const std::string path = out + "/summary.json";
    if (!fs::exists(path)) return;  // killed before it wrote one: tracking.csv's own checks remain
    const nlohmann::json before = read_json_file(path, "summary of the run to resume");
    if (!before.is_object() || !before.contains("settings")) {
        throw Error(path + ": says nothing of the run's settings (an older version's?): rerun without --resume");
    }
    for (const char* key : kFrameSettings) {
        const nlohmann::json was = before["settings"].value(key, nlohmann::json());
        if (was != settings[key]) {
            throw Error(path + ": the run there had " + key + " = " + was.dump() + ", this one " + settings[key].dump() +
                        ": --resume continues a run with the same frame settings (or rerun without --resume)");
        }
    }
}

// The outputs of an earlier run in `out` go first, so that whatever is there when a run stops is
// this run's; tracking.csv stays when the run resumes from it.
void clear_outputs(const std::string& out, bool keep_tracking) {
    for (const char* name : {"gaze_hits.csv", "events.csv", "fixations.csv", "aoi_metrics.csv", "trajectory.tum", "trajectory_imu.tum", "overlay.mp4",
                             "profile.json", "report.html", "attention", "objects"}) {
        fs::remove_all(out + "/" + name);
    }
    if (!keep_tracking) fs::remove(out + "/tracking.csv");
}

// summary.json written whole or not at all (a temporary file renamed over it).
void write_summary_file(const std::string& out, const nlohmann::json& summary) { write_json_file(out + "/summary.json", summary); }

// The summary of a run that an error stopped: what it says, the stage and frame it stopped in,
// what the tables hold (whole rows only), and how to go on. Best effort: the disk may be what failed.
void write_failure_summary(const ProcessOptions& o, const nlohmann::json& settings, const std::string& message, const RunProgress& at,
                           const ProcessSummary& summary, double last_frame_time, const std::vector<std::string>& notes) {
    const std::uint64_t frames_done = rows_on_disk(o.out + "/tracking.csv");
    const std::uint64_t rows = rows_on_disk(o.out + "/gaze_hits.csv");
    nlohmann::json out;
    out["state"] = "failed";
    out["interrupted"] = true;
    out["error"] = message;
    out["stopped_in"] = at.stage;
    if (at.stage == "frames") {
        out["stopped_at_frame"] = at.frames_done;
        out["stopped_at_s"] = last_frame_time;
    }
    out["frames"] = frames_done;  // whole rows of tracking.csv: what --resume keeps
    out["tracked_frames"] = summary.tracked_frames;
    out["gaze_samples"] = summary.gaze_samples;  // read so far
    out["gaze_rows"] = rows;                     // whole rows of gaze_hits.csv
    out["accounted"] = at.gaze_done && rows == summary.gaze_samples;
    out["resume"] = "a4d process with the same options and --resume: " +
                    (frames_done > 0 ? "frames 0-" + std::to_string(frames_done - 1) + " of tracking.csv are kept, the rest tracked"
                                     : std::string("no frame was done: all are tracked")) +
                    ", the gaze mapped again whole";
    out["warnings"] = notes;
    out["settings"] = settings;
    try {
        write_summary_file(o.out, out);
    } catch (const Error& e) {
        std::fprintf(stderr, "a4d: %s\n", e.what());
    }
    if (!o.quiet) {
        std::fprintf(stderr, "a4d: stopped in %s after %llu frames; %s/summary.json says where; --resume continues from there\n",
                     at.stage.c_str(), static_cast<unsigned long long>(frames_done), o.out.c_str());
    }
}

}  // namespace a4d
