#include "process_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/engine/chrome_trace.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/fault_injection.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/scene_merge.hpp"
#include "attention4d/engine/table_text.hpp"
#include "attention4d/gaze/aoi_metrics.hpp"
#include "attention4d/gaze/embree_gaze_caster.hpp"
#include "attention4d/gaze/attention_export.hpp"
#include "attention4d/gaze/event_tables.hpp"
#include "attention4d/gaze/fixation_filter.hpp"
#include "attention4d/gaze/foveal_attention.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/gaze/gaze_hits_writer.hpp"
#include "attention4d/localization/blank_frame.hpp"
#include "attention4d/localization/error_state_filter.hpp"
#include "attention4d/localization/feature_localizer.hpp"
#include "attention4d/localization/live_frame.hpp"
#include "attention4d/localization/nid_tracker.hpp"
#include "attention4d/objects/object_scene.hpp"
#include "attention4d/recordings/event_readers.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/imu_readers.hpp"
#include "attention4d/recordings/recording_folder.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "overlay_video.hpp"
#include "run_record.hpp"
#include "scene_loading.hpp"
#include "tracking_log.hpp"

namespace fs = std::filesystem;

namespace a4d::app {

namespace {

// The tracker's camera: the calibrated one undistorted and scaled to `width` pixels across.
PinholeIntrinsics tracking_intrinsics(const CalibratedCamera& camera, std::uint32_t width) {
    const PinholeIntrinsics& k = camera.intrinsics;
    const double s = std::min(1.0, double(width) / k.width);
    const auto w = static_cast<std::uint32_t>(std::lround(k.width * s)), h = static_cast<std::uint32_t>(std::lround(k.height * s));
    // Pixel centres at integers: c' = (c + 0.5) · s − 0.5.
    return {k.fx * s, k.fy * s, (k.cx + 0.5) * s - 0.5, (k.cy + 0.5) * s - 0.5, 0, w, h};
}

// The camera pose at a gaze sample's time, and what gave it: "tracked" (interpolated between
// the two tracked frames around it, when they are close enough), "imu_only" (the IMU filter's
// pose, within a horizon after the last tracked frame: a loss, or the recording's end), or
// none. Between good frames interpolation is preferred to the filter's forward estimate: on the
// end-to-end test's head path it is 3 mm against the filter's 9 mm.
struct PoseLookup {
    const Trajectory& tracked;
    const Trajectory& imu;
    double max_gap, imu_only_horizon;

    static std::optional<Eigen::Isometry3d> between(const Trajectory& poses, double t, double max_gap) {
        Eigen::Isometry3d pose;
        if (!interpolate_pose(poses, t, pose, max_gap)) return std::nullopt;
        return pose;
    }

    std::optional<Eigen::Isometry3d> at(double t, std::string& source) const {
        source = "none";
        if (const auto pose = between(tracked, t, max_gap)) {
            source = "tracked";
            return pose;
        }
        const auto last = std::upper_bound(tracked.begin(), tracked.end(), t, [](double x, const StampedPose& p) { return x < p.time; });
        if (last == tracked.begin() || t - std::prev(last)->time > imu_only_horizon) return std::nullopt;
        const auto pose = between(imu, t, 0.1);
        if (pose) source = "imu_only";
        return pose;
    }
};

// Tracks the first frame from poses scattered around a hint (deterministic: the hint itself, then
// seeded random offsets within the radius and angle), each with a fresh tracker, and returns the
// pose of the best match (tracked, lowest final NID). Throws when none is tracked.
Pose relocalize(Context& context, OffscreenRenderer& renderer, const DrawList& map, const PinholeIntrinsics& intrinsics,
                const GreyImage& frame, double time, const Pose& hint, const ProcessOptions& o) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto in_ball = [&] {
        Eigen::Vector3d v;
        do v = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        while (v.squaredNorm() > 1.0);
        return v;
    };
    std::optional<TrackingResult> best;
    for (int c = 0; c < std::max(1, o.hint_candidates); ++c) {
        Pose guess = hint;
        if (c > 0) {
            const Eigen::Vector3d axis_angle = in_ball() * (o.hint_angle_deg * 3.14159265358979323846 / 180.0);
            Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
            if (axis_angle.norm() > 0) turn.linear() = Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
            guess = hint * turn;
            guess.translation() += in_ball() * o.hint_radius_m;
        }
        // Each start alone (its own key frame at its guess), without the tracker's own recovery
        // search: the scatter is the search.
        NidTrackerConfig config;
        config.recover = false;
        NidTracker tracker(context, renderer, map, intrinsics, config);
        const TrackingResult result = tracker.track(frame, time, guess);
        if (result.status == TrackingStatus::tracked && (!best || result.quality.final_nid < best->quality.final_nid)) best = result;
    }
    if (!best) throw Error("relocalization: no pose within the hint's bounds matches the first frame (widen --hint-radius/--hint-angle?)");
    if (!o.quiet) {
        std::printf("relocalized the first frame %.3f m and %.2f deg from the hint (final NID %.3f)\n",
                    (best->world_from_camera.translation() - hint.translation()).norm(),
                    Eigen::AngleAxisd(hint.linear().transpose() * best->world_from_camera.linear()).angle() * 180.0 / 3.14159265358979323846,
                    best->quality.final_nid);
    }
    return best->world_from_camera;
}

// The localizer and the gaze caster `--localizer` names: the paper's C* (NID tracking, gaze
// through the ID pass) or the baseline it compares against (ORB features and PnP, gaze rays
// cast with Embree).
std::unique_ptr<FrameLocalizer> make_localizer(const std::string& name, Context& context, OffscreenRenderer& renderer, const DrawList& map,
                                               const PinholeIntrinsics& intrinsics) {
    if (name == "nid") return std::make_unique<NidTracker>(context, renderer, map, intrinsics);
    if (name == "features") return std::make_unique<FeatureLocalizer>(context, renderer, map, intrinsics);
    throw Error("--localizer must be nid or features, got '" + name + "'");
}
std::unique_ptr<GazeCaster> make_gaze_caster(const std::string& localizer, OffscreenRenderer& renderer, const CalibratedCamera& camera) {
    if (localizer == "features") return std::make_unique<EmbreeGazeCaster>(renderer.scene(), camera);
    return std::make_unique<GazeHitLookup>(renderer, camera);
}

// Appends the filter's camera poses at the IMU samples it has taken since the last call (its
// forward estimates, as it had them then).
void sample_filter(const ErrorStateFilter& filter, const std::vector<ImuSample>& imu, std::size_t taken, std::size_t& sampled,
                   Trajectory& out) {
    if (!filter.initialized()) return;
    for (; sampled < taken; ++sampled) {
        const PoseEstimate e = filter.pose_at(imu[sampled].time);
        if (e.valid()) out.push_back({imu[sampled].time, e.world_from_camera});
    }
}

// Progress: on a terminal one line redrawn in place with a bar, the rate and the ETA; elsewhere
// (a log, CI) plain lines; nothing with --quiet.
void progress(const ProcessOptions& o, const char* stage, std::uint64_t done, std::uint64_t total, double elapsed_s, bool last = false) {
    if (o.quiet) return;
    static const bool terminal = isatty(fileno(stdout)) != 0;
    const double rate = elapsed_s > 0 ? done / elapsed_s : 0;
    const double eta = rate > 0 && total > done ? (total - done) / rate : 0;
    if (terminal) {
        const int width = 30;
        const int filled = total > 0 ? static_cast<int>(width * std::min(1.0, double(done) / double(total))) : 0;
        std::printf("\r%-6s [%s%s] %llu/%llu  %.1f/s  ETA %.0f s   ", stage, std::string(static_cast<std::size_t>(filled), '#').c_str(),
                    std::string(static_cast<std::size_t>(width - filled), '.').c_str(), static_cast<unsigned long long>(done),
                    static_cast<unsigned long long>(total), rate, eta);
        if (last) std::printf("\n");
    } else {
        std::printf("%s: %llu/%llu (%.1f/s, ETA %.0f s)\n", stage, static_cast<unsigned long long>(done),
                    static_cast<unsigned long long>(total), rate, eta);
    }
    std::fflush(stdout);
}

// What a run has done so far, shared by the stages and by the summary of a run that fails.
struct RunState {
    std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
    nlohmann::json settings;
    ChromeTrace trace;
    ProcessSummary summary;
    RunProgress at;
    std::vector<std::string> notes;
    double last_frame_time = 0;
};

ProcessSummary process(const ProcessOptions& o, RunState& run) {
    const auto wall_start = run.wall_start;
    auto seconds_since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    auto stopped = [&] { return o.stop && o.stop->load(); };
    ChromeTrace& trace = run.trace;
    ProcessSummary& summary = run.summary;
    RunProgress& progress_at = run.at;
    std::vector<std::string>& notes = run.notes;
    double& last_frame_time = run.last_frame_time;
    const nlohmann::json& settings = run.settings;
    const RecordingFolder recording = open_recording(o.recording);
    if (recording.video_file.empty()) throw Error(o.recording + ": no scene video: nothing to track the head with");

    std::shared_ptr<const SceneData> map;
    {
        TraceScope span(&trace, "load map");
        map = load_map(o.map);
    }
    std::optional<TraceScope> stage_span(std::in_place, &trace, "device and pipelines");
    auto context = Context::create();
    OffscreenRenderer renderer(*context);
    renderer.set_trace(&trace);
    const ModelHandle map_model = renderer.add_model(map);
    ObjectScene scene(renderer, map_model);
    std::map<std::uint32_t, std::string> names{{0, "map"}};
    if (!o.objects.empty()) {
        for (const ObjectSpec& spec : read_objects_file(o.objects)) names[scene.add(spec)] = spec.name;
    }
    const auto object_name = [&](std::uint32_t id) {
        const auto found = names.find(id);
        return found == names.end() ? std::to_string(id) : found->second;
    };

    // Frames → tracked camera poses.
    const std::uint32_t tracking_width =
        o.tracking_width > 0 ? o.tracking_width : o.localizer == "features" ? std::min(960u, recording.camera.intrinsics.width) : 320u;
    const PinholeIntrinsics tracking = tracking_intrinsics(recording.camera, tracking_width);
    LiveFrameUndistorter undistorter(recording.camera, tracking);
    DrawInstance map_instance;
    map_instance.model = map_model;
    const std::unique_ptr<FrameLocalizer> tracker = make_localizer(o.localizer, *context, renderer, {map_instance}, tracking);
    cv::VideoCapture video(recording.video_file, cv::CAP_FFMPEG);
    if (!video.isOpened()) throw Error(recording.video_file + ": cannot open the scene video (FFmpeg)");
    const std::vector<double> pupil_times = read_frame_times(recording);  // empty for Tobii: the video's timestamps
    const auto frame_total = static_cast<std::uint64_t>(std::max(0.0, video.get(cv::CAP_PROP_FRAME_COUNT)));
    Trajectory tracked;
    // The IMU (Tobii: imudata.gz, in the glasses frame, which recording.g3 places the camera in).
    std::vector<ImuSample> imu;
    notes.insert(notes.end(), recording.warnings.begin(), recording.warnings.end());
    if (o.use_imu && !recording.imu_file.empty()) {
        TraceScope span(&trace, "read imu");
        if (recording.format == RecordingFormat::tobii_g3) {
            imu = read_all_imu(recording.imu_file, read_tobii_imu);
        } else if (recording.camera.intrinsics.width == 1600) {
            // Neon: its IMU is rotated about x relative to the scene camera (formats.md).
            read_pupil_imu(recording.imu_file, recording.start_time_ns, [&](const ImuSample& s) { imu.push_back(s); });
        } else {
            notes.push_back("Pupil Invisible's camera-IMU rotation is not known here: frames are tracked without the IMU");
        }
    }
    FilterConfig filter_config;
    filter_config.imu_from_camera = recording.format == RecordingFormat::pupil_cloud ? pupil_neon_imu_from_camera()
                                                                                      : recording.camera_from_glasses.inverse();
    filter_config.gravity_world = o.gravity_world;
    ErrorStateFilter filter(filter_config);
    std::size_t next_imu = 0;
    Trajectory imu_trajectory;  // the filter's camera poses at IMU rate
    std::size_t imu_sampled = 0;  // IMU samples whose pose is in imu_trajectory (or was not to be had)
    // tracking.csv: fresh, or (--resume) the frames a run before finished, replayed below.
    std::vector<TrackingRow> done_frames;
    std::optional<TrackingLog> tracking_log;
    if (o.resume && fs::exists(o.out + "/tracking.csv")) {
        tracking_log.emplace(TrackingLog::resume(o.out + "/tracking.csv", done_frames));
        if (!o.quiet) std::printf("resuming: %zu frames done before are replayed, not tracked again\n", done_frames.size());
    } else {
        tracking_log.emplace(o.out + "/tracking.csv");
    }
    // The first pose: the given one, or the first frame in which anchor tags (fixed objects with
    // tags) are seen; frames before that are lost.
    if (!o.initial_pose && !scene.has_anchors()) {
        throw Error("neither --initial-pose nor anchor tags (a fixed object with \"tags\" in --objects): the first pose is unknown");
    }
    Pose before = o.initial_pose.value_or(Pose::Identity()), previous = before;
    bool located = o.initial_pose.has_value();
    // Constant velocity needs two tracked frames in a row: a frame not tracked in between (lost,
    // blank, undecodable) starts the count again, or the first frame after a gap would take the
    // whole gap's motion for one frame's and throw the next guess that far.
    bool have_previous = false, have_two = false;
    const auto forget_velocity = [&] { have_previous = have_two = false; };
    bool tag_tracked = false;
    for (const auto& object : scene.objects()) tag_tracked |= object.spec.pose.source == ObjectPoseSource::apriltag;
    stage_span.reset();
    progress_at.stage = "frames";
    cv::Mat frame;
    std::uint64_t undecodable = 0, blank_frames = 0;
    std::optional<Pose> logged_key_frame;  // the key frame pose tracking.csv last has
    const auto frames_start = std::chrono::steady_clock::now();
    while (!stopped()) {
        // grab() false: the stream's end; a frame grabbed but not decoded is one bad frame, its
        // row says so and the run goes on (its gaze gets a pose from the frames around it).
        bool decoded = false;
        {
            TraceScope decode(&trace, "decode");
            if (!video.grab()) break;
            decoded = video.retrieve(frame) && !frame.empty() && !fault_injection::fail_now(fault_injection::Site::video_frame);
        }
        TraceScope span(&trace, "frame");
        const std::uint64_t index = summary.frames++;
        double time = video.get(cv::CAP_PROP_POS_MSEC) * 1e-3;
        if (!pupil_times.empty()) {
            if (index >= pupil_times.size()) throw Error(recording.frame_times_file + ": fewer rows than the video has frames");
            time = pupil_times[index];
        }
        last_frame_time = time;
        TrackingRow row;
        row.frame = index;
        row.time = time;
        // The IMU up to this frame.
        while (next_imu < imu.size() && imu[next_imu].time <= time) filter.add_imu(imu[next_imu++]);
        // A tracked frame: its pose, the filter's update, the velocity for the next guess.
        const auto accept = [&](const Pose& world_from_camera, const TrackingQuality& quality) {
            ++summary.tracked_frames;
            tracked.push_back({time, world_from_camera});
            if (!imu.empty()) filter.add_visual(VisualMeasurement::from_tracking(time, world_from_camera, quality));
            before = have_previous ? previous : world_from_camera;
            previous = world_from_camera;
            have_two = have_previous;
            have_previous = true;
        };
        // The distorted frame in 8-bit grey, for the tag detector: made once, when first needed.
        cv::Mat grey_frame;
        const auto grey8 = [&]() -> const cv::Mat& {
            if (grey_frame.empty()) cv::cvtColor(frame, grey_frame, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
            return grey_frame;
        };
        const auto finish_frame = [&] {
            sample_filter(filter, imu, next_imu, imu_sampled, imu_trajectory);
            progress_at.frames_done = index + 1;
            if (index % 25 == 0) progress(o, "frames", index + 1, frame_total, seconds_since(frames_start));
        };
        if (index < done_frames.size()) {
            // Done by the run before: the same frame (its time says so), replayed — its pose into
            // the trajectory and the filter, its tags into the objects' tracks — not tracked again.
            const TrackingRow& done = done_frames[index];
            if (std::abs(done.time - time) > 1e-6) {
                throw Error(o.out + "/tracking.csv: frame " + std::to_string(index) + " is at " + std::to_string(done.time) +
                            " s there but at " + std::to_string(time) + " s in " + recording.video_file +
                            ": not this recording's run (rerun without --resume)");
            }
            if (done.status != "not_located") located = true;
            if (done.status == "tracked") {
                if (tag_tracked && decoded) scene.observe_frame(time, grey8(), *done.world_from_camera, recording.camera);
                TrackingQuality quality;
                quality.final_nid = done.final_nid.value_or(0.0);
                quality.overlap = done.overlap.value_or(1.0);
                accept(*done.world_from_camera, quality);
            } else {
                forget_velocity();
            }
            finish_frame();
            continue;
        }
        if (index == done_frames.size() && index > 0) {
            // The first frame not done before: the localizer as the run before left it.
            LocalizerState state;
            for (const TrackingRow& done : done_frames)
                if (done.key_frame_pose) state.key_frame_pose = done.key_frame_pose;
            state.key_frame_due = done_frames.back().key_frame_due;
            tracker->restore(state);
            logged_key_frame = state.key_frame_pose;
        }
        // The row, with the localizer's state after the frame (its key frame's pose when new).
        const auto log_row = [&] {
            const LocalizerState state = tracker->state();
            row.key_frame_due = state.key_frame_due;
            const auto same = [](const std::optional<Pose>& a, const std::optional<Pose>& b) {
                return a.has_value() == b.has_value() && (!a || a->matrix() == b->matrix());
            };
            if (!same(state.key_frame_pose, logged_key_frame)) row.key_frame_pose = logged_key_frame = state.key_frame_pose;
            tracking_log->append(row);
        };
        if (!decoded) {
            row.status = "undecodable";
            log_row();
            if (++undecodable <= 20) notes.push_back(recording.video_file + ": frame " + std::to_string(index) + " (" + std::to_string(time) +
                                                     " s) could not be decoded: left out, its gaze posed from the frames around it");
            if (undecodable <= 3 && !o.quiet) std::fprintf(stderr, "a4d: warning: %s\n", notes.back().c_str());
            forget_velocity();
            finish_frame();
            continue;
        }
        std::optional<TraceScope> undistort_span(std::in_place, &trace, "undistort");
        const GreyImage grey = undistorter.undistort(frame.data, static_cast<std::uint32_t>(frame.cols), static_cast<std::uint32_t>(frame.rows),
                                                     frame.channels(), frame.step[0]);
        undistort_span.reset();
        // The guess: the filter's prediction when there is an IMU, else constant velocity from
        // the last two tracked frames, else the given pose.
        if (located && index == 0 && o.initial_pose && o.hint_radius_m > 0) {
            TraceScope search(&trace, "relocalization search");
            previous = before = relocalize(*context, renderer, {map_instance}, tracking, grey, time, *o.initial_pose, o);
        }
        if (!located) {
            const auto anchor = scene.locate_camera(grey8(), recording.camera);
            if (!anchor) {
                row.status = "not_located";
                log_row();
                finish_frame();
                continue;
            }
            before = previous = *anchor;
            located = true;
        }
        if (is_blank_frame(grey)) {
            // Nothing to see (the lens covered): not tracked, the localizer left as it was (its
            // key frame where the view was last seen); the IMU carries the pose.
            row.status = "blank";
            log_row();
            ++blank_frames;
            forget_velocity();
            finish_frame();
            continue;
        }
        const Pose visual_guess = have_two ? Pose(previous * (before.inverse() * previous)) : previous;
        Pose guess = visual_guess;
        bool filter_guess = false;
        if (filter.initialized()) {
            const PoseEstimate predicted = filter.predict_camera_pose(time);
            if (predicted.valid()) guess = predicted.world_from_camera, filter_guess = true;
        }
        std::optional<TraceScope> track_span(std::in_place, &trace, "track");
        TrackingResult result = tracker->track(grey, time, guess);
        if (result.status != TrackingStatus::tracked && filter_guess) {
            // The filter may have drifted (an IMU stretch it could not check): once more from
            // the frames' own motion, and the better of the two.
            TrackingResult retry = tracker->track(grey, time, visual_guess);
            retry.evaluations += result.evaluations;
            if (retry.status == TrackingStatus::tracked || retry.quality.final_nid < result.quality.final_nid) result = retry;
        }
        track_span.reset();
        const bool good = result.status == TrackingStatus::tracked;
        row.status = good ? "tracked" : "lost";
        row.recovered = result.recovered;
        row.new_key_frame = result.new_key_frame;
        row.final_nid = result.quality.final_nid;
        row.overlap = result.quality.overlap;
        row.iterations = result.quality.iterations;
        row.evaluations = result.evaluations;
        if (good) row.world_from_camera = result.world_from_camera;
        log_row();
        if (good) {
            // Tag-tracked objects: their tags in this frame, carried to the world by its pose.
            if (tag_tracked) {
                TraceScope tags(&trace, "apriltags");
                scene.observe_frame(time, grey8(), result.world_from_camera, recording.camera);
            }
            accept(result.world_from_camera, result.quality);
        } else {
            forget_velocity();
        }
        finish_frame();
    }
    if (blank_frames > 0) {
        notes.push_back(std::to_string(blank_frames) + " frames were blank (black, white or flat: a covered lens?): not tracked");
    }
    summary.blank_frames = blank_frames;
    if (undecodable > 0) notes.push_back(std::to_string(undecodable) + " frames of " + recording.video_file + " could not be decoded");
    if (summary.frames == 0 && !stopped()) throw Error(recording.video_file + ": no frame could be decoded (damaged or not a video FFmpeg reads)");
    progress(o, "frames", summary.frames, std::max<std::uint64_t>(frame_total, summary.frames), seconds_since(frames_start), true);
    // The IMU after the last frame: the filter propagates on (IMU-only poses, within the horizon).
    while (next_imu < imu.size()) filter.add_imu(imu[next_imu++]);
    sample_filter(filter, imu, next_imu, imu_sampled, imu_trajectory);
    scene.smooth_tracks();
    write_tum(tracked, o.out + "/trajectory.tum");
    if (!imu.empty()) write_tum(imu_trajectory, o.out + "/trajectory_imu.tum");

    // Gaze samples → hits, attention, rows.
    progress_at.stage = "gaze";
    const PoseLookup poses{tracked, imu_trajectory, o.max_pose_gap_s, o.imu_only_horizon_s};
    const std::unique_ptr<GazeCaster> lookup = make_gaze_caster(o.localizer, renderer, recording.camera);
    scene.apply_aois(*lookup);
    if (!o.map_aoi.empty()) {
        const auto definitions = read_aoi_file(o.map_aoi);
        const auto named = definitions.find("map");
        if (named == definitions.end() && definitions.size() != 1) throw Error(o.map_aoi + ": no entry for model \"map\"");
        lookup->set_aois(map_model, named != definitions.end() ? named->second : definitions.begin()->second);
    }
    FovealWeighting weighting;
    weighting.sigma_deg = o.foveal_sigma_deg;
    FovealSplatter splatter(renderer, weighting);
    AttentionAccumulator attention;
    GazeHitsWriter rows(o.out + "/gaze_hits.csv", object_name, [](std::uint32_t c) {
        switch (c) {
        case 1: return std::string("map");
        case 2: return std::string("object");
        case 3: return std::string("human");
        default: return std::to_string(c);
        }
    });
    std::vector<FixationInput> fixation_inputs;
    std::vector<Target> sample_targets;
    std::vector<Eigen::Vector3d> sample_points;
    std::vector<double> sample_durations;
    std::map<std::string, std::uint64_t> statuses;
    std::vector<OverlaySample> overlay_samples;
    std::vector<GazeSample> batch;
    std::vector<bool> in_order;  // per sample read: not earlier than the one before (for the fixation filter)
    const auto gaze_start = std::chrono::steady_clock::now();
    // For the ETA only: Tobii's recording.g3 or the duration at the tracker's usual rate.
    const std::uint64_t gaze_total = static_cast<std::uint64_t>(recording.duration_s.value_or(0.0) *
                                                                (recording.format == RecordingFormat::pupil_cloud ? 200.0 : 100.0));
    auto flush = [&] {
        if (batch.empty()) return;
        TraceScope span(&trace, "gaze batch");
        std::vector<DrawList> scenes(batch.size());
        std::vector<GazeQuery> queries(batch.size());
        std::vector<std::string> sources(batch.size());
        for (std::size_t i = 0; i < batch.size(); ++i) {
            const double t = batch[i].time;
            const auto pose = poses.at(t, sources[i]);
            queries[i].pixel = batch[i].pixel;
            queries[i].valid_gaze = batch[i].valid && !batch[i].malformed;
            queries[i].has_pose = pose.has_value();
            if (pose) queries[i].world_from_camera = *pose;
            scenes[i] = scene.draws_at(t);
            queries[i].draws = &scenes[i];
        }
        std::vector<GazeHit> hits = lookup->lookup(queries, scenes.front());
        for (std::size_t i = 0; i < batch.size(); ++i)
            if (batch[i].malformed) hits[i].status = GazeStatus::malformed;
        std::vector<double> durations(batch.size());
        for (std::size_t i = 0; i < batch.size(); ++i) durations[i] = i + 1 < batch.size() ? batch[i + 1].time - batch[i].time : 0.0;
        // The last sample's duration: the typical interval (the next batch starts after it).
        if (batch.size() > 1) durations.back() = durations[batch.size() - 2];
        splatter.accumulate(queries, hits, durations, scenes.front(), attention);
        for (std::size_t i = 0; i < batch.size(); ++i) {
            rows.write(batch[i].time, queries[i], hits[i], sources[i]);
            ++statuses[to_string(hits[i].status)];
            OverlaySample shown;
            shown.time = batch[i].time;
            shown.x = static_cast<float>(batch[i].pixel.x());
            shown.y = static_cast<float>(batch[i].pixel.y());
            shown.status = static_cast<std::uint8_t>(hits[i].status);
            if (hits[i].status == GazeStatus::hit) shown.label = object_name(hits[i].object_id) + (hits[i].aoi.empty() ? "" : " / " + hits[i].aoi);
            overlay_samples.push_back(std::move(shown));
            const bool usable = (hits[i].status == GazeStatus::hit || hits[i].status == GazeStatus::miss) && in_order[fixation_inputs.size()];
            fixation_inputs.push_back({batch[i].time, usable, hits[i].ray});  // world frame: head motion compensated
            sample_targets.push_back({hits[i].status == GazeStatus::hit, hits[i].object_id, hits[i].aoi});
            sample_points.push_back(hits[i].world_point);
            sample_durations.push_back(durations[i]);
        }
        summary.rows = rows.rows();
        batch.clear();
    };
    // Bad input in the gaze stream: malformed lines become rows of their own (status malformed),
    // samples earlier than the one before them keep their row but stay out of the fixation
    // filter; each is named (file and line) in the warnings, the first few also on stderr.
    std::uint64_t malformed_lines = 0, out_of_order = 0, after_video = 0;
    const auto warn = [&](const std::string& message, std::uint64_t count) {
        if (count <= 20) notes.push_back(message);
        if (count <= 3 && !o.quiet) std::fprintf(stderr, "a4d: warning: %s\n", message.c_str());
    };
    const MalformedLineCallback on_malformed = [&](const std::string& message) { warn(message, ++malformed_lines); };
    double latest_gaze_time = -std::numeric_limits<double>::infinity();
    // Stopped while tracking (Ctrl-C): gaze up to the last frame is still mapped, the rest is
    // left unread; stopped while mapping gaze: nothing more is read.
    const bool stopped_in_frames = stopped();
    const GazeCallback collect = [&](const GazeSample& s) {
        GazeSample shifted = s;
        shifted.time += o.clock_offset_s;
        if (stopped_in_frames ? shifted.time > last_frame_time : stopped()) return;
        const bool ordered = s.malformed || shifted.time >= latest_gaze_time;
        if (!ordered) {
            warn(recording.gaze_file + ":" + std::to_string(s.source_line) + ": gaze time " + std::to_string(s.time) +
                     " s is earlier than the sample before it (kept, but left out of the fixation filter)",
                 ++out_of_order);
        }
        if (!s.malformed) latest_gaze_time = std::max(latest_gaze_time, shifted.time);
        if (shifted.time > last_frame_time + o.max_pose_gap_s && !s.malformed) ++after_video;
        in_order.push_back(ordered);
        batch.push_back(shifted);
        ++summary.gaze_samples;
        if (batch.size() == 2048) {
            flush();
            progress(o, "gaze", summary.gaze_samples, gaze_total, seconds_since(gaze_start));
        }
    };
    const GazeReadStatistics read =
        recording.format == RecordingFormat::tobii_g3
            ? read_tobii_gaze(recording.gaze_file, recording.camera.intrinsics.width, recording.camera.intrinsics.height, collect, on_malformed)
            : read_pupil_gaze(recording.gaze_file, recording.start_time_ns, collect, on_malformed);
    if (read.truncated_last_line) warn(recording.gaze_file + ": the file ends inside a line (a recording cut short): that line is left out", 1);
    if (after_video > 0 && !stopped()) {
        char message[256];
        std::snprintf(message, sizeof message, "the scene video ends at %.3f s but gaze runs on to %.3f s: %llu samples after it have no pose",
                      last_frame_time, latest_gaze_time, static_cast<unsigned long long>(after_video));
        warn(message, 1);
    }
    flush();
    progress(o, "gaze", summary.gaze_samples, std::max<std::uint64_t>(gaze_total, summary.gaze_samples), seconds_since(gaze_start), true);
    rows.flush();
    progress_at.gaze_done = true;
    summary.interrupted = stopped();

    // The recording's events (sync-port signals, annotations) on the video's clock, as they are.
    progress_at.stage = "events";
    std::uint64_t events = 0;
    if (!recording.events_file.empty()) {
        RowFile events_csv(o.out + "/events.csv", "time_s,type,name,value,detail\n");
        std::uint64_t bad_event_lines = 0;
        const MalformedLineCallback on_bad_event = [&](const std::string& message) {
            if (++bad_event_lines <= 20) notes.push_back(message + " (event left out)");
        };
        const EventCallback write_event = [&](const RecordingEvent& event) {
            events_csv.append(shortest_decimal(event.time + o.clock_offset_s) + ',' + csv_field(event.type) + ',' + csv_field(event.name) + ',' +
                              (event.value ? shortest_decimal(*event.value) : std::string()) + ',' + csv_field(event.detail) + '\n');
            ++events;
        };
        const EventReadStatistics read_events = recording.format == RecordingFormat::tobii_g3
                                                    ? read_tobii_events(recording.events_file, write_event, on_bad_event)
                                                    : read_pupil_events(recording.events_file, recording.start_time_ns, write_event, on_bad_event);
        events_csv.flush();
        if (read_events.malformed_lines > 0) {
            notes.push_back(std::to_string(read_events.malformed_lines) + " malformed lines of " + recording.events_file + " left out");
        }
    }

    // Fixations (world frame) and the tables.
    progress_at.stage = "fixations and metrics";
    stage_span.emplace(&trace, "fixations and metrics");
    IvtSettings ivt;
    ivt.threshold_deg_s = o.ivt_threshold_deg_s;
    const IvtResult fixations = detect_fixations(fixation_inputs, ivt);
    const std::vector<Target> targets = fixation_targets(fixations, sample_targets);
    std::vector<Eigen::Vector3d> mean_points;
    for (const Fixation& f : fixations.fixations) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        int n = 0;
        for (std::size_t k = f.first; k <= f.last; ++k)
            if (sample_targets[k].hit) sum += sample_points[k], ++n;
        mean_points.push_back(n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Constant(std::nan("")));
    }
    write_fixations_csv(o.out + "/fixations.csv", fixations, targets, mean_points, object_name);
    const double duration = recording.duration_s.value_or(fixation_inputs.empty() ? 1.0 : fixation_inputs.back().time);
    write_aoi_metrics_csv(o.out + "/aoi_metrics.csv",
                          aoi_metrics(fixations, targets, sample_targets, sample_durations, 0.0, std::max(duration, 1e-3)), object_name);

    // Attention: float pages, heatmaps and baked models, the map's and each object's.
    progress_at.stage = "attention outputs";
    stage_span.emplace(&trace, "attention outputs");
    HeatmapStyle style;
    style.blur_texels = 2;
    const std::string folder = o.out + "/attention";
    write_attention_images(attention, 0, *map, folder, "map", style);
    // attention.glb: the map and every object baked, each object where it was at the last
    // tracked frame (else the first), people in their rest pose.
    const SceneData baked_map = bake_attention(*map, attention, 0, style);
    write_glb(baked_map, folder + "/map_attention.glb");
    std::vector<SceneData> baked_objects;
    baked_objects.reserve(scene.objects().size());  // never reallocated: `placed` points into it
    std::vector<PlacedScene> placed{{&baked_map, Eigen::Isometry3d::Identity(), "map"}};
    const DrawList last_scene = scene.draws_at(tracked.empty() ? 0.0 : tracked.back().time);
    const DrawList first_scene = scene.draws_at(tracked.empty() ? 0.0 : tracked.front().time);
    for (const auto& object : scene.objects()) {
        write_attention_images(attention, object.object_id, *object.data, folder, object.spec.name, style);
        baked_objects.push_back(bake_attention(*object.data, attention, object.object_id, style));
        write_glb(baked_objects.back(), folder + "/" + object.spec.name + "_attention.glb");
        const auto where = [&](const DrawList& draws) -> const DrawInstance* {
            for (const DrawInstance& d : draws)
                if (d.object_id == object.object_id) return &d;
            return nullptr;
        };
        const DrawInstance* placement = where(last_scene);
        if (!placement) placement = where(first_scene);
        if (!placement) {
            notes.push_back("attention.glb: " + object.spec.name + " was never placed (no pose at the first or last frame): left out");
            continue;
        }
        placed.push_back({&baked_objects.back(), placement->world_from_model, object.spec.name});
    }
    write_glb(merge_scenes(placed), folder + "/attention.glb");

    stage_span.reset();
    if (o.overlay && summary.interrupted) notes.push_back("interrupted: overlay.mp4 was not written");
    if (o.overlay && !summary.interrupted) {
        TraceScope span(&trace, "overlay video");
        progress_at.stage = "overlay video";
        write_overlay_video(recording.video_file, pupil_times, o.out + "/overlay.mp4", recording.camera, tracking, tracked, scene, renderer,
                            overlay_samples);
    }

    // The books: every sample that went in came out with a status.
    std::uint64_t accounted = 0;
    for (const auto& [status, count] : statuses) accounted += count;
    const double wall = seconds_since(wall_start);
    progress_at.stage = "summary";
    nlohmann::json out;
    out["state"] = summary.interrupted ? "interrupted" : "finished";
    out["recording"] = o.recording;
    out["format"] = to_string(recording.format);
    out["localizer"] = o.localizer;
    out["tracking_width"] = tracking.width;
    out["frames"] = summary.frames;
    out["tracked_frames"] = summary.tracked_frames;
    out["blank_frames"] = summary.blank_frames;
    out["tracking_success_rate"] = summary.frames ? double(summary.tracked_frames) / double(summary.frames) : 0.0;
    out["gaze_samples"] = summary.gaze_samples;
    out["gaze_rows"] = summary.rows;
    out["gaze_rows_by_status"] = statuses;
    out["accounted"] = accounted == summary.gaze_samples && summary.rows == summary.gaze_samples;
    out["fixations"] = fixations.fixations.size();
    out["attention_attributed_s"] = attention.attributed();
    out["attention_unattributed_s"] = attention.unattributed();
    out["wall_time_s"] = wall;
    out["recording_duration_s"] = duration;
    // Interrupted: the factor of the part processed.
    const double processed_s = summary.interrupted ? (stopped_in_frames ? last_frame_time : latest_gaze_time) : duration;
    out["real_time_factor"] = wall > 0 ? processed_s / wall : 0.0;
    out["interrupted"] = summary.interrupted;
    if (summary.interrupted) out["stopped_at_s"] = processed_s;
    out["imu_samples"] = imu.size();
    out["imu_poses"] = imu_trajectory.size();
    out["filter_accepted"] = filter.statistics().accepted;
    out["filter_rejected"] = filter.statistics().rejected_by_gating;
    out["events"] = events;
    out["malformed_gaze_lines"] = malformed_lines;
    out["out_of_order_gaze_samples"] = out_of_order;
    out["gaze_samples_after_video"] = after_video;
    out["warnings"] = notes;
    out["settings"] = settings;
    trace.write(o.out + "/profile.json");
    write_summary_file(o.out, out);
    if (!o.quiet) {
        std::printf("%llu frames (%llu tracked), %llu gaze samples → %s/gaze_hits.csv; %zu fixations; %.1f s wall, real-time factor %.2f\n",
                    static_cast<unsigned long long>(summary.frames), static_cast<unsigned long long>(summary.tracked_frames),
                    static_cast<unsigned long long>(summary.gaze_samples), o.out.c_str(), fixations.fixations.size(), wall,
                    out["real_time_factor"].get<double>());
    }
    if (accounted != summary.gaze_samples || summary.rows != summary.gaze_samples) {
        throw AccountingError("accounting: " + std::to_string(summary.gaze_samples) + " gaze samples in, " + std::to_string(summary.rows) +
                    " rows out (summary.json has the counts)");
    }
    return summary;
}

}  // namespace

ProcessSummary run_process(const ProcessOptions& o) {
    if (o.initial_pose && !o.initial_pose->matrix().allFinite()) throw Error("--initial-pose is not a finite pose");
    RunState run;
    fs::create_directories(o.out);
    run.settings = run_settings(o);
    if (o.resume) check_resumable(o.out, run.settings);
    clear_outputs(o.out, o.resume);
    // Written first, so that a run killed outright (SIGKILL, power) leaves a summary saying so.
    write_summary_file(o.out, {{"state", "running"}, {"settings", run.settings}});
    try {
        return process(o, run);
    } catch (const AccountingError&) {
        throw;  // the outputs and summary.json are written: the books are what is wrong
    } catch (const std::exception& e) {
        write_failure_summary(o, run.settings, e.what(), run.at, run.summary, run.last_frame_time, run.notes);
        throw;
    }
}

}  // namespace a4d::app
