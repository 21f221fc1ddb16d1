#include "attention4d/pipeline/joint_recording.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/core/table_reader.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/objects/pose_stream.hpp"
#include "attention4d/objects/wearer_body.hpp"
#include "attention4d/pipeline/joint_clocks.hpp"
#include "attention4d/pipeline/report.hpp"
#include "attention4d/pipeline/social_metrics.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace a4d {

namespace {

// [path, bytes, modification time] of a file: what says a wearer's run is the one used before.
json file_stamp(const std::string& path) {
    std::error_code error;
    const auto size = fs::file_size(path, error);
    if (error) return json{path, nullptr, nullptr};
    return json{path, size, fs::last_write_time(path).time_since_epoch().count()};
}

json joint_description(const JointRecording& joint, const Study& study) {
    json wearers = json::array();
    for (const JointWearer& w : joint.wearers) {
        wearers.push_back({{"recording", study.recordings[w.recording].key()}, {"name", w.name}, {"model", w.model}, {"aoi", w.aoi},
                           {"head_joint", w.head_joint}, {"eyes", w.eyes ? json{w.eyes->x(), w.eyes->y(), w.eyes->z()} : json()},
                           {"offset_s", w.offset_s ? json(*w.offset_s) : json()}});
    }
    return {{"id", joint.id}, {"sync_event", joint.sync_event}, {"joint_attention_lag_s", joint.joint_attention_lag_s}, {"wearers", wearers}};
}

// The other wearer `other` in the world of `looker`: their model, and their body at each of their
// tracked frames on the looker's clock, as a joint stream (or, for a model without a skin, a pose
// stream); interpolated only between frames one apart.
json write_other_wearer(const JointWearer& other, const WearerTrajectory& track, double other_offset, double looker_offset,
                        const std::string& model_path, const Eigen::Vector3d& up, const std::string& folder) {
    const SceneData model = load_gltf(model_path);
    if (!model.skins.empty()) {
        const bool has_head = std::any_of(model.skins.begin(), model.skins.end(), [&](const Skin& skin) {
            return std::any_of(skin.joints.begin(), skin.joints.end(),
                               [&](int joint) { return model.nodes[static_cast<std::size_t>(joint)].name == other.head_joint; });
        });
        if (!has_head) {
            throw Error("wearer \"" + other.name + "\": " + model_path + " has no joint named '" + other.head_joint +
                        "' (give the wearer's \"head_joint\" in the study file)");
        }
    }
    WearerFigure figure;
    figure.head_joint = other.head_joint;
    if (other.eyes) figure.eyes = *other.eyes;
    const bool skinned = !model.skins.empty();
    const std::string file = folder + "/" + other.name + (skinned ? "_joints.jsonl" : "_poses.jsonl");
    std::ofstream out(file, std::ios::binary);
    for (const StampedPose& at : track.tracked) {
        const double t = at.time + other_offset - looker_offset;
        if (skinned) {
            out << joint_stream_line(other.name, wearer_body(t, at.pose, model, figure, up)) << '\n';
        } else {
            out << pose_stream_line(other.name, t, wearer_head_pose(at.pose, figure)) << '\n';
        }
    }
    out.close();
    if (!out) throw Error(file + ": could not write");
    json object = {{"name", other.name}, {"model", model_path}, {"category", "human"}, {"wearer", true},
                   {"pose", {{"source", skinned ? "joints" : "stream"}, {"file", fs::path(file).filename().string()},
                             {"max_gap_s", 1.5 * track.frame_period_s}}}};
    if (!other.aoi.empty()) object["aoi"] = other.aoi;
    else object["node_aois"] = true;
    return object;
}

// A wearer's gaze_hits.csv on the joint clock.
WearerGaze read_wearer_gaze(const std::string& path, const std::string& name, double offset) {
    TableReader table(path, "gaze hits table");
    const std::size_t time = table.column("time_s"), status = table.column("status"), object = table.column("object"), aoi = table.column("aoi");
    WearerGaze gaze;
    gaze.name = name;
    std::vector<std::string> f;
    while (table.next(f)) {
        if (f[status] == "malformed") continue;  // at the previous sample's time: no time of its own
        gaze.samples.push_back({table.number(f[time]) + offset, f[status] == "hit", f[object], f[aoi]});
    }
    std::stable_sort(gaze.samples.begin(), gaze.samples.end(), [](const WearerSample& a, const WearerSample& b) { return a.time < b.time; });
    return gaze;
}

}  // namespace

std::string joint_out_folder(const std::string& out, const JointRecording& joint) { return (fs::path(out) / "joint" / joint.id).string(); }

JointRunResult run_joint_recording(const Study& study, const JointRecording& joint, const std::string& out, bool force, bool quiet,
                                   const std::atomic<bool>* stop) {
    JointRunResult result{joint.id, "", ""};
    const std::string folder = joint_out_folder(out, joint);
    try {
        std::vector<std::string> runs;
        json inputs = json::array();
        for (const JointWearer& w : joint.wearers) {
            const StudyRecording& recording = study.recordings[w.recording];
            runs.push_back(recording_out_folder(out, recording));
            const std::string summary = runs.back() + "/summary.json";
            const std::string state = fs::exists(summary) ? read_json_file(summary, "summary").value("state", "") : "";
            if (state != "finished") {
                throw Error("wearer \"" + w.name + "\": " + recording.key() + " is not finished (" + (state.empty() ? "not run" : state) +
                            "): its joint recording needs every wearer's run");
            }
            inputs.push_back({file_stamp(summary), file_stamp(runs.back() + "/tracking.csv"), file_stamp(runs.back() + "/events.csv")});
        }
        const json description = joint_description(joint, study);
        const std::string summary_path = folder + "/joint_summary.json";
        if (!force && fs::exists(summary_path)) {
            const json before = read_json_file(summary_path, "joint summary");
            if (before.value("state", "") == "finished" && before["joint_recording"] == description && before["inputs"] == inputs) {
                result.state = "unchanged";
                if (!quiet) std::printf("joint %s: finished before with the same wearers' runs: not redone\n", joint.id.c_str());
                return result;
            }
        }
        fs::remove_all(folder);
        fs::create_directories(folder);
        write_json_file(summary_path, {{"state", "running"}, {"joint_recording", description}});
        std::vector<WearerTrajectory> tracks;
        for (const std::string& run : runs) tracks.push_back(read_wearer_trajectory(run + "/tracking.csv"));
        const std::vector<WearerClock> clocks = joint_clocks(joint, runs, tracks);
        std::string figure;
        for (const JointWearer& w : joint.wearers) {
            if (!w.model.empty() || !figure.empty()) continue;
            figure = folder + "/figure.glb";
            write_glb(make_walking_figure(), figure);
        }
        std::vector<WearerGaze> gaze;
        json wearers = json::array();
        for (std::size_t w = 0; w < joint.wearers.size(); ++w) {
            const JointWearer& looker = joint.wearers[w];
            const StudyRecording& recording = study.recordings[looker.recording];
            const std::string wearer_folder = folder + "/" + looker.name;
            fs::create_directories(wearer_folder + "/wearers");
            ProcessOptions process = recording_process_options(recording, wearer_folder);
            const Eigen::Vector3d up = -process.gravity_world.normalized();
            json others = json::array();
            for (std::size_t o = 0; o < joint.wearers.size(); ++o) {
                if (o == w) continue;
                const JointWearer& other = joint.wearers[o];
                others.push_back(write_other_wearer(other, tracks[o], clocks[o].offset_s, clocks[w].offset_s, other.model.empty() ? figure : other.model,
                                                    up, wearer_folder + "/wearers"));
            }
            write_json_file(wearer_folder + "/wearers/objects.json", {{"objects", others}});
            // The frames as the wearer's own run tracked them: replayed, not tracked again.
            fs::copy_file(runs[w] + "/tracking.csv", wearer_folder + "/tracking.csv", fs::copy_options::overwrite_existing);
            process.wearers = wearer_folder + "/wearers/objects.json";
            process.resume = true;
            process.quiet = true;
            process.stop = stop;
            if (!quiet) {
                std::printf("joint %s: %s's gaze with %zu other wearer%s in the world\n", joint.id.c_str(), looker.name.c_str(), others.size(),
                            others.size() == 1 ? "" : "s");
                std::fflush(stdout);
            }
            const ProcessSummary summary = run_process(process);
            if (summary.interrupted) {
                result.state = "interrupted";
                write_json_file(summary_path, {{"state", "interrupted"}, {"joint_recording", description}});
                return result;
            }
            gaze.push_back(read_wearer_gaze(wearer_folder + "/gaze_hits.csv", looker.name, clocks[w].offset_s));
            wearers.push_back({{"name", looker.name}, {"recording", recording.key()}, {"offset_s", clocks[w].offset_s}, {"clock", clocks[w].source},
                               {"sync_event_time_s", clocks[w].event_time_s ? json(*clocks[w].event_time_s) : json()},
                               {"sync_events_named", clocks[w].event_count}, {"frame_period_s", tracks[w].frame_period_s},
                               {"tracked_frames", tracks[w].tracked.size()}, {"model", looker.model.empty() ? "figure" : looker.model}});
        }
        SocialSettings settings;
        settings.lag_s = joint.joint_attention_lag_s;
        const SocialMetrics metrics = social_metrics(gaze, settings);
        write_social_metrics(metrics, joint.id, folder);
        nlohmann::json finished = {{"state", "finished"},
                                       {"joint_recording", description},
                                       {"inputs", inputs},
                                       {"wearers", wearers},
                                       {"joint_start_s", metrics.joint_start_s},
                                       {"joint_end_s", metrics.joint_end_s},
                                       {"episodes", metrics.episodes.size()},
                                       {"settings", {{"merge_gap_s", settings.merge_gap_s}, {"min_duration_s", settings.min_duration_s},
                                                     {"joint_attention_lag_s", settings.lag_s}, {"face_aoi", settings.face_aoi}}}};
        // The page of the joint recording; one that cannot be written is a warning, not a failure.
        const bool report = recording_process_options(study.recordings[joint.wearers[0].recording], folder).report;
        if (report) {
            try {
                write_joint_report(folder, finished);
            } catch (const std::exception& e) {
                finished["warnings"] = {std::string("report.html was not written: ") + e.what()};
            }
        }
        write_json_file(summary_path, finished);
        result.state = "finished";
        if (!quiet) {
            std::printf("joint %s: finished: %zu episodes → %s/social_metrics.csv\n", joint.id.c_str(), metrics.episodes.size(), folder.c_str());
        }
    } catch (const std::exception& e) {
        result.state = "failed";
        result.error = e.what();
        // Said where a workflow engine looks for the job's output, whatever stopped it.
        std::error_code ignored;
        fs::create_directories(folder, ignored);
        try {
            write_json_file(folder + "/joint_summary.json", {{"state", "failed"}, {"error", result.error}});
        } catch (const std::exception&) {
        }
        if (!quiet) std::printf("joint %s: failed: %s\n", joint.id.c_str(), result.error.c_str());
    }
    return result;
}

}  // namespace a4d
