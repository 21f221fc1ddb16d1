#include "attention4d/pipeline/map_gaze.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <span>

#include "attention4d/core/error.hpp"
#include "attention4d/gaze/aoi_labels.hpp"
#include "attention4d/gaze/embree_gaze_caster.hpp"
#include "attention4d/gaze/foveal_attention.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/gaze/gaze_hits_writer.hpp"
#include "attention4d/pipeline/pose_lookup.hpp"

namespace a4d {

namespace {

// The gaze caster `--localizer` goes with: rays through the ID pass for C*, Embree rays for the
// feature baseline (as the paper's baseline did).
std::unique_ptr<GazeCaster> make_gaze_caster(const std::string& localizer, OffscreenRenderer& renderer, const CalibratedCamera& camera) {
    if (localizer == "features") return std::make_unique<EmbreeGazeCaster>(renderer.scene(), camera);
    return std::make_unique<GazeHitLookup>(renderer, camera);
}

}  // namespace

GazeMapping map_gaze(const Recording& recording, RunScene& scene, const FrameTrack& frames, const ProcessOptions& o, RunState& run) {
    GazeMapping out;
    ProcessSummary& summary = run.summary;
    run.at.stage = "gaze";
    const PoseLookup poses{frames.tracked, frames.imu,   o.max_pose_gap_s, o.imu_only_horizon_s, &frames.frame_times,
                           frames.gyro ? &*frames.gyro : nullptr, o.imu_bridge_max_s};
    const std::unique_ptr<GazeCaster> lookup = make_gaze_caster(o.localizer, scene.renderer(), recording.camera());
    scene.objects().apply_aois(*lookup);
    if (!o.map_aoi.empty()) {
        const auto definitions = read_aoi_file(o.map_aoi);
        const auto named = definitions.find("map");
        if (named == definitions.end() && definitions.size() != 1) throw Error(o.map_aoi + ": no entry for model \"map\"");
        lookup->set_aois(scene.map_model(), named != definitions.end() ? named->second : definitions.begin()->second);
    } else if (o.map_aoi_from_names) {
        lookup->set_aois(scene.map_model(), aois_from_node_names(scene.map()));
    }
    FovealWeighting weighting;
    weighting.sigma_deg = o.foveal_sigma_deg;
    FovealSplatter splatter(scene.renderer(), weighting);
    std::vector<const ObjectScene::Object*> wearers;  // the other wearers of a joint recording
    for (const ObjectScene::Object& object : scene.objects().objects())
        if (object.spec.wearer) wearers.push_back(&object);
    GazeHitsWriter rows(
        o.out + "/gaze_hits.csv", [&](std::uint32_t id) { return scene.object_name(id); }, category_name, !wearers.empty());
    // The whole stream is read first (a sample is some 50 bytes: an hour at 200 Hz is 36 MB), so
    // that the progress total is the recording's own count, not a rate times a duration.
    // Bad input in the gaze stream: malformed lines become rows of their own (status malformed),
    // samples earlier than the one before them keep their row but stay out of the fixation
    // filter; each is named (file and line) in the warnings, the first few also on stderr.
    std::vector<GazeSample> samples;
    std::vector<bool> in_order;  // per sample read: not earlier than the one before (for the fixation filter)
    const MalformedLineCallback on_malformed = [&](const std::string& message) { run.warn(o, message, ++out.malformed_lines); };
    out.stopped_in_frames = o.stop_requested();
    const double last_frame_time = run.last_frame_time;
    const std::string& gaze_file = recording.files().gaze;
    GazeReadStatistics read;
    {
        TraceScope span(&run.trace, "read gaze");
        const GazeCallback collect = [&](const GazeSample& s) {
            GazeSample shifted = s;
            shifted.time += o.clock_offset_s;
            if (out.stopped_in_frames && shifted.time > last_frame_time) return;
            const bool ordered = s.malformed || shifted.time >= out.latest_gaze_time;
            if (!ordered) {
                run.warn(o,
                         gaze_file + ":" + std::to_string(s.source_line) + ": gaze time " + std::to_string(s.time) +
                             " s is earlier than the sample before it (kept, but left out of the fixation filter)",
                         ++out.out_of_order);
            }
            if (!s.malformed) out.latest_gaze_time = std::max(out.latest_gaze_time, shifted.time);
            in_order.push_back(ordered);
            samples.push_back(shifted);
        };
        read = recording.read_gaze(collect, on_malformed);
    }
    if (read.truncated_last_line) run.warn(o, gaze_file + ": the file ends inside a line (a recording cut short): that line is left out", 1);
    // A record a sample for the outputs: reserved, so that growing them leaves nothing behind.
    out.fixation_inputs.reserve(samples.size());
    out.targets.reserve(samples.size());
    out.points.reserve(samples.size());
    out.durations.reserve(samples.size());
    out.overlay.reserve(samples.size());
    const auto gaze_start = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - gaze_start).count(); };
    std::uint64_t after_video_without_pose = 0;
    constexpr std::size_t kBatch = 2048;
    for (std::size_t first = 0; first < samples.size(); first += kBatch) {
        if (!out.stopped_in_frames && o.stop_requested()) break;  // stopped while mapping: nothing more
        const std::span<const GazeSample> batch(samples.data() + first, std::min(kBatch, samples.size() - first));
        TraceScope span(&run.trace, "gaze batch");
        std::vector<DrawList> scenes(batch.size());
        std::vector<GazeQuery> queries(batch.size());
        std::vector<SamplePoseSource> sources(batch.size());
        for (std::size_t i = 0; i < batch.size(); ++i) {
            const double t = batch[i].time;
            const auto pose = poses.at(t, sources[i]);
            queries[i].pixel = batch[i].pixel;
            queries[i].valid_gaze = batch[i].valid && !batch[i].malformed;
            queries[i].has_pose = pose.has_value();
            if (pose) queries[i].world_from_camera = *pose;
            scenes[i] = scene.objects().draws_at(t);
            queries[i].draws = &scenes[i];
            if (t > last_frame_time && !batch[i].malformed) {
                ++out.after_video;
                after_video_without_pose += !pose.has_value();
            }
        }
        std::vector<GazeHit> hits = lookup->lookup(queries, scenes.front());
        for (std::size_t i = 0; i < batch.size(); ++i)
            if (batch[i].malformed) hits[i].status = GazeStatus::malformed;
        std::vector<double> durations(batch.size());
        for (std::size_t i = 0; i < batch.size(); ++i) {
            // Each sample's dwell: to the next sample; the last one's: the interval before it.
            if (first + i + 1 < samples.size()) durations[i] = samples[first + i + 1].time - batch[i].time;
            else if (first + i > 0) durations[i] = batch[i].time - samples[first + i - 1].time;
        }
        splatter.accumulate(queries, hits, durations, scenes.front(), out.attention);
        for (std::size_t i = 0; i < batch.size(); ++i) {
            std::string object_pose;
            if (hits[i].status == GazeStatus::hit && hits[i].object_id != 0) {
                const ObjectScene::Object* object = scene.objects().find(hits[i].object_id);
                const auto located = object ? scene.objects().located_at(*object, batch[i].time) : std::nullopt;
                if (located) object_pose = to_string(located->origin);
            }
            std::string absent;
            for (const ObjectScene::Object* wearer : wearers)
                if (!scene.objects().pose_at(*wearer, batch[i].time)) absent += (absent.empty() ? "" : ";") + wearer->spec.name;
            rows.write(batch[i].time, queries[i], hits[i], to_string(sources[i]), object_pose, absent);
            ++out.rows_by_status[to_string(hits[i].status)];
            OverlaySample shown;
            shown.time = batch[i].time;
            shown.x = static_cast<float>(batch[i].pixel.x());
            shown.y = static_cast<float>(batch[i].pixel.y());
            shown.status = static_cast<std::uint8_t>(hits[i].status);
            if (hits[i].status == GazeStatus::hit) shown.label = scene.object_name(hits[i].object_id) + (hits[i].aoi.empty() ? "" : " / " + hits[i].aoi);
            out.overlay.push_back(std::move(shown));
            const bool usable = (hits[i].status == GazeStatus::hit || hits[i].status == GazeStatus::miss) && in_order[first + i];
            out.fixation_inputs.push_back({batch[i].time, usable, hits[i].ray});  // world frame: head motion compensated
            out.targets.push_back({hits[i].status == GazeStatus::hit, hits[i].object_id, hits[i].aoi});
            out.points.push_back(hits[i].world_point);
            out.durations.push_back(durations[i]);
        }
        summary.gaze_samples += batch.size();
        summary.rows = rows.rows();
        report_progress(o, "gaze", summary.gaze_samples, samples.size(), elapsed(), summary.gaze_samples == samples.size());
    }
    if (samples.empty()) report_progress(o, "gaze", 0, 0, elapsed(), true);
    if (after_video_without_pose > 0) {
        char message[320];
        std::snprintf(message, sizeof message,
                      "gaze runs on to %.3f s, after the scene video's last frame at %.3f s: %llu of the %llu samples after it have no pose",
                      out.latest_gaze_time, last_frame_time, static_cast<unsigned long long>(after_video_without_pose),
                      static_cast<unsigned long long>(out.after_video));
        run.warn(o, message, 1);
    }
    out.after_video_without_pose = after_video_without_pose;
    rows.flush();
    run.at.gaze_done = true;
    summary.interrupted = o.stop_requested();
    return out;
}

}  // namespace a4d
