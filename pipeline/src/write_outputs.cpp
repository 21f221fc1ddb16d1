#include "attention4d/pipeline/write_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <optional>

#include <nlohmann/json.hpp>

#include "attention4d/core/row_file.hpp"
#include "attention4d/core/table_text.hpp"
#include "attention4d/gaze/event_tables.hpp"
#include "attention4d/pipeline/attention_files.hpp"
#include "attention4d/pipeline/object_tables.hpp"
#include "attention4d/pipeline/overlay_video.hpp"
#include "attention4d/pipeline/report.hpp"
#include "attention4d/pipeline/video_file_writer.hpp"

namespace a4d {

std::uint64_t copy_events(const Recording& recording, const ProcessOptions& o, RunState& run) {
    run.at.stage = "events";
    std::uint64_t events = 0;
    if (recording.files().events.empty()) return events;
    RowFile events_csv(o.out + "/events.csv", "time_s,type,name,value,detail\n");
    std::uint64_t bad_event_lines = 0;
    const MalformedLineCallback on_bad_event = [&](const std::string& message) {
        if (++bad_event_lines <= 20) run.notes.push_back(message + " (event left out)");
    };
    const EventCallback write_event = [&](const RecordingEvent& event) {
        events_csv.append(shortest_decimal(event.time + o.clock_offset_s) + ',' + csv_field(event.type) + ',' + csv_field(event.name) + ',' +
                          (event.value ? shortest_decimal(*event.value) : std::string()) + ',' + csv_field(event.detail) + '\n');
        ++events;
    };
    const EventReadStatistics read = recording.read_events(write_event, on_bad_event);
    events_csv.flush();
    if (read.malformed_lines > 0) {
        run.notes.push_back(std::to_string(read.malformed_lines) + " malformed lines of " + recording.files().events + " left out");
    }
    return events;
}

namespace {

// Fixations (world frame), their targets and mean points, and the AOI metrics. Returns how many
// fixations there were.
std::size_t write_fixation_tables(const RunScene& scene, const GazeMapping& gaze, const ProcessOptions& o,
                                  double duration, RunState& run) {
    IvtSettings ivt;
    ivt.threshold_deg_s = o.ivt_threshold_deg_s;
    const IvtResult fixations = detect_fixations(gaze.fixation_inputs, ivt);
    if (!fixations.no_velocity_reason.empty() && !gaze.fixation_inputs.empty()) {
        run.notes.push_back("no fixations: no gaze velocity could be computed, " + fixations.no_velocity_reason);
    }
    const std::vector<Target> targets = fixation_targets(fixations, gaze.targets);
    std::vector<Eigen::Vector3d> mean_points;
    for (const Fixation& f : fixations.fixations) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (std::size_t k = f.first; k <= f.last; ++k)
            if (gaze.targets[k].hit) sum += gaze.points[k], ++n;
        mean_points.push_back(n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Constant(std::nan("")));
    }
    const auto object_name = [&](std::uint32_t id) { return scene.object_name(id); };
    write_fixations_csv(o.out + "/fixations.csv", fixations, targets, mean_points, object_name);
    write_aoi_metrics_csv(o.out + "/aoi_metrics.csv", aoi_metrics(fixations, targets, gaze.targets, gaze.durations, 0.0, std::max(duration, 1e-3)),
                          object_name);
    return fixations.fixations.size();
}

// Attention: float pages, heatmaps and baked models, the map's and each object's; attention.glb
// holds the map and every object baked, each object where it was at the last tracked frame (else
// the first), people in their rest pose.
void write_attention(RunScene& scene, const FrameTrack& frames, AttentionAccumulator& attention, const ProcessOptions& o, RunState& run) {
    const ObjectScene& objects = scene.objects();
    std::vector<AttentionModel> models{{"map", &scene.map(), &attention, 0, Eigen::Isometry3d::Identity()}};
    const DrawList last_scene = objects.draws_at(frames.tracked.empty() ? 0.0 : frames.tracked.back().time);
    const DrawList first_scene = objects.draws_at(frames.tracked.empty() ? 0.0 : frames.tracked.front().time);
    for (const auto& object : objects.objects()) {
        const auto where = [&](const DrawList& draws) -> const DrawInstance* {
            for (const DrawInstance& d : draws)
                if (d.object_id == object.object_id) return &d;
            return nullptr;
        };
        const DrawInstance* placement = where(last_scene);
        if (!placement) placement = where(first_scene);
        if (!placement) run.notes.push_back("attention.glb: " + object.spec.name + " was never placed (no pose at the first or last frame): left out");
        models.push_back({object.spec.name, object.data.get(), &attention, object.object_id,
                          placement ? std::optional(placement->world_from_model) : std::nullopt});
    }
    write_attention_files(models, o.out + "/attention", &run.trace);
}

}  // namespace

void write_outputs(const Recording& recording, RunScene& scene, const FrameTrack& frames, GazeMapping& gaze, std::uint64_t events,
                   const ProcessOptions& o, RunState& run) {
    ProcessSummary& summary = run.summary;
    run.at.stage = "fixations and metrics";
    std::optional<TraceScope> stage_span(std::in_place, &run.trace, "fixations and metrics");
    const double duration = recording.duration_s().value_or(gaze.fixation_inputs.empty() ? 1.0 : gaze.fixation_inputs.back().time);
    const std::size_t fixations = write_fixation_tables(scene, gaze, o, duration, run);

    // The objects' trajectories and the tags seen (report.html poses the objects from them).
    if (!scene.objects().objects().empty()) {
        run.at.stage = "object tables";
        write_object_tables(scene.objects(), frames.tracked, o.out + "/objects");
    }

    // The overlay video beside the attention outputs: its decoder and encoder are one core's
    // work each and its renders are lavapipe's; the attention outputs are the CPU's alone.
    if (o.overlay && summary.interrupted) run.notes.push_back("interrupted: overlay.mp4 was not written");
    if (o.overlay && !summary.interrupted && !ffmpeg_available())
        run.notes.push_back("overlay.mp4 is MPEG-4 Part 2, which browsers (and report.html) do not play: the ffmpeg command-line tool, "
                            "which H.264 goes through, is not on PATH");
    std::future<void> overlay;
    if (o.overlay && !summary.interrupted) {
        overlay = std::async(std::launch::async, [&] {
            TraceScope span(&run.trace, "overlay video", "overlay");
            write_overlay_video(recording.files().video, frames.frame_times, o.out + "/overlay.mp4", recording.camera(), frames.tracking,
                                frames.tracked, scene.objects(), scene.renderer(), gaze.overlay);
        });
    }
    run.at.stage = overlay.valid() ? "attention outputs and overlay video" : "attention outputs";
    stage_span.emplace(&run.trace, "attention outputs");
    write_attention(scene, frames, gaze.attention, o, run);
    stage_span.reset();
    // The report's copies of the models just baked, while the overlay is still being written.
    DisplayModels display_models;
    std::string display_models_failure;
    if (o.report) {
        TraceScope span(&run.trace, "report models");
        try {
            display_models = run_display_models(o.out);
        } catch (const Error& e) {
            display_models_failure = e.what();
        }
    }
    if (overlay.valid()) overlay.get();

    // The books: every sample that went in came out with a status.
    std::uint64_t accounted = 0;
    for (const auto& [status, count] : gaze.rows_by_status) accounted += count;
    const double wall = run.seconds_since_start();
    run.at.stage = "summary";
    nlohmann::json out;
    out["state"] = summary.interrupted ? "interrupted" : "finished";
    out["recording"] = o.recording;
    out["format"] = to_string(recording.format());
    out["localizer"] = o.localizer;
    out["tracking_width"] = frames.tracking.width;
    if (!frames.nid_kernel.empty()) out["nid_kernel"] = frames.nid_kernel;
    const PinholeIntrinsics& k = recording.camera().intrinsics;
    out["camera"] = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}};
    out["map_triangles"] = scene.map().triangle_count;
    out["map_simplified_from_cache"] = scene.map_lods_from_cache();
    out["frames"] = summary.frames;
    out["tracked_frames"] = summary.tracked_frames;
    out["first_pose"] = frames.first_pose;
    out["map_searches"] = frames.map_searches;
    out["blank_frames"] = summary.blank_frames;
    out["tracking_success_rate"] = summary.frames ? double(summary.tracked_frames) / double(summary.frames) : 0.0;
    out["gaze_samples"] = summary.gaze_samples;
    out["gaze_rows"] = summary.rows;
    out["gaze_rows_by_status"] = gaze.rows_by_status;
    out["accounted"] = accounted == summary.gaze_samples && summary.rows == summary.gaze_samples;
    out["fixations"] = fixations;
    out["attention_attributed_s"] = gaze.attention.attributed();
    out["attention_unattributed_s"] = gaze.attention.unattributed();
    out["wall_time_s"] = wall;
    out["recording_duration_s"] = duration;
    // Interrupted: the factor of the part processed.
    const double processed_s = summary.interrupted ? (gaze.stopped_in_frames ? run.last_frame_time : gaze.latest_gaze_time) : duration;
    out["real_time_factor"] = wall > 0 ? processed_s / wall : 0.0;
    out["interrupted"] = summary.interrupted;
    if (summary.interrupted) out["stopped_at_s"] = processed_s;
    out["imu_samples"] = frames.imu_samples;
    out["imu_poses"] = frames.imu.size();
    out["filter_accepted"] = frames.filter.accepted;
    out["filter_rejected"] = frames.filter.rejected_by_gating;
    out["events"] = events;
    out["malformed_gaze_lines"] = gaze.malformed_lines;
    out["out_of_order_gaze_samples"] = gaze.out_of_order;
    out["gaze_samples_after_video"] = gaze.after_video;
    out["gaze_samples_after_video_without_pose"] = gaze.after_video_without_pose;
    out["warnings"] = run.notes;
    out["settings"] = run.settings;
    run.trace.write(o.out + "/profile.json");
    write_summary_file(o.out, out);
    // The report shows the files as they are now; one that cannot be written costs the run
    // nothing but itself, and says so in the summary.
    if (o.report) {
        try {
            if (!display_models_failure.empty()) throw Error(display_models_failure);
            write_run_report(o.out, out, &display_models);
        } catch (const Error& e) {
            run.notes.push_back(std::string("report.html was not written: ") + e.what());
            out["warnings"] = run.notes;
            write_summary_file(o.out, out);
        }
    }
    if (!o.quiet) {
        std::printf("%llu frames (%llu tracked), %llu gaze samples → %s/gaze_hits.csv; %zu fixations; %.1f s wall, real-time factor %.2f\n",
                    static_cast<unsigned long long>(summary.frames), static_cast<unsigned long long>(summary.tracked_frames),
                    static_cast<unsigned long long>(summary.gaze_samples), o.out.c_str(), fixations, wall, out["real_time_factor"].get<double>());
    }
    if (accounted != summary.gaze_samples || summary.rows != summary.gaze_samples) {
        throw AccountingError("accounting: " + std::to_string(summary.gaze_samples) + " gaze samples in, " + std::to_string(summary.rows) +
                              " rows out (summary.json has the counts)");
    }
}

}  // namespace a4d
