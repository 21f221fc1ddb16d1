#include "attention4d/pipeline/synthetic_recording.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/engine/scene_merge.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/objects/joint_stream.hpp"
#include "attention4d/objects/object_config.hpp"
#include "attention4d/objects/object_scene.hpp"
#include "attention4d/objects/pose_stream.hpp"
#include "attention4d/objects/tag_board_model.hpp"
#include "attention4d/objects/wearer_body.hpp"
#include "attention4d/core/table_text.hpp"
#include "attention4d/gaze/aoi_labels.hpp"
#include "attention4d/recordings/tobii_writer.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "attention4d/pipeline/synth_camera.hpp"
#include "attention4d/pipeline/synth_gaze_script.hpp"
#include "attention4d/pipeline/synth_map_gap.hpp"
#include "attention4d/pipeline/synth_photographs.hpp"
#include "attention4d/pipeline/synth_scenarios.hpp"
#include "attention4d/pipeline/video_file_writer.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace a4d {

namespace {

using std::numbers::pi;

const Eigen::Vector3d kGravity(0, -9.81, 0);  // the demo room is y-up
constexpr double kPoseRate = 100.0;            // Hz of the objects' pose streams

// IMU in the glasses frame from the path, plus white noise and a constant bias of a consumer
// MEMS part.
struct ImuModel {
    Eigen::Vector3d accel_bias{0.04, -0.03, 0.05};   // m/s²
    Eigen::Vector3d gyro_bias{0.003, -0.002, 0.004}; // rad/s
    double accel_noise = 0.02;                       // m/s² per sample
    double gyro_noise = 0.002;                       // rad/s per sample
};

json tum_pose(const Eigen::Isometry3d& pose) {
    const Eigen::Quaterniond q(pose.linear());
    const Eigen::Vector3d p = pose.translation();
    return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

// An object's path at the pose streams' rate, over the recording and half a second beyond (so
// that interpolation never runs out at its end).
Trajectory sampled_path(const std::function<Pose(double)>& path, double duration) {
    Trajectory samples;
    for (std::uint64_t i = 0; i / kPoseRate <= duration + 0.5; ++i) samples.push_back({i / kPoseRate, path(i / kPoseRate)});
    return samples;
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    out.close();
    if (!out) throw Error(path + ": could not write");
}

// The person's body as a joint stream (what a body estimator would give a4d process): the root
// where `root` has it, every joint the model's first clip turns, at the clip's time (looped).
void write_person_joints(const SceneData& model, const Trajectory& root, const std::string& path) {
    if (model.skins.empty() || model.animations.empty()) throw Error("a4d synth: the person model needs a skin and an animation clip");
    std::vector<int> turned;
    for (const AnimationChannel& c : model.animations[0].channels)
        if (c.path == AnimationChannel::Path::rotation && c.node >= 0) turned.push_back(c.node);
    const double clip = std::max(model.animations[0].duration, 1e-3);
    std::ofstream out(path);
    for (const StampedPose& at : root) {
        const std::vector<Eigen::Matrix4d> locals = animated_locals(model, 0, std::fmod(at.time, clip));
        JointSample body;
        body.time = at.time;
        body.root = at.pose;
        for (int node : turned) {
            Eigen::Matrix3d r = locals[static_cast<std::size_t>(node)].topLeftCorner<3, 3>();
            for (int c = 0; c < 3; ++c) r.col(c).normalize();  // T·R·S: the scale leaves with the columns' lengths
            body.rotations[model.nodes[static_cast<std::size_t>(node)].name] = Eigen::Quaterniond(r);
        }
        out << joint_stream_line("person", body) << '\n';
    }
    out.close();
    if (!out) throw Error(path + ": could not write");
}

// truth/world.glb (the room, with the board on its stand where the scenario has it: what the
// video shows), map.glb (the same, or the scan of it with --map-gap), board.glb, the objects for
// a4d process and for the truth, and the objects' pose streams. Returns the board's tag size.
double write_world(const SynthScenario& scenario, const SynthOptions& o, const SynthMapGap& gap) {
    const TagFamily family("tag36h11");
    const TagBoardModel board = make_tag_board_model(family, 0.24);
    const SceneData room = o.photos.empty() ? make_demo_room() : with_photographs(make_demo_room(), o.photos);
    const SceneData world = scenario.board == SynthBoard::in_map
                                ? merge_scenes({{&room, Eigen::Isometry3d::Identity(), ""}, {board.model.get(), scenario.board_pose(0), "board"}})
                                : room;
    write_glb(world, o.out + "/truth/world.glb");
    write_glb(o.map_gap ? scanned_map(world, gap) : world, o.out + "/map.glb");
    json process_objects = json::array(), truth_objects = json::array();
    if (scenario.board == SynthBoard::carried) {
        write_glb(*board.model, o.out + "/board.glb");
        json tags = json::array();
        for (const auto& [id, pose] : board.layout.board_from_tag) tags.push_back({{"id", id}, {"object_from_tag", tum_pose(pose)}});
        process_objects.push_back({{"name", "board"}, {"model", "board.glb"}, {"category", "object"},
                                   // The synthetic camera sRGB-encodes its light as a real one does (synth_camera.hpp):
                                   // the tags' default transfer curve.
                                   {"pose", {{"source", "apriltag"}, {"family", family.name()}, {"tag_size", board.layout.tag_size}, {"tags", tags}}}});
        truth_objects.push_back({{"name", "board"}, {"model", "../board.glb"}, {"category", "object"},
                                 {"pose", {{"source", "stream"}, {"file", "board_poses.jsonl"}, {"max_gap_s", 0.05}}}});
        const Trajectory track = sampled_path(scenario.board_pose, o.duration_s);
        std::ofstream stream(o.out + "/truth/board_poses.jsonl");
        for (const StampedPose& at : track) stream << pose_stream_line("board", at.time, at.pose) << '\n';
        stream.close();
        if (!stream) throw Error(o.out + "/truth/board_poses.jsonl: could not write");
        write_tum(track, o.out + "/truth/board.tum");
    }
    if (!o.person_model.empty()) {
        // The project's own figure goes into the recording; a user's model is referred to where it is.
        const bool built_in = o.person_model == kBuiltInFigure;
        if (built_in) write_glb(make_walking_figure(), o.out + "/person.glb");
        const std::string model_path = built_in ? o.out + "/person.glb" : fs::absolute(o.person_model).string();
        const Trajectory root = sampled_path(scenario.person_root, o.duration_s);
        write_person_joints(load_gltf(model_path), root, o.out + "/person_joints.jsonl");
        process_objects.push_back({{"name", "person"}, {"model", built_in ? "person.glb" : model_path}, {"category", "human"},
                                   {"pose", {{"source", "joints"}, {"file", "person_joints.jsonl"}, {"max_gap_s", 0.05}}}});
        truth_objects.push_back({{"name", "person"}, {"model", built_in ? "../person.glb" : model_path}, {"category", "human"},
                                 {"pose", {{"source", "joints"}, {"file", "../person_joints.jsonl"}, {"max_gap_s", 0.05}}}});
        write_tum(root, o.out + "/truth/person.tum");
    }
    if (scenario.other_head) {
        // The other wearer of a joint recording: the bundled figure, its head on their scene
        // camera (as a4d study's joint pass poses them). Not in objects.json: a4d study adds them.
        const SceneData figure = make_walking_figure();
        write_glb(figure, o.out + "/wearer.glb");
        std::ofstream stream(o.out + "/truth/" + scenario.other_name + "_joints.jsonl");
        for (const StampedPose& at : sampled_path(scenario.other_head, o.duration_s))
            stream << joint_stream_line(scenario.other_name, wearer_body(at.time, at.pose, figure, WearerFigure{}, -kGravity)) << '\n';
        stream.close();
        if (!stream) throw Error(o.out + "/truth/" + scenario.other_name + "_joints.jsonl: could not write");
        truth_objects.push_back({{"name", scenario.other_name}, {"model", "../wearer.glb"}, {"category", "human"}, {"node_aois", true}, {"wearer", true},
                                 {"pose", {{"source", "joints"}, {"file", scenario.other_name + "_joints.jsonl"}, {"max_gap_s", 0.05}}}});
        write_tum(sampled_path(scenario.other_head, o.duration_s), o.out + "/truth/" + scenario.other_name + "_camera.tum");
    }
    write_text(o.out + "/objects.json", json{{"objects", process_objects}}.dump(2) + "\n");
    write_text(o.out + "/truth/objects.json", json{{"objects", truth_objects}}.dump(2) + "\n");
    return board.layout.tag_size;
}

// How far the image moves over an exposure around t, in pixels: the head's turn (at the focal
// length), its travel seen at 1 m, and the carried board's and walking person's origins as the
// camera sees them move, whichever is most.
double image_motion_px(const SynthScenario& scenario, bool with_person, const CalibratedCamera& camera, double t, double exposure_s) {
    if (exposure_s <= 0) return 0;
    const double f = std::max(camera.intrinsics.fx, camera.intrinsics.fy);
    const Pose a = scenario.head(t - exposure_s / 2), b = scenario.head(t + exposure_s / 2);
    const double turn = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
    double motion = f * (turn + (b.translation() - a.translation()).norm() / 1.0);
    const auto seen_moving = [&](const std::function<Pose(double)>& object) {
        const Eigen::Vector3d pa = a.inverse() * object(t - exposure_s / 2).translation();
        const Eigen::Vector3d pb = b.inverse() * object(t + exposure_s / 2).translation();
        if (pa.z() < 0.1 || pb.z() < 0.1) return;  // behind the camera: not in the image
        motion = std::max(motion, f * (pa.head<2>() / pa.z() - pb.head<2>() / pb.z()).norm());
    };
    if (scenario.board == SynthBoard::carried && scenario.board_pose) seen_moving(scenario.board_pose);
    if (with_person && scenario.person_root) seen_moving(scenario.person_root);
    if (scenario.other_head) seen_moving(scenario.other_head);
    return motion;
}

}  // namespace

ImuSample imu_on_path(const std::function<Eigen::Isometry3d(double)>& world_from_camera, double t,
                      const Eigen::Isometry3d& imu_from_camera, const Eigen::Vector3d& gravity_world) {
    const double h = 1e-3;
    const Eigen::Isometry3d camera_from_imu = imu_from_camera.inverse();
    const auto imu = [&](double time) { return Eigen::Isometry3d(world_from_camera(time) * camera_from_imu); };
    const Eigen::Isometry3d a = imu(t - h), b = imu(t), c = imu(t + h);
    const Eigen::Vector3d acceleration = (a.translation() - 2 * b.translation() + c.translation()) / (h * h);
    const Eigen::AngleAxisd turn(a.linear().transpose() * c.linear());
    ImuSample s;
    s.time = t;
    s.accel = b.linear().transpose() * (acceleration - gravity_world);
    s.gyro = turn.axis() * turn.angle() / (2 * h);
    return s;
}

SynthSummary write_synthetic_recording(const SynthOptions& o) {
    if (o.scenario == "two-wearers") return write_two_wearer_recordings(o);
    return write_scenario_recording(synth_scenario(o.scenario), o);
}

SynthSummary write_scenario_recording(SynthScenario scenario, const SynthOptions& o) {
    // synth.json lists the stretches the recording has: not those its duration cuts off.
    for (auto* stretches : {&scenario.dark, &scenario.fast_turns})
        std::erase_if(*stretches, [&](const std::pair<double, double>& s) { return s.first >= o.duration_s; });
    if (o.out.empty()) throw Error("a4d synth: --out is required");
    if (o.duration_s <= 0 || o.fps <= 0 || o.gaze_hz <= 0 || o.imu_hz <= 0) throw Error("a4d synth: duration and rates must be positive");
    if (o.width < 64 || o.height < 48) throw Error("a4d synth: the scene camera must be at least 64x48");
    if (o.b_frames >= 0 && o.codec == VideoCodec::mpeg4 && o.b_frames != 0) throw Error("a4d synth: --b-frames is for --codec h264 (the MPEG-4 writer has none)");
    if (o.motion_blur_ms < 0 || o.motion_blur_ms * 1e-3 > 1.0 / o.fps) throw Error("a4d synth: --motion-blur must be between 0 and a frame's time");
    if (!o.person_model.empty() && o.person_model != kBuiltInFigure && !fs::exists(o.person_model))
        throw Error(o.person_model + ": no such person model (--person: a skinned glTF, or \"" + std::string(kBuiltInFigure) + "\" for the built-in one)");
    fs::create_directories(o.out + "/truth");
    const CalibratedCamera camera = synth_scene_camera(o.width, o.height);
    const Eigen::Isometry3d camera_from_glasses = synth_camera_from_glasses();
    TobiiRecordingWriter writer(o.out, camera, camera_from_glasses);
    SynthMapGap gap;
    gap.seed = o.seed;
    gap.triangles = o.scan_triangles;
    const double tag_size = write_world(scenario, o, gap);

    // The world as it really is (not the map where there is a gap), the objects as they really
    // moved: the video and the gaze truth are of it.
    auto context = Context::create();
    OffscreenRenderer renderer(*context);
    const auto world = std::make_shared<SceneData>(load_gltf(o.out + "/truth/world.glb"));
    const ModelHandle map = renderer.add_model(world);
    ObjectScene scene(renderer, map);
    std::map<std::uint32_t, std::string> names{{0, "map"}};
    std::uint32_t board = 0, person = 0;
    for (const ObjectSpec& spec : read_objects_file(o.out + "/truth/objects.json")) {
        const std::uint32_t id = scene.add(spec);
        names[id] = spec.name;
        (spec.name == "board" ? board : person) = id;
    }

    SynthSummary summary;
    // The video: each frame exposed over the blur time around its timestamp, through the lens.
    const LensRendering lens(camera);
    const int b_frames = o.b_frames >= 0 ? o.b_frames : o.codec == VideoCodec::h264 ? 3 : 0;
    H264Settings h264;
    h264.b_frames = b_frames;
    VideoFileWriter video(o.out + "/scenevideo.mp4", o.codec, o.fps, static_cast<int>(o.width), static_cast<int>(o.height), h264);
    std::mt19937 rng(o.seed);
    const double exposure_s = o.motion_blur_ms * 1e-3;
    int most_sub_frames = 0;
    Trajectory truth;
    const auto frames = static_cast<std::uint64_t>(std::floor(o.duration_s * o.fps + 1e-9));
    for (std::uint64_t i = 0; i < frames; ++i) {
        const double t = i / o.fps;
        truth.push_back({t, scenario.head(t)});
        if (std::any_of(scenario.dark.begin(), scenario.dark.end(), [t](const auto& d) { return t >= d.first && t < d.second; })) {
            // The lens covered: black but for the sensor's read noise.
            video.write(lens.dark_image(rng));
            ++summary.frames;
            continue;
        }
        // Sub-frames at the middles of equal slices of the exposure, as many as the image moves
        // pixels during it (the box filter of a shutter open that long).
        const int sub_frames = motion_blur_sub_frames(image_motion_px(scenario, !o.person_model.empty(), camera, t, exposure_s), exposure_s);
        most_sub_frames = std::max(most_sub_frames, sub_frames);
        ExposureLight light(lens.pinhole().width, lens.pinhole().height);
        for (int k = 0; k < sub_frames; ++k) {
            const double at = sub_frames == 1 ? t : t + ((k + 0.5) / sub_frames - 0.5) * exposure_s;
            RenderView view;
            view.intrinsics = lens.pinhole();
            view.world_from_camera = scenario.head(at);
            view.colour = true;
            light.add(renderer.render_full(view, scene.draws_at(at)));
        }
        // The auto-exposure hunting: ±15% over 7 s, around a level that keeps the demo room's
        // white ceiling just short of clipping.
        const double exposure = 0.85 * (1.0 + 0.15 * std::sin(2 * pi * t / 7.0));
        video.write(lens.camera_image(light, exposure, rng));
        ++summary.frames;
        if (!o.quiet && i % 25 == 0) std::printf("synth: frame %llu/%llu\n", static_cast<unsigned long long>(i), static_cast<unsigned long long>(frames));
    }
    video.finish();
    write_tum(truth, o.out + "/truth/camera.tum");

    // Gaze; the exact gaze point and the floor (the written pixel with the true poses) of each,
    // with the AOIs a4d process gives them by default (the map's and the figure's node names).
    GazeHitLookup lookup(renderer, camera);
    scene.apply_aois(lookup);
    lookup.set_aois(map, aois_from_node_names(*world));
    SynthGazeNoise noise{o.gaze_noise_deg, o.gaze_bias_deg, o.seed};
    SynthGazeScript script(lookup, scene, scenario, board, person, camera, noise);
    std::vector<SynthGazeSample> samples;
    for (std::uint64_t i = 0;; ++i) {
        const double t = 0.004 + i / o.gaze_hz;  // the eye tracker's clock starts a little after the video's
        if (t >= o.duration_s) break;
        samples.push_back(script.at(t));
    }
    std::ofstream gaze_truth(o.out + "/truth/gaze.csv");
    gaze_truth << "time_s,phase,truth_x_px,truth_y_px,written_x_px,written_y_px,target_x_m,target_y_m,target_z_m,"
                  "status,object,gaze_x_m,gaze_y_m,gaze_z_m,floor_status,floor_object,floor_x_m,floor_y_m,floor_z_m,aoi,floor_aoi\n";
    gaze_truth.precision(10);
    Trajectory camera_at_gaze;
    const auto hit_fields = [&](const GazeHit& hit) {
        std::ostringstream f;
        f.precision(10);
        f << to_string(hit.status) << ',';
        if (hit.status == GazeStatus::hit) f << names[hit.object_id] << ',' << hit.world_point.x() << ',' << hit.world_point.y() << ',' << hit.world_point.z();
        else f << ",,,";
        return f.str();
    };
    const std::size_t batch = 512;
    for (std::size_t first = 0; first < samples.size(); first += batch) {
        const std::size_t n = std::min(batch, samples.size() - first);
        std::vector<DrawList> draws(n);
        std::vector<GazeQuery> exact(n), written(n);
        for (std::size_t k = 0; k < n; ++k) {
            const SynthGazeSample& s = samples[first + k];
            draws[k] = scene.draws_at(s.time);
            exact[k].world_from_camera = written[k].world_from_camera = scenario.head(s.time);
            exact[k].draws = written[k].draws = &draws[k];
            exact[k].pixel = s.truth_pixel;
            exact[k].valid_gaze = s.written.has_value();
            written[k].valid_gaze = s.written.has_value();
            if (s.written) written[k].pixel = *s.written;
        }
        const std::vector<GazeHit> exact_hits = lookup.lookup(exact, draws.front());
        const std::vector<GazeHit> floor_hits = lookup.lookup(written, draws.front());
        for (std::size_t k = 0; k < n; ++k) {
            const SynthGazeSample& s = samples[first + k];
            writer.add_gaze(s.time, s.written);
            camera_at_gaze.push_back({s.time, exact[k].world_from_camera});
            ++summary.gaze_samples;
            summary.valid_gaze_samples += s.written.has_value();
            gaze_truth << s.time << ',' << s.phase << ',' << s.truth_pixel.x() << ',' << s.truth_pixel.y() << ',';
            if (s.written) gaze_truth << s.written->x() << ',' << s.written->y() << ',';
            else gaze_truth << ",,";
            if (s.target) gaze_truth << s.target->x() << ',' << s.target->y() << ',' << s.target->z() << ',';
            else gaze_truth << ",,,";
            gaze_truth << hit_fields(exact_hits[k]) << ',' << hit_fields(floor_hits[k]) << ',' << csv_field(exact_hits[k].aoi) << ','
                       << csv_field(floor_hits[k].aoi) << '\n';
        }
    }
    gaze_truth.close();
    if (!gaze_truth) throw Error(o.out + "/truth/gaze.csv: could not write");
    write_tum(camera_at_gaze, o.out + "/truth/camera_at_gaze.tum");

    const Eigen::Isometry3d glasses_from_camera = camera_from_glasses.inverse();
    const ImuModel imu;
    std::normal_distribution<double> unit(0, 1);
    for (std::uint64_t i = 0;; ++i) {
        const double t = i / o.imu_hz;
        if (t > o.duration_s) break;
        ImuSample s = imu_on_path(scenario.head, t, glasses_from_camera, kGravity);
        s.accel += imu.accel_bias + imu.accel_noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        s.gyro += imu.gyro_bias + imu.gyro_noise * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        writer.add_imu(s);
        ++summary.imu_samples;
    }
    for (const auto& [time, tag] : scenario.events) writer.add_event(time, tag);
    writer.finish(o.duration_s);

    summary.initial_pose = tum_pose_text(scenario.head(0));
    write_text(o.out + "/truth/initial_pose.txt", summary.initial_pose + "\n");
    const auto vector = [](const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; };
    const json description = {
        {"scenario", scenario.name}, {"seed", o.seed}, {"duration_s", o.duration_s}, {"width", o.width}, {"height", o.height},
        {"fps", o.fps}, {"gaze_hz", o.gaze_hz}, {"imu_hz", o.imu_hz}, {"gaze_noise_deg", o.gaze_noise_deg},
        {"gaze_bias_deg", o.gaze_bias_deg}, {"motion_blur_ms", o.motion_blur_ms}, {"board", scenario.board == SynthBoard::carried ? "carried" : scenario.board == SynthBoard::in_map ? "in_map" : "none"},
        {"board_size_m", 0.24}, {"tag_size_m", tag_size}, {"person_model", o.person_model.empty() ? json(nullptr) : o.person_model == kBuiltInFigure ? json(kBuiltInFigure) : json(fs::absolute(o.person_model).string())},
        {"gravity_world", vector(kGravity)}, {"imu_frame", "glasses"},
        {"imu", {{"accel_bias", vector(imu.accel_bias)}, {"gyro_bias", vector(imu.gyro_bias)}, {"accel_noise", imu.accel_noise}, {"gyro_noise", imu.gyro_noise}}},
        {"frames", summary.frames}, {"gaze_samples", summary.gaze_samples}, {"imu_samples", summary.imu_samples},
        {"dark_s", scenario.dark}, {"fast_turns_s", scenario.fast_turns},
        {"video", {{"codec", to_string(o.codec)}, {"b_frames", b_frames}, {"most_sub_frames", most_sub_frames},
                   {"colour", "rendered sRGB albedo decoded to linear light; blur, lens, exposure and noise in linear light; sRGB-encoded, 8-bit"},
                   {"lens_blur_px", lens.optics().lens_blur_px_1080p * o.width / 1920.0}, {"vignetting", lens.optics().vignetting},
                   {"sensor_full_well", lens.optics().noise.full_well}, {"sensor_read_noise", lens.optics().noise.read_noise}}},
        {"map_gap", o.map_gap ? describe(gap) : json(nullptr)},
        {"photos", o.photos.empty() ? json(nullptr) : json(fs::absolute(o.photos).string())}};
    write_text(o.out + "/truth/synth.json", description.dump(2) + "\n");
    return summary;
}

}  // namespace a4d
