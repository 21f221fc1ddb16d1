#include "attention4d/pipeline/track_frames.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/fault_injection.hpp"
#include "attention4d/localization/blank_frame.hpp"
#include "attention4d/localization/feature_localizer.hpp"
#include "attention4d/localization/live_frame.hpp"
#include "attention4d/localization/map_search.hpp"
#include "attention4d/localization/nid_tracker.hpp"
#include "attention4d/pipeline/relocalization.hpp"
#include "attention4d/pipeline/tracking_log.hpp"
#include "attention4d/pipeline/video_frame_times.hpp"

namespace fs = std::filesystem;

namespace a4d {

PinholeIntrinsics tracking_intrinsics(const CalibratedCamera& camera, std::uint32_t width) {
    const PinholeIntrinsics& k = camera.intrinsics;
    const double s = std::min(1.0, double(width) / k.width);
    const auto w = static_cast<std::uint32_t>(std::lround(k.width * s)), h = static_cast<std::uint32_t>(std::lround(k.height * s));
    // Pixel centres at integers: c' = (c + 0.5) · s − 0.5.
    return {k.fx * s, k.fy * s, (k.cx + 0.5) * s - 0.5, (k.cy + 0.5) * s - 0.5, 0, w, h};
}

namespace {

// The localizer `--localizer` names: the paper's C* (NID tracking) or the baseline it compares
// against (ORB features and PnP).
std::unique_ptr<FrameLocalizer> make_localizer(const std::string& name, Context& context, OffscreenRenderer& renderer, const DrawList& map,
                                               const PinholeIntrinsics& intrinsics, std::optional<NidKernel> nid_kernel) {
    if (name == "nid") {
        NidTrackerConfig config;
        config.kernel = nid_kernel;
        return std::make_unique<NidTracker>(context, renderer, map, intrinsics, config);
    }
    if (name == "features") return std::make_unique<FeatureLocalizer>(context, renderer, map, intrinsics);
    throw Error("--localizer must be nid or features, got '" + name + "'");
}

// The tracking stage's state from frame to frame.
class FrameTracker {
public:
    FrameTracker(const Recording& recording, RunScene& scene, const ProcessOptions& options, RunState& run);
    FrameTrack run();

private:
    // One decoded (or undecodable) frame at `time`.
    void frame(std::uint64_t index, double time, bool decoded);
    // Done by the run before (--resume): replayed, not tracked again.
    void replay(const TrackingRow& done, std::uint64_t index, double time, bool decoded);
    // A tracked frame: its pose, the filter's update, the velocity for the next guess.
    void accept(double time, const Pose& world_from_camera, const TrackingQuality& quality);
    // The row, with the localizer's state after the frame (its key frame's pose when new).
    void log_row(TrackingRow& row);
    void finish_frame(std::uint64_t index);
    // Constant velocity needs two tracked frames in a row: a frame not tracked in between (lost,
    // blank, undecodable) starts the count again, or the first frame after a gap would take the
    // whole gap's motion for one frame's and throw the next guess that far.
    void forget_velocity() { have_previous_ = have_two_ = false; }
    // The distorted frame in 8-bit grey, for the tag detector: made once a frame, when first needed.
    const cv::Mat& grey8();
    // The filter's camera poses at the IMU samples it has taken since the last call.
    void sample_filter();
    // A map-wide search for this frame's pose (map_search.hpp), recorded in out_.map_searches;
    // none again before a second of video has passed (after failures 2, 4, … 32 s).
    MapSearchResult search_map_for(const GreyImage& grey, std::uint64_t index, double time, const char* reason);
    // The map's up in camera coordinates from the accelerometer while the head is still around
    // `time`, or none (no IMU, or moving).
    std::optional<Eigen::Vector3d> camera_up_at(double time) const;

    const Recording& recording_;
    RunScene& scene_;
    const ProcessOptions& o_;
    RunState& run_;
    FrameTrack out_;
    DrawList map_;
    std::unique_ptr<FrameLocalizer> tracker_;
    std::unique_ptr<LiveFrameUndistorter> undistorter_;
    std::vector<ImuSample> imu_;
    std::unique_ptr<ErrorStateFilter> filter_;
    std::size_t next_imu_ = 0, imu_sampled_ = 0;
    std::vector<TrackingRow> done_frames_;
    std::vector<double> listed_times_;  // video_frame_times.hpp: the recording's or the container's (empty: the decoder's clock)
    std::uint64_t unlisted_frames_ = 0;  // frames decoded beyond the container's list
    std::optional<TrackingLog> tracking_log_;
    std::optional<Pose> logged_key_frame_;  // the key frame pose tracking.csv last has
    Pose before_ = Pose::Identity(), previous_ = Pose::Identity();
    bool located_ = false, have_previous_ = false, have_two_ = false, tag_tracked_ = false;
    bool first_pose_by_search_ = false;  // neither a given pose nor anchor tags: the map-wide search finds it
    double next_search_time_ = -1e300;   // no map-wide search before this video time
    double search_wait_ = 1.0;           // seconds of video after a failed search: doubles to 32, 1 again after a success
    std::optional<double> lost_since_;    // the time of the first frame of the current lost stretch
    std::optional<NidKernel> nid_kernel_;
    std::uint64_t undecodable_ = 0, blank_frames_ = 0, frame_total_ = 0;
    cv::VideoCapture video_;
    cv::Mat frame_, grey_frame_;
    std::chrono::steady_clock::time_point frames_start_;
};

FrameTracker::FrameTracker(const Recording& recording, RunScene& scene, const ProcessOptions& o, RunState& run)
    : recording_(recording), scene_(scene), o_(o), run_(run), map_(scene.map_only()) {
    const CalibratedCamera& camera = recording.camera();
    const std::uint32_t tracking_width =
        o.tracking_width > 0 ? o.tracking_width : o.localizer == "features" ? std::min(960u, camera.intrinsics.width) : 320u;
    out_.tracking = tracking_intrinsics(camera, tracking_width);
    undistorter_ = std::make_unique<LiveFrameUndistorter>(camera, out_.tracking);
    const NidKernel nid_kernel = nid_kernel_named(o.nid_kernel).value_or(default_nid_kernel(scene.context()));
    tracker_ = make_localizer(o.localizer, scene.context(), scene.renderer(), map_, out_.tracking, nid_kernel);
    nid_kernel_ = nid_kernel;
    if (o.localizer == "nid") out_.nid_kernel = nid_kernel_name(nid_kernel);
    if (!video_.open(recording.files().video, cv::CAP_FFMPEG)) throw Error(recording.files().video + ": cannot open the scene video (FFmpeg)");
    listed_times_ = listed_frame_times(recording, &run.notes);
    frame_total_ = !listed_times_.empty() ? listed_times_.size() : static_cast<std::uint64_t>(std::max(0.0, video_.get(cv::CAP_PROP_FRAME_COUNT)));
    // The IMU, in its own frame, placed relative to the camera by the device's extrinsics.
    run.notes.insert(run.notes.end(), recording.warnings().begin(), recording.warnings().end());
    const std::optional<Eigen::Isometry3d> imu_from_camera = recording.imu_from_camera();
    if (o.use_imu && !recording.files().imu.empty()) {
        TraceScope span(&run.trace, "read imu");
        if (imu_from_camera) {
            recording.read_imu([&](const ImuSample& s) { imu_.push_back(s); });
        } else {
            run.notes.push_back(recording.device() + "'s camera-IMU rotation is not known here: frames are tracked without the IMU");
        }
    }
    // A pose a frame and one an IMU sample for the whole recording: reserved, so that growing
    // them does not leave the freed halves behind (an hour at 200 Hz is 100 MB of IMU poses).
    // (A damaged header's frame count is not trusted beyond 46 hours at 25 fps.)
    const auto frames_expected = static_cast<std::size_t>(std::min<std::uint64_t>(frame_total_, std::uint64_t(1) << 22));
    out_.frame_times.reserve(frames_expected);
    out_.tracked.reserve(frames_expected);
    out_.imu.reserve(imu_.size());
    FilterConfig filter_config;
    filter_config.imu_from_camera = imu_from_camera.value_or(Eigen::Isometry3d::Identity());
    filter_config.gravity_world = o.gravity_world;
    filter_ = std::make_unique<ErrorStateFilter>(filter_config);
    // tracking.csv: fresh, or (--resume) the frames a run before finished, replayed below.
    if (o.resume && fs::exists(o.out + "/tracking.csv")) {
        tracking_log_.emplace(TrackingLog::resume(o.out + "/tracking.csv", done_frames_));
        if (!o.quiet) std::printf("resuming: %zu frames done before are replayed, not tracked again\n", done_frames_.size());
    } else {
        tracking_log_.emplace(o.out + "/tracking.csv");
    }
    // The first pose: the given one, or the first frame in which anchor tags (fixed objects with
    // tags) are seen, or else the first frame the map-wide search finds; frames before that are
    // not located.
    if (!o.initial_pose && !scene.objects().has_anchors()) {
        if (!o.map_search) {
            throw Error("neither --initial-pose nor anchor tags (a fixed object with \"tags\" in --objects), and the map-wide search is off "
                        "(--no-map-search): the first pose is unknown");
        }
        first_pose_by_search_ = true;
    }
    before_ = previous_ = o.initial_pose.value_or(Pose::Identity());
    located_ = o.initial_pose.has_value();
    if (o.initial_pose) out_.first_pose = {{"source", o.hint_radius_m > 0 ? "hint search" : "given"}, {"frame", 0}};
    for (const auto& object : scene.objects().objects()) tag_tracked_ |= object.spec.pose.source == ObjectPoseSource::apriltag;
}

const cv::Mat& FrameTracker::grey8() {
    if (grey_frame_.empty()) cv::cvtColor(frame_, grey_frame_, frame_.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return grey_frame_;
}

void FrameTracker::sample_filter() {
    if (!filter_->initialized()) return;
    for (; imu_sampled_ < next_imu_; ++imu_sampled_) {
        const PoseEstimate e = filter_->pose_at(imu_[imu_sampled_].time);
        if (e.valid()) out_.imu.push_back({imu_[imu_sampled_].time, e.world_from_camera});
    }
}

std::optional<Eigen::Vector3d> FrameTracker::camera_up_at(double time) const {
    // Still: the accelerometer within 0.5 m/s² of its mean over ±0.25 s, the mean within 0.5 m/s²
    // of standard gravity (--gravity gives only the map's down; its length may be anything).
    // Specific force reads up at rest.
    constexpr double kWindow = 0.25, kSteady = 0.5, kGravity = 9.80665;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::vector<const ImuSample*> near;
    for (const ImuSample& s : imu_) {
        if (std::abs(s.time - time) > kWindow) continue;
        near.push_back(&s);
        sum += s.accel;
    }
    if (near.size() < 5) return std::nullopt;
    const Eigen::Vector3d mean = sum / double(near.size());
    if (std::abs(mean.norm() - kGravity) > kSteady) return std::nullopt;
    for (const ImuSample* s : near)
        if ((s->accel - mean).norm() > kSteady) return std::nullopt;
    // X_imu = T · X_cam: a direction in the IMU frame is Tᵀ's rotation of it in the camera's.
    return filter_->config().imu_from_camera.linear().transpose() * mean.normalized();
}

MapSearchResult FrameTracker::search_map_for(const GreyImage& grey, std::uint64_t index, double time, const char* reason) {
    TraceScope span(&run_.trace, "map search");
    MapSearchOptions options;
    options.grid.up = -o_.gravity_world.normalized();
    options.grid.camera_up = camera_up_at(time);
    options.kernel = nid_kernel_;
    const MapSearchResult found = search_map(scene_.context(), scene_.renderer(), map_, out_.tracking, grey, time, options);
    nlohmann::json entry = {{"frame", index},
                            {"time", time},
                            {"reason", reason},
                            {"found", found.found},
                            {"final_nid", found.nid},
                            {"positions", found.positions},
                            {"candidates", found.candidates},
                            {"tracked_at_full_size", found.refined},
                            {"up_from_imu", options.grid.camera_up.has_value()},
                            {"seconds", found.seconds}};
    if (found.runner_up_nid) {
        entry["runner_up_nid"] = *found.runner_up_nid;
        entry["runner_up_distance_m"] = found.runner_up_distance_m;
        entry["runner_up_angle_deg"] = found.runner_up_angle_deg;
    }
    if (!found.why.empty()) entry["why"] = found.why;
    out_.map_searches.push_back(entry);
    // A map that does not match the footage (the wrong map, a camera outside it) fails every
    // search: the waits double so that it costs a few searches, not one a second.
    next_search_time_ = time + (found.found ? 1.0 : search_wait_);
    search_wait_ = found.found ? 1.0 : std::min(32.0, 2 * search_wait_);
    if (!o_.quiet) {
        std::printf("map-wide search (%s) at frame %llu: %s in %.1f s\n", reason, static_cast<unsigned long long>(index),
                    found.found ? "found" : found.why.c_str(), found.seconds);
    }
    return found;
}

void FrameTracker::accept(double time, const Pose& world_from_camera, const TrackingQuality& quality) {
    ++run_.summary.tracked_frames;
    out_.tracked.push_back({time, world_from_camera});
    if (!imu_.empty()) filter_->add_visual(VisualMeasurement::from_tracking(time, world_from_camera, quality));
    before_ = have_previous_ ? previous_ : world_from_camera;
    previous_ = world_from_camera;
    have_two_ = have_previous_;
    have_previous_ = true;
}

void FrameTracker::log_row(TrackingRow& row) {
    const LocalizerState state = tracker_->state();
    row.key_frame_due = state.key_frame_due;
    const auto same = [](const std::optional<Pose>& a, const std::optional<Pose>& b) {
        return a.has_value() == b.has_value() && (!a || a->matrix() == b->matrix());
    };
    if (!same(state.key_frame_pose, logged_key_frame_)) row.key_frame_pose = logged_key_frame_ = state.key_frame_pose;
    tracking_log_->append(row);
}

void FrameTracker::finish_frame(std::uint64_t index) {
    sample_filter();
    run_.at.frames_done = index + 1;
    if (index % 25 == 0) {
        report_progress(o_, "frames", index + 1, frame_total_,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - frames_start_).count());
    }
}

void FrameTracker::replay(const TrackingRow& done, std::uint64_t index, double time, bool decoded) {
    // The same frame (its time says so): its pose into the trajectory and the filter, its tags
    // into the objects' tracks.
    if (std::abs(done.time - time) > 1e-6) {
        throw Error(o_.out + "/tracking.csv: frame " + std::to_string(index) + " is at " + std::to_string(done.time) + " s there but at " +
                    std::to_string(time) + " s in " + recording_.files().video + ": not this recording's run (rerun without --resume)");
    }
    if (done.status != FrameStatus::not_located) located_ = true;
    if (done.status == FrameStatus::tracked) {
        if (tag_tracked_ && decoded) scene_.objects().observe_frame(time, grey8(), *done.world_from_camera, recording_.camera());
        TrackingQuality quality;
        quality.final_nid = done.final_nid.value_or(0.0);
        quality.overlap = done.overlap.value_or(1.0);
        accept(time, *done.world_from_camera, quality);
    } else {
        forget_velocity();
    }
}

void FrameTracker::frame(std::uint64_t index, double time, bool decoded) {
    ChromeTrace& trace = run_.trace;
    grey_frame_.release();
    // The IMU up to this frame, including a sample at the frame's own time: a microsecond's
    // tolerance, because the same instant computed two ways (the container's timescale, the
    // decoder's milliseconds) differs by a few 1e-16 s, and whether that sample is taken before
    // the frame moves the filter's guess (the feature baseline's worst frame went from 15 to 44 mm).
    constexpr double kSameInstant = 1e-6;
    while (next_imu_ < imu_.size() && imu_[next_imu_].time <= time + kSameInstant) filter_->add_imu(imu_[next_imu_++]);
    if (index < done_frames_.size()) {
        replay(done_frames_[index], index, time, decoded);
        return;
    }
    if (index == done_frames_.size() && index > 0) {
        // The first frame not done before: the localizer as the run before left it.
        LocalizerState state;
        for (const TrackingRow& done : done_frames_)
            if (done.key_frame_pose) state.key_frame_pose = done.key_frame_pose;
        state.key_frame_due = done_frames_.back().key_frame_due;
        tracker_->restore(state);
        logged_key_frame_ = state.key_frame_pose;
    }
    TrackingRow row;
    row.frame = index;
    row.time = time;
    if (!decoded) {
        row.status = FrameStatus::undecodable;
        log_row(row);
        run_.warn(o_,
                  recording_.files().video + ": frame " + std::to_string(index) + " (" + std::to_string(time) +
                      " s) could not be decoded: left out, its gaze posed from the frames around it",
                  ++undecodable_);
        forget_velocity();
        return;
    }
    std::optional<TraceScope> undistort_span(std::in_place, &trace, "undistort");
    const GreyImage grey = undistorter_->undistort(frame_.data, static_cast<std::uint32_t>(frame_.cols), static_cast<std::uint32_t>(frame_.rows),
                                                   frame_.channels(), frame_.step[0]);
    undistort_span.reset();
    if (located_ && index == 0 && o_.initial_pose && o_.hint_radius_m > 0) {
        TraceScope search(&trace, "relocalization search");
        const Relocalization found = relocalize(scene_.context(), scene_.renderer(), map_, out_.tracking, grey, time, *o_.initial_pose, o_);
        previous_ = before_ = found.world_from_camera;
        if (!found.doubt.empty()) run_.warn(o_, found.doubt, 1);
    }
    if (!located_ && first_pose_by_search_) {
        // Searched until a frame is found (a blank or bland start waits), 1, 2, 4 … 32 s of video apart.
        std::optional<MapSearchResult> found;
        if (time >= next_search_time_ && !is_blank_frame(grey)) found = search_map_for(grey, index, time, "first pose");
        if (!found || !found->found) {
            if (found && out_.map_searches.size() == 1) {
                run_.warn(o_, "frame " + std::to_string(index) + ": the map-wide search found no clear pose (" + found->why +
                                  "): later frames are searched until one is found (--initial-pose gives one)", 1);
            }
            row.status = FrameStatus::not_located;
            log_row(row);
            return;
        }
        before_ = previous_ = found->world_from_camera;
        located_ = true;
        out_.first_pose = out_.map_searches.back();
        out_.first_pose["source"] = "map search";
    }
    if (!located_) {
        const auto anchor = scene_.objects().locate_camera(grey8(), recording_.camera());
        if (!anchor) {
            row.status = FrameStatus::not_located;
            log_row(row);
            return;
        }
        before_ = previous_ = *anchor;
        located_ = true;
        out_.first_pose = {{"source", "anchor tags"}, {"frame", index}, {"time", time}};
    }
    if (is_blank_frame(grey)) {
        // Nothing to see (the lens covered): not tracked, the localizer left as it was (its key
        // frame where the view was last seen); the IMU carries the pose.
        row.status = FrameStatus::blank;
        log_row(row);
        ++blank_frames_;
        forget_velocity();
        return;
    }
    // The tags while the frame tracks: they need its pose only to be carried to the world. Their
    // detection is waited for when this returns (the future's destructor), tracked or not.
    std::future<ObjectScene::FrameTags> tags;
    if (tag_tracked_) {
        const cv::Mat& distorted = grey8();
        tags = std::async(std::launch::async, [this, &trace, &distorted] {
            TraceScope span(&trace, "apriltags", "tags");
            return scene_.objects().detect_tags(distorted, recording_.camera());
        });
    }
    // The guess: the filter's prediction when there is an IMU, else constant velocity from the
    // last two tracked frames, else the given pose.
    const Pose visual_guess = have_two_ ? Pose(previous_ * (before_.inverse() * previous_)) : previous_;
    Pose guess = visual_guess;
    bool filter_guess = false;
    if (filter_->initialized()) {
        const PoseEstimate predicted = filter_->predict_camera_pose(time);
        if (predicted.valid()) guess = predicted.world_from_camera, filter_guess = true;
    }
    std::optional<TraceScope> track_span(std::in_place, &trace, "track");
    TrackingResult result = tracker_->track(grey, time, guess);
    if (result.status != TrackingStatus::tracked && filter_guess) {
        // The filter may have drifted (an IMU stretch it could not check): once more from the
        // frames' own motion, and the better of the two.
        TrackingResult retry = tracker_->track(grey, time, visual_guess);
        retry.evaluations += result.evaluations;
        if (retry.status == TrackingStatus::tracked || retry.quality.final_nid < result.quality.final_nid) result = retry;
    }
    track_span.reset();
    if (result.status == TrackingStatus::tracked) {
        lost_since_.reset();
    } else {
        // Lost for longer than the local recovery reaches: the whole map is searched again.
        if (!lost_since_) lost_since_ = time;
        if (o_.map_search && o_.map_search_after_loss_s > 0 && time - *lost_since_ >= o_.map_search_after_loss_s &&
            time >= next_search_time_) {
            const MapSearchResult found = search_map_for(grey, index, time, "after loss");
            if (found.found) {
                TrackingResult again = tracker_->track(grey, time, found.world_from_camera);
                again.evaluations += result.evaluations;
                if (again.status == TrackingStatus::tracked) {
                    result = again;
                    result.recovered = true;
                    lost_since_.reset();
                }
            }
        }
    }
    const bool good = result.status == TrackingStatus::tracked;
    row.status = good ? FrameStatus::tracked : FrameStatus::lost;
    row.recovered = result.recovered;
    row.new_key_frame = result.new_key_frame;
    row.final_nid = result.quality.final_nid;
    row.overlap = result.quality.overlap;
    row.iterations = result.quality.iterations;
    row.evaluations = result.evaluations;
    if (good) row.world_from_camera = result.world_from_camera;
    log_row(row);
    if (good) {
        // Tag-tracked objects: their tags in this frame, carried to the world by its pose.
        if (tags.valid()) {
            TraceScope wait(&trace, "wait for apriltags");
            scene_.objects().add_tags(time, tags.get(), result.world_from_camera);
        }
        accept(time, result.world_from_camera, result.quality);
    } else {
        forget_velocity();
    }
}

FrameTrack FrameTracker::run() {
    ProcessSummary& summary = run_.summary;
    run_.at.stage = "frames";
    frames_start_ = std::chrono::steady_clock::now();
    while (!o_.stop_requested()) {
        // grab() false: the stream's end; a frame grabbed but not decoded is one bad frame, its
        // row says so and the run goes on (its gaze gets a pose from the frames around it).
        bool decoded = false;
        {
            TraceScope decode(&run_.trace, "decode");
            if (!video_.grab()) break;
            decoded = video_.retrieve(frame_) && !frame_.empty() && !fault_injection::fail_now(fault_injection::Site::video_frame);
        }
        TraceScope span(&run_.trace, "frame");
        const std::uint64_t index = summary.frames++;
        double time = video_.get(cv::CAP_PROP_POS_MSEC) * 1e-3;
        if (index < listed_times_.size()) {
            time = listed_times_[index];
        } else if (!listed_times_.empty()) {
            if (!recording_.files().frame_times.empty()) throw Error(recording_.files().frame_times + ": fewer rows than the video has frames");
            ++unlisted_frames_;  // the decoder's clock for a frame the container's tables do not list
        }
        out_.frame_times.push_back(time);
        run_.last_frame_time = time;
        frame(index, time, decoded);
        finish_frame(index);
    }
    if (blank_frames_ > 0) {
        run_.notes.push_back(std::to_string(blank_frames_) + " frames were blank (black, white or flat: a covered lens?): not tracked");
    }
    summary.blank_frames = blank_frames_;
    if (first_pose_by_search_ && !located_ && !o_.stop_requested()) {
        run_.notes.push_back("the map-wide search found no frame's pose in " + std::to_string(out_.map_searches.size()) +
                             " searches: no frame is located (give --initial-pose, or anchor tags in --objects)");
    }
    if (undecodable_ > 0) run_.notes.push_back(std::to_string(undecodable_) + " frames of " + recording_.files().video + " could not be decoded");
    if (unlisted_frames_ > 0) {
        run_.notes.push_back(recording_.files().video + ": FFmpeg decoded " + std::to_string(unlisted_frames_) +
                             " frames more than the container's tables list (" + std::to_string(listed_times_.size()) +
                             "): their times are the decoder's");
    } else if (!listed_times_.empty() && summary.frames < listed_times_.size() && !o_.stop_requested()) {
        run_.notes.push_back(recording_.files().video + ": the container lists " + std::to_string(listed_times_.size()) + " frames but FFmpeg decoded " +
                             std::to_string(summary.frames) + ": the frames after " + std::to_string(summary.frames) +
                             " are missing from the run (a damaged end?)");
    }
    if (summary.frames == 0 && !o_.stop_requested()) {
        throw Error(recording_.files().video + ": no frame could be decoded (damaged or not a video FFmpeg reads)");
    }
    report_progress(o_, "frames", summary.frames, std::max<std::uint64_t>(frame_total_, summary.frames),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - frames_start_).count(), true);
    // The IMU after the last frame: the filter propagates on (IMU-only poses, within the horizon).
    while (next_imu_ < imu_.size()) filter_->add_imu(imu_[next_imu_++]);
    sample_filter();
    scene_.objects().smooth_tracks();
    write_tum(out_.tracked, o_.out + "/trajectory.tum");
    if (!imu_.empty()) write_tum(out_.imu, o_.out + "/trajectory_imu.tum");
    out_.imu_samples = imu_.size();
    // X_imu = T · X_cam: rates in the IMU frame turn into the camera's by Tᵀ's rotation.
    if (!imu_.empty()) out_.gyro.emplace(imu_, filter_->config().imu_from_camera.linear().transpose());
    out_.filter = filter_->statistics();
    return std::move(out_);
}

}  // namespace

FrameTrack track_frames(const Recording& recording, RunScene& scene, const ProcessOptions& options, RunState& run) {
    if (recording.files().video.empty()) throw Error(recording.folder() + ": no scene video: nothing to track the head with");
    TraceScope span(&run.trace, "set up tracking");
    FrameTracker tracker(recording, scene, options, run);
    return tracker.run();
}

}  // namespace a4d
