// a4d synth's truth is self-consistent (the exact gaze pixel is the true point seen from the true
// pose; the written IMU integrates back to the true path), a4d eval scores the truth as zero, and
// short Table I scenarios run end to end: synth → process → eval, within bounds of the floor.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/core/json_file.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/pipeline/synth_camera.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/gaze_readers.hpp"
#include "attention4d/recordings/imu_readers.hpp"
#include "attention4d/recordings/recording.hpp"
#include "attention4d/localization/gyro_bridge.hpp"
#include "attention4d/pipeline/neon_native_export.hpp"
#include "attention4d/pipeline/pose_lookup.hpp"
#include "attention4d/pipeline/video_frame_times.hpp"
#include "attention4d/recordings/tobii_g2_writer.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

// Writes a recording with a4d synth (its default video: H.264 with B-frames, as users' videos
// are); returns its folder.
std::string synthesize(const std::string& scenario, double seconds, const std::string& size, const std::string& options = "") {
    const std::string folder = test::temporary_folder("synth_" + scenario);
    std::string output;
    char duration[32];
    std::snprintf(duration, sizeof duration, "%g", seconds);
    const int status = test::run_a4d("synth --scenario " + scenario + " --duration " + duration + " --size " + size + " " + options + " --out '" + folder + "'", output);
    EXPECT_EQ(status, 0) << output;
    EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
    return folder;
}

Eigen::Isometry3d pose_at(const Trajectory& trajectory, double time) {
    for (const StampedPose& p : trajectory)
        if (std::abs(p.time - time) < 1e-6) return p.pose;
    ADD_FAILURE() << "no pose at " << time << " s";
    return Eigen::Isometry3d::Identity();
}

TEST(SynthTruth, TheExactGazePixelIsTheTruePointSeenFromTheTruePose) {
    const std::string folder = synthesize("static-walk", 3.0, "480x270");
    const std::unique_ptr<Recording> recording = open_recording(folder);
    const Trajectory camera = read_tum(folder + "/truth/camera_at_gaze.tum");
    std::map<long, Eigen::Vector2d> written;  // by time in µs: what the eye tracker's file says
    recording->read_gaze([&](const GazeSample& s) {
        if (s.valid) written[std::lround(s.time * 1e6)] = s.pixel;
    });
    CsvRows csv(folder + "/truth/gaze.csv");
    const std::size_t time = csv.column("time_s"), phase = csv.column("phase"), truth_x = csv.column("truth_x_px"), written_x = csv.column("written_x_px"),
                      target_x = csv.column("target_x_m"), gaze_x = csv.column("gaze_x_m"), object = csv.column("object");
    std::vector<std::string> f;
    std::size_t fixations = 0, rows = 0;
    double worst_projection = 0, worst_written = 0, worst_target = 0;
    while (csv.next(f)) {
        ++rows;
        const double t = csv.number(f, time);
        if (!f[written_x].empty()) {
            const auto found = written.find(std::lround(t * 1e6));
            ASSERT_NE(found, written.end()) << "no gaze sample in gazedata.gz at " << t << " s";
            const Eigen::Vector2d pixel(csv.number(f, written_x), csv.number(f, written_x + 1));
            worst_written = std::max(worst_written, (found->second - pixel).norm());
        }
        if (f[phase] != "fixation") continue;
        ++fixations;
        const Eigen::Vector3d target(csv.number(f, target_x), csv.number(f, target_x + 1), csv.number(f, target_x + 2));
        const Eigen::Vector2d exact(csv.number(f, truth_x), csv.number(f, truth_x + 1));
        const Eigen::Vector2d seen = point_to_pixel(recording->camera(), (pose_at(camera, t).inverse() * target).normalized());
        worst_projection = std::max(worst_projection, (seen - exact).norm());
        // The board is part of this map: the exact ray meets the map where the target is.
        ASSERT_EQ(f[object], "map");
        const Eigen::Vector3d gaze(csv.number(f, gaze_x), csv.number(f, gaze_x + 1), csv.number(f, gaze_x + 2));
        worst_target = std::max(worst_target, (gaze - target).norm());
    }
    std::printf("%zu rows, %zu in fixations: projection within %.2g px, gazedata.gz within %.2g px, exact hits within %.2g mm of the targets\n",
                rows, fixations, worst_projection, worst_written, 1e3 * worst_target);
    EXPECT_EQ(rows, 300u);
    EXPECT_GT(fixations, 200u);
    EXPECT_LT(worst_projection, 0.01);
    EXPECT_LT(worst_written, 0.01);
    EXPECT_LT(worst_target, 1e-3);
}

// From the true state at 1.6 s, a second of the written IMU (its bias, from synth.json, removed)
// carries the glasses to the true pose within what its white noise leaves: 0.02 m/s² a sample
// at 100 Hz is σ ≈ 1.2 mm an axis after 1 s, the gyro's 0.002 rad/s tilts gravity into another
// ~0.5 mm; the bound is 3σ of their sum (6 mm) and 0.05°. A wrong frame, sign or lever arm
// would be centimetres to metres off.
TEST(SynthTruth, TheWrittenImuIntegratesBackToTheTrajectory) {
    const std::string folder = synthesize("dynamic-follow", 4.0, "320x180");
    const std::unique_ptr<Recording> recording = open_recording(folder);
    const nlohmann::json description = read_json_file(folder + "/truth/synth.json", "synth description");
    const auto vector = [](const nlohmann::json& v) { return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()); };
    const Eigen::Vector3d accel_bias = vector(description["imu"]["accel_bias"]), gyro_bias = vector(description["imu"]["gyro_bias"]);
    const Eigen::Vector3d gravity = vector(description["gravity_world"]);
    const std::vector<ImuSample> imu = read_all_imu(recording->files().imu, read_tobii_imu);
    const Trajectory camera = read_tum(folder + "/truth/camera.tum");
    // The IMU is in the glasses frame: world_from_imu = world_from_camera · camera_from_glasses.
    const auto imu_pose = [&](double t) { return Eigen::Isometry3d(pose_at(camera, t) * recording->imu_from_camera()->inverse()); };
    const double start = 1.6, end = 2.6, h = 0.04;  // frame times; velocity by central difference of the frames
    Eigen::Isometry3d pose = imu_pose(start);
    Eigen::Vector3d velocity = (imu_pose(start + h).translation() - imu_pose(start - h).translation()) / (2 * h);
    std::size_t used = 0;
    for (std::size_t k = 0; k + 1 < imu.size(); ++k) {
        if (imu[k].time < start - 1e-9 || imu[k + 1].time > end + 1e-9) continue;
        const double dt = imu[k + 1].time - imu[k].time;
        // Midpoint rule: the rate and force halfway through the step.
        const Eigen::Vector3d gyro = 0.5 * (imu[k].gyro + imu[k + 1].gyro) - gyro_bias;
        const Eigen::Vector3d force = 0.5 * (imu[k].accel + imu[k + 1].accel) - accel_bias;
        const Eigen::Matrix3d half_turn = Eigen::AngleAxisd(0.5 * gyro.norm() * dt, gyro.normalized()).toRotationMatrix();
        const Eigen::Vector3d acceleration = pose.linear() * half_turn * force + gravity;
        pose.translation() += velocity * dt + 0.5 * acceleration * dt * dt;
        velocity += acceleration * dt;
        pose.linear() = pose.linear() * half_turn * half_turn;
        ++used;
    }
    const Eigen::Isometry3d truth = imu_pose(end);
    const double position_error = (pose.translation() - truth.translation()).norm();
    const double angle_error = Eigen::AngleAxisd(truth.linear().transpose() * pose.linear()).angle() * 180 / 3.14159265358979;
    const double travelled = (truth.translation() - imu_pose(start).translation()).norm();
    std::printf("%zu IMU steps over %.1f s (%.2f m travelled): %.2f mm and %.3f deg from the true pose\n", used, end - start, travelled,
                1e3 * position_error, angle_error);
    EXPECT_EQ(used, 100u);
    EXPECT_GT(travelled, 0.2);
    EXPECT_LT(position_error, 0.006);
    EXPECT_LT(angle_error, 0.05);
}

nlohmann::json evaluate(const std::string& result, const std::string& truth) {
    std::string output;
    EXPECT_EQ(test::run_a4d("eval --json --result '" + result + "' --truth '" + truth + "'", output), 0) << output;
    return nlohmann::json::parse(output);
}

// A result that maps every sample where the truth says: zero error, every label right.
TEST(SynthEval, AResultEqualToTheTruthScoresZero) {
    const std::string folder = synthesize("dynamic-still-1.5", 2.0, "320x180");
    const std::string result = test::temporary_folder("synth_perfect_result");
    std::filesystem::copy_file(folder + "/truth/camera.tum", result + "/trajectory.tum");
    std::ofstream rows(result + "/gaze_hits.csv");
    rows << "time_s,status,object,world_x_m,world_y_m,world_z_m\n";
    CsvRows csv(folder + "/truth/gaze.csv");
    const std::size_t time = csv.column("time_s"), status = csv.column("status"), object = csv.column("object"), x = csv.column("gaze_x_m");
    std::vector<std::string> f;
    while (csv.next(f)) rows << f[time] << ',' << f[status] << ',' << f[object] << ',' << f[x] << ',' << f[x + 1] << ',' << f[x + 2] << '\n';
    rows.close();
    const nlohmann::json e = evaluate(result, folder);
    std::printf("%s\n", e.dump(2).c_str());
    EXPECT_EQ(e["matched"], e["truth_samples"]);
    EXPECT_EQ(e["hit_accuracy"].get<double>(), 1.0);
    ASSERT_GE(e["gaze"].size(), 2u);  // all, board
    for (const auto& group : e["gaze"]) {
        EXPECT_GT(group["ours"]["samples"].get<int>(), 100) << group["object"];
        EXPECT_EQ(group["unmapped"].get<int>(), 0);
        EXPECT_LT(group["ours"]["ape_mean_m"].get<double>(), 1e-9);
        EXPECT_LT(group["ours"]["ate_m"].get<double>(), 1e-6);
        EXPECT_LT(group["ratio_to_floor"].get<double>(), 1e-6);
        EXPECT_GT(group["floor"]["ape_mean_m"].get<double>(), 0.005) << "the floor carries the gaze noise";
    }
    EXPECT_LT(e["camera_ate"]["rmse_m"].get<double>(), 1e-6);
    EXPECT_LT(e["camera_rpe"]["translation_rmse_m"].get<double>(), 1e-6);
    EXPECT_TRUE(e["objects"].empty()) << "no objects/ in the result, no object scored";
    // The board's true track as the result's: zero error.
    std::filesystem::create_directories(result + "/objects");
    std::filesystem::copy_file(folder + "/truth/board.tum", result + "/objects/board.tum");
    const nlohmann::json with_board = evaluate(result, folder);
    ASSERT_EQ(with_board["objects"].size(), 1u);
    EXPECT_GT(with_board["objects"][0]["poses"].get<int>(), 100);
    EXPECT_LT(with_board["objects"][0]["translation_max_m"].get<double>(), 1e-6);
    EXPECT_LT(with_board["objects"][0]["rotation_max_deg"].get<double>(), 1e-3);
}

// A scenario end to end, as the README's demo runs it.
nlohmann::json synth_process_eval(const std::string& scenario, double seconds, const std::string& synth_options = "",
                                  std::string* out_folder = nullptr) {
    const std::string folder = synthesize(scenario, seconds, "640x360", synth_options);
    const std::string out = test::temporary_folder("synth_out_" + scenario);
    if (out_folder) *out_folder = out;
    std::string pose;
    std::getline(std::ifstream(folder + "/truth/initial_pose.txt"), pose);
    std::string output;
    const int status = test::run_a4d("process --recording '" + folder + "' --map '" + folder + "/map.glb' --objects '" + folder +
                                         "/objects.json' --initial-pose \"" + pose + "\" --out '" + out + "' --quiet",
                                     output);
    EXPECT_EQ(status, 0) << output;
    EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
    const nlohmann::json summary = read_json_file(out + "/summary.json", "summary");
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["tracked_frames"], summary["frames"]);
    const nlohmann::json e = evaluate(out, folder);
    std::string table;
    test::run_a4d("eval --result '" + out + "' --truth '" + folder + "'", table);
    std::printf("%s", table.c_str());
    EXPECT_EQ(e["matched"], e["truth_samples"]);
    EXPECT_EQ(e["result_rows"], e["truth_samples"]) << "every gaze sample has its row";
    return e;
}

TEST(SynthEndToEnd, StaticWalkMapsGazeNearTheFloor) {
    const nlohmann::json e = synth_process_eval("static-walk", 4.0);
    const auto& all = e["gaze"][0];
    EXPECT_GT(all["ours"]["samples"].get<int>(), 300);
    EXPECT_LT(all["ratio_to_floor"].get<double>(), 1.3);
    EXPECT_GT(e["hit_accuracy"].get<double>(), 0.97);
    EXPECT_LT(e["camera_ate"]["rmse_m"].get<double>(), 0.01);
}

// The same walk tracked against a scan of the room rather than the room itself.
TEST(SynthEndToEnd, StaticWalkTracksAgainstAScannedMap) {
    const nlohmann::json e = synth_process_eval("static-walk", 4.0, "--map-gap");
    const auto& all = e["gaze"][0];
    EXPECT_GT(all["ours"]["samples"].get<int>(), 300);
    EXPECT_LT(all["ratio_to_floor"].get<double>(), 1.3);
    EXPECT_GT(e["hit_accuracy"].get<double>(), 0.95);
    EXPECT_LT(e["camera_ate"]["rmse_m"].get<double>(), 0.02);
}

TEST(SynthEndToEnd, WithoutAFirstPoseOrAfterALossTheMapWideSearchFindsTheCamera) {
    // Camera-like video against the scan (the map gap), no --initial-pose, no anchor tags: the
    // first frame's pose is searched over the whole room, pitch and roll from the IMU's gravity.
    const std::string folder = synthesize("dynamic-still-1.5", 2.0, "640x360", "--map-gap");
    const std::string out = test::temporary_folder("synth_out_searched");
    std::string output;
    ASSERT_EQ(test::run_a4d("process --recording '" + folder + "' --map '" + folder + "/map.glb' --objects '" + folder +
                                "/objects.json' --no-overlay --no-report --out '" + out + "'",
                            output),
              0)
        << output;
    const nlohmann::json summary = read_json_file(out + "/summary.json", "summary");
    const nlohmann::json& first = summary["first_pose"];
    ASSERT_EQ(first["source"], "map search") << summary.dump(1);
    EXPECT_EQ(first["frame"], 0);
    EXPECT_TRUE(first["up_from_imu"].get<bool>());
    EXPECT_GE(first["runner_up_nid"].get<double>() - first["final_nid"].get<double>(), 0.01);
    EXPECT_EQ(summary["tracked_frames"], summary["frames"]);
    const Trajectory truth = read_tum(folder + "/truth/camera.tum"), tracked = read_tum(out + "/trajectory.tum");
    ASSERT_FALSE(tracked.empty());
    const Eigen::Isometry3d start = tracked.front().pose, true_start = pose_at(truth, tracked.front().time);
    const double off_m = (start.translation() - true_start.translation()).norm();
    const double off_deg = Eigen::AngleAxisd(start.linear().transpose() * true_start.linear()).angle() * 180 / 3.14159265358979;
    std::printf("map-wide search: %.1f mm and %.2f deg from the truth, final NID %.3f (runner-up %.3f), %s s\n", 1e3 * off_m, off_deg,
                first["final_nid"].get<double>(), first["runner_up_nid"].get<double>(), first["seconds"].dump().c_str());
    EXPECT_LT(off_m, 0.02);
    EXPECT_LT(off_deg, 1.0);

    // A first pose given 2.3 m off and upside down: the tracker's own recovery looks only near
    // it, so the camera stays lost until the map-wide search after half a second finds it.
    const std::string wrong = test::temporary_folder("synth_out_wrong_start");
    output.clear();
    ASSERT_EQ(test::run_a4d("process --recording '" + folder + "' --map '" + folder + "/map.glb' --objects '" + folder +
                                "/objects.json' --initial-pose \"0.8 1.6 4.5 0 0 0 1\" --no-overlay --no-report --out '" + wrong + "'",
                            output),
              0)
        << output;
    const nlohmann::json again = read_json_file(wrong + "/summary.json", "summary");
    ASSERT_GE(again["map_searches"].size(), 1u) << again.dump(1);
    const nlohmann::json& search = again["map_searches"][0];
    EXPECT_EQ(search["reason"], "after loss");
    EXPECT_TRUE(search["found"].get<bool>()) << search.dump();
    EXPECT_LE(search["time"].get<double>(), 0.6);
    CsvRows rows(wrong + "/tracking.csv");
    std::vector<std::string> f;
    double last_lost = -1;
    std::size_t after = 0, tracked_after = 0;
    while (rows.next(f)) {
        const double time = std::stod(f[rows.column("time_s")]);
        if (f[rows.column("status")] == "lost") last_lost = time;
        if (time > search["time"].get<double>()) ++after, tracked_after += f[rows.column("status")] == "tracked";
    }
    EXPECT_LT(last_lost, 0.6) << "lost for longer than the search takes to start";
    EXPECT_EQ(tracked_after, after);
    double worst = 0;
    for (const StampedPose& p : read_tum(wrong + "/trajectory.tum")) worst = std::max(worst, (p.pose.translation() - pose_at(truth, p.time).translation()).norm());
    std::printf("after a wrong start: lost until %.2f s, found by the map-wide search at %.2f s; tracked frames within %.1f mm of the truth\n",
                last_lost, search["time"].get<double>(), 1e3 * worst);
    EXPECT_LT(worst, 0.03);
}

TEST(SynthEndToEnd, DynamicStillTracksTheCarriedBoardByItsTags) {
    std::string out;
    const nlohmann::json e = synth_process_eval("dynamic-still-1.5", 4.0, "", &out);
    const nlohmann::json* board = nullptr;
    for (const auto& group : e["gaze"])
        if (group["object"] == "board") board = &group;
    ASSERT_NE(board, nullptr) << e.dump(2);
    EXPECT_GT((*board)["ours"]["samples"].get<int>(), 300);
    EXPECT_LT((*board)["unmapped"].get<double>(), 0.05 * (*board)["fixation_samples"].get<double>());
    EXPECT_LT((*board)["ratio_to_floor"].get<double>(), 1.1);  // measured 1.024
    EXPECT_GT(e["hit_accuracy"].get<double>(), 0.97);
    EXPECT_LT(e["camera_ate"]["rmse_m"].get<double>(), 0.01);
    // The board's trajectory, how each pose was known, and every tag seen.
    const Trajectory track = read_tum(out + "/objects/board.tum");
    EXPECT_GT(track.size(), 90u);
    CsvRows sources(out + "/objects/board_sources.csv");
    std::vector<std::string> f;
    std::size_t rows = 0, measured = 0;
    while (sources.next(f)) ++rows, measured += f[sources.column("source")] == "measured";
    EXPECT_EQ(rows, track.size());
    EXPECT_GT(measured, 90u);
    CsvRows detections(out + "/objects/tag_detections.csv");
    std::size_t tags = 0;
    while (detections.next(f)) {
        ++tags;
        EXPECT_EQ(f[detections.column("object")], "board");
        EXPECT_LT(detections.number(f, detections.column("reprojection_rms_px")), 1.0);
    }
    EXPECT_GE(tags, measured);
    ASSERT_EQ(e["objects"].size(), 1u) << e.dump(2);
    const nlohmann::json& scored = e["objects"][0];
    EXPECT_EQ(scored["object"], "board");
    EXPECT_EQ(scored["poses"].get<std::size_t>(), track.size());
    // Measured (4 s at 640 × 360: tags of 19 px, the board 1.5 m away, the camera-like H.264
    // video): translation RMSE 5.7 mm, max 31.5 mm; rotation mean 0.59°, max 2.34°; depth along
    // the ray −0.01 % (|·| 0.20 %, worst pose 1.92 %). With the board's texture filtered in code
    // values rather than in light, the tags looked 1 % too near (RMSE 15.3 mm, depth −0.95 %).
    EXPECT_LT(scored["translation_rmse_m"].get<double>(), 0.01);
    EXPECT_LT(scored["translation_max_m"].get<double>(), 0.045);
    EXPECT_LT(scored["rotation_mean_deg"].get<double>(), 1.0);
    EXPECT_LT(scored["rotation_max_deg"].get<double>(), 5.0) << "no pose flipped to the square's mirror solution";
    EXPECT_GT(scored["depth_poses"].get<int>(), 90);
    EXPECT_LT(std::abs(scored["depth_error_mean_percent"].get<double>()), 0.15);
    EXPECT_LT(scored["depth_error_mean_abs_percent"].get<double>(), 0.3);
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// The demo's mix with the project's own skinned figure walking about: the person is driven by the
// joint stream the synth wrote, and gaze on it is mapped onto it.
TEST(SynthEndToEnd, TheDemoMapsGazeOnTheWalkingFigure) {
    const nlohmann::json e = synth_process_eval("demo", 6.0, "--person figure");
    const nlohmann::json* person = nullptr;
    for (const auto& group : e["gaze"])
        if (group["object"] == "person") person = &group;
    ASSERT_NE(person, nullptr) << "no fixation on the person: " << e.dump(2);
    EXPECT_GT((*person)["ours"]["samples"].get<int>(), 20);
    EXPECT_LT((*person)["ratio_to_floor"].get<double>(), 1.3);
    EXPECT_GT(e["hit_accuracy"].get<double>(), 0.9);
    EXPECT_LT(e["camera_ate"]["rmse_m"].get<double>(), 0.01);
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// A frame of tracking.csv and how far its pose is from the truth (NaN unless tracked).
struct FrameOutcome {
    double time = 0;
    std::string status;
    bool recovered = false;
    double error_m = std::nan("");
};

std::vector<FrameOutcome> frame_outcomes(const std::string& out, const Trajectory& truth) {
    CsvRows rows(out + "/tracking.csv");
    const std::size_t frame = rows.column("frame"), time = rows.column("time_s"), status = rows.column("status"),
                      recovered = rows.column("recovered"), tx = rows.column("tx"), ty = rows.column("ty"), tz = rows.column("tz");
    std::vector<FrameOutcome> outcomes;
    std::vector<std::string> fields;
    while (rows.next(fields)) {
        FrameOutcome o;
        o.time = rows.number(fields, time);
        o.status = fields[status];
        o.recovered = fields[recovered] == "1";
        if (o.status == "tracked") {
            const Eigen::Vector3d p(rows.number(fields, tx), rows.number(fields, ty), rows.number(fields, tz));
            o.error_m = (p - truth.at(static_cast<std::size_t>(rows.integer(fields, frame))).pose.translation()).norm();
        }
        outcomes.push_back(o);
    }
    return outcomes;
}

struct GazeRow {
    double time;
    std::string status, pose_source;
};

std::vector<GazeRow> gaze_rows(const std::string& out) {
    CsvRows rows(out + "/gaze_hits.csv");
    const std::size_t time = rows.column("time_s"), status = rows.column("status"), source = rows.column("pose_source");
    std::vector<GazeRow> result;
    std::vector<std::string> fields;
    while (rows.next(fields)) result.push_back({rows.number(fields, time), fields[status], fields[source]});
    return result;
}

// The dark stretch and the fast turn of a tracking-loss recording (its synth.json's).
struct Trouble {
    double dark_from, dark_to, turn_from, turn_to;
};

// What a run made of the lens covered and the look over the shoulder: the dark frames blank,
// tracking back within a second of the dark and of the turn, no tracked frame more than 3 cm from
// the truth, the dark's gaze on IMU-only poses within `horizon` s of the last tracked frame (none
// without the IMU) and no_pose after. Returns the gaze rows' times that got IMU-only poses; the
// last frame tracked before the dark in `last_tracked`.
// The dark's gaze: with `bridged` (an IMU, --imu-bridge) every row between the last frame
// before it and the first after is imu_bridged; else imu_only within `horizon`, then none. Returns
// the times of the rows posed by the IMU (either way).
std::vector<double> expect_loss_handled(const std::string& out, const Trajectory& truth, const Trouble& trouble, double horizon,
                                        const char* label, double* last_tracked = nullptr, bool bridged = false,
                                        double worst_tracked_m = 0.03) {
    const std::vector<FrameOutcome> frames = frame_outcomes(out, truth);
    double last_before_dark = -1, first_after_dark = -1, first_after_turn = -1, worst = 0;
    int lost_in_turn = 0;
    for (const FrameOutcome& f : frames) {
        if (f.time >= trouble.dark_from && f.time < trouble.dark_to) {
            EXPECT_EQ(f.status, "blank") << f.time;
            continue;
        }
        if (f.status != "tracked") {
            const bool in_turn = f.time >= trouble.turn_from && f.time < trouble.turn_to + 1.0;
            EXPECT_TRUE(in_turn) << "lost at " << f.time << " s, away from the dark and the turn";
            lost_in_turn += in_turn;
            continue;
        }
        worst = std::max(worst, f.error_m);
        if (f.time < trouble.dark_from) last_before_dark = f.time;
        if (f.time >= trouble.dark_to && first_after_dark < 0) first_after_dark = f.time;
        if (f.time >= trouble.turn_to && first_after_turn < 0) first_after_turn = f.time;
    }
    EXPECT_LT(worst, worst_tracked_m) << "a frame called tracked is off the truth";
    EXPECT_TRUE(first_after_dark >= trouble.dark_to && first_after_dark < trouble.dark_to + 1.0) << "not back within a second of the dark";
    EXPECT_TRUE(first_after_turn >= trouble.turn_to && first_after_turn < trouble.turn_to + 1.0) << "not back within a second of the turn";
    if (last_tracked) *last_tracked = last_before_dark;
    std::vector<double> imu_only;
    int no_pose = 0;
    for (const GazeRow& row : gaze_rows(out)) {
        if (row.time <= last_before_dark || row.time >= first_after_dark) continue;
        EXPECT_NE(row.pose_source, "tracked") << "gaze at " << row.time << " s posed across the dark";
        if (bridged) {
            EXPECT_EQ(row.pose_source, "imu_bridged") << row.time;
            if (row.pose_source == "imu_bridged") imu_only.push_back(row.time);
        } else if (row.pose_source == "imu_only") {
            imu_only.push_back(row.time);
            EXPECT_LE(row.time - last_before_dark, horizon + 1e-9) << row.time;
        } else {
            EXPECT_EQ(row.pose_source, "none");
            EXPECT_TRUE(row.status == "no_pose" || row.status == "invalid_gaze") << row.status;
            no_pose += row.status == "no_pose";
        }
    }
    std::printf("%s: last tracked %.2f s, back at %.2f s after the dark, %d frames lost in the turn (back at %.2f s), tracked frames within "
                "%.1f mm of the truth; the dark's gaze: %zu rows imu_only, %d no_pose\n",
                label, last_before_dark, first_after_dark, lost_in_turn, first_after_turn, 1e3 * worst, imu_only.size(), no_pose);
    return imu_only;
}

// The tracking-loss recording: a walk with a second of black frames (a hand over the
// lens) and a one-second look over the shoulder at 200°/s.
// The same synthetic recording as a Tobii Pro Glasses 2 segment (the G3 folder rewritten: the
// same video, gaze and camera, times on the device clock with "vts" sync lines): a4d process
// gives the same trajectory on both and a row for every gaze sample. Both run without the IMU,
// whose place relative to the G2's camera is not known.
// The same recording in another layout: a4d process on both (without the IMU: the same video,
// the same gaze) gives the same run — every frame's pose, every sample a row.
void expect_the_same_run(const std::string& original, const std::string& rewritten, const char* layout) {
    std::string pose;
    std::getline(std::ifstream(original + "/truth/initial_pose.txt"), pose);
    auto process = [&](const std::string& recording, const std::string& name) {
        const std::string out = test::temporary_folder(name);
        std::string output;
        const int status = test::run_a4d("process --recording '" + recording + "' --map '" + original + "/map.glb' --objects '" + original +
                                             "/objects.json' --initial-pose \"" + pose + "\" --no-imu --quiet --no-overlay --out '" + out + "'",
                                         output);
        EXPECT_EQ(status, 0) << output;
        return out;
    };
    const std::string out_original = process(original, std::string("synth_out_original_") + layout),
                      out_rewritten = process(rewritten, std::string("synth_out_") + layout);
    const nlohmann::json a = read_json_file(out_original + "/summary.json", "summary"), b = read_json_file(out_rewritten + "/summary.json", "summary");
    EXPECT_TRUE(b["accounted"].get<bool>());
    EXPECT_EQ(b["gaze_samples"], a["gaze_samples"]);
    EXPECT_EQ(b["frames"], a["frames"]);
    EXPECT_EQ(b["tracked_frames"], a["tracked_frames"]);
    const Trajectory ta = read_tum(out_original + "/trajectory.tum"), tb = read_tum(out_rewritten + "/trajectory.tum");
    ASSERT_EQ(tb.size(), ta.size());
    ASSERT_FALSE(ta.empty());
    double worst = 0, worst_angle = 0;
    for (std::size_t i = 0; i < ta.size(); ++i) {
        EXPECT_NEAR(tb[i].time, ta[i].time, 1e-6) << i;
        worst = std::max(worst, (tb[i].pose.translation() - ta[i].pose.translation()).norm());
        worst_angle = std::max(worst_angle, Eigen::AngleAxisd(tb[i].pose.linear().transpose() * ta[i].pose.linear()).angle());
    }
    std::printf("%s vs its original: %zu poses, worst %.3g mm and %.3g deg apart\n", layout, ta.size(), 1e3 * worst,
                worst_angle * 180 / 3.14159265358979323846);
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(worst_angle, 1e-3);
    CsvRows rows(out_rewritten + "/gaze_hits.csv");
    std::vector<std::string> fields;
    long count = 0;
    while (rows.next(fields)) ++count;
    EXPECT_EQ(count, a["gaze_samples"].get<long>()) << "every gaze sample has its row";
}

TEST(SynthEndToEnd, AG2SegmentOfTheSameRecordingTracksTheSame) {
    // Sharp frames (--motion-blur 0: one render a frame, not one per pixel of motion): the layout
    // is under test here, not the picture.
    const std::string g3 = synthesize("static-walk", 2.0, "480x270", "--motion-blur 0");
    const std::string g2 = test::temporary_folder("synth_g2_segment");
    write_tobii_g2_segment(g3, g2);
    ASSERT_EQ(open_recording(g2)->format(), RecordingFormat::tobii_g2);
    expect_the_same_run(g3, g2, "G2 segment");
}

// A synthetic recording rewritten as a Neon native recording (at Neon's 1600 × 1200): the reader
// gives back its streams — gaze to float32's precision, the IMU turned into Neon's axes and back —
// and a4d process the same run.
TEST(SynthEndToEnd, ANeonNativeRecordingOfTheSameRecordingTracksTheSame) {
    const std::string tobii = synthesize("static-walk", 2.0, "1600x1200", "--motion-blur 0");  // sharp: as the G2 test
    const std::string neon = test::temporary_folder("synth_neon_native");
    write_neon_native_recording(tobii, neon);
    const std::unique_ptr<Recording> original = open_recording(tobii), rewritten = open_recording(neon);
    ASSERT_EQ(rewritten->format(), RecordingFormat::neon_native);
    EXPECT_TRUE(rewritten->camera_calibrated());
    EXPECT_DOUBLE_EQ(rewritten->camera().intrinsics.fx, original->camera().intrinsics.fx);
    std::vector<GazeSample> a, b;
    original->read_gaze([&](const GazeSample& s) { a.push_back(s); });
    rewritten->read_gaze([&](const GazeSample& s) { b.push_back(s); });
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(b[i].time, a[i].time, 1e-9) << i;
        EXPECT_EQ(b[i].valid, a[i].valid) << i;
        if (a[i].valid) {
            EXPECT_LT((b[i].pixel - a[i].pixel).norm(), 1e-3) << i;  // float32 at 1600 px: 1e-4 px
        }
    }
    std::vector<ImuSample> ia, ib;
    original->read_imu([&](const ImuSample& s) { ia.push_back(s); });
    rewritten->read_imu([&](const ImuSample& s) { ib.push_back(s); });
    ASSERT_EQ(ib.size(), ia.size());
    ASSERT_FALSE(ia.empty());
    // Back into the original's IMU axes: both are known relative to the scene camera.
    const Eigen::Matrix3d back = original->imu_from_camera()->linear() * rewritten->imu_from_camera()->linear().transpose();
    for (std::size_t i = 0; i < ia.size(); ++i) {
        EXPECT_NEAR(ib[i].time, ia[i].time, 1e-9) << i;
        EXPECT_LT((back * ib[i].accel - ia[i].accel).norm(), 1e-5 * (1 + ia[i].accel.norm())) << i;
        EXPECT_LT((back * ib[i].gyro - ia[i].gyro).norm(), 1e-5 * (1 + ia[i].gyro.norm())) << i;
    }
    const std::vector<double> frames = video_frame_times(*original), neon_frames = rewritten->frame_times();
    ASSERT_EQ(neon_frames.size(), frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_NEAR(neon_frames[i], frames[i], 1e-9) << i;
    expect_the_same_run(tobii, neon, "Neon native recording");
}

TEST(SynthEndToEnd, TrackingLossIsReportedBridgedAndRecovered) {
    const std::string folder = synthesize("tracking-loss", 7.0, "640x360");
    const Trajectory truth = read_tum(folder + "/truth/camera.tum");
    const nlohmann::json description = read_json_file(folder + "/truth/synth.json", "synth description");
    const Trouble trouble{description["dark_s"][0][0].get<double>(), description["dark_s"][0][1].get<double>(),
                          description["fast_turns_s"][0][0].get<double>(), description["fast_turns_s"][0][1].get<double>()};
    std::string pose;
    std::getline(std::ifstream(folder + "/truth/initial_pose.txt"), pose);
    const std::string arguments = "process --recording '" + folder + "' --map '" + folder + "/map.glb' --initial-pose \"" + pose + "\" --quiet --no-overlay";
    const std::string out = test::temporary_folder("synth_out_loss");
    std::string output;
    ASSERT_EQ(test::run_a4d(arguments + " --out '" + out + "'", output), 0) << output;
    EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
    const nlohmann::json summary = read_json_file(out + "/summary.json", "summary");
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["blank_frames"].get<int>(), 25);
    double last_tracked = 0;
    const std::vector<double> bridged = expect_loss_handled(out, truth, trouble, 0.5, "with the IMU", &last_tracked, true);
    EXPECT_GE(bridged.size(), 90u) << "the dark's second of 100 Hz gaze bridged (less a blink)";
    const Trajectory truth_at_gaze = read_tum(folder + "/truth/camera_at_gaze.tum");
    {
        // The bridge's poses, as map_gaze looked them up, against the truth: the whole dark, and
        // the frames lost in the turn.
        const std::unique_ptr<Recording> recording = open_recording(folder);
        std::vector<ImuSample> imu;
        recording->read_imu([&](const ImuSample& s) { imu.push_back(s); });
        const GyroBridge gyro(imu, recording->imu_from_camera()->linear().transpose());
        std::vector<double> frame_times;
        for (const FrameOutcome& f : frame_outcomes(out, truth)) frame_times.push_back(f.time);
        const Trajectory tracked = read_tum(out + "/trajectory.tum"), filter = read_tum(out + "/trajectory_imu.tum");
        const PoseLookup lookup{tracked, filter, 0.25, 0.5, &frame_times, &gyro, 2.0};
        double worst_m = 0, worst_deg = 0, linear_worst_deg = 0;
        int compared = 0;
        for (const StampedPose& at : truth_at_gaze) {
            SamplePoseSource source;
            const auto pose = lookup.at(at.time, source);
            if (source != SamplePoseSource::imu_bridged) continue;
            worst_m = std::max(worst_m, (pose->translation() - at.pose.translation()).norm());
            worst_deg = std::max(worst_deg, Eigen::AngleAxisd(pose->linear().transpose() * at.pose.linear()).angle() * 180 / 3.14159265358979);
            Eigen::Isometry3d straight;
            interpolate_pose(tracked, at.time, straight);
            linear_worst_deg = std::max(linear_worst_deg, Eigen::AngleAxisd(straight.linear().transpose() * at.pose.linear()).angle() * 180 / 3.14159265358979);
            ++compared;
        }
        std::printf("IMU-bridged poses: %d, worst %.1f mm and %.2f deg from the truth (straight interpolation: worst %.2f deg)\n", compared,
                    1e3 * worst_m, worst_deg, linear_worst_deg);
        EXPECT_GE(compared, 90);
        EXPECT_LT(worst_m, 0.05);
        EXPECT_LT(worst_deg, 1.0);
    }
    // The IMU-only poses: the filter carried on from the last tracked frame without a picture.
    double worst_bridge = 0;
    int compared = 0;
    for (const StampedPose& p : read_tum(out + "/trajectory_imu.tum")) {
        if (p.time <= last_tracked || p.time > last_tracked + 0.5) continue;
        Eigen::Isometry3d true_pose;
        if (!interpolate_pose(truth_at_gaze, p.time, true_pose, 0.02)) continue;
        worst_bridge = std::max(worst_bridge, (p.pose.translation() - true_pose.translation()).norm());
        ++compared;
    }
    std::printf("IMU-only poses over the first 0.5 s of the dark: %d within %.1f mm of the truth\n", compared, 1e3 * worst_bridge);
    EXPECT_GT(compared, 40);
    EXPECT_LT(worst_bridge, 0.05);

    // The bridge and the horizon are the user's: --resume keeps the frames (they only shape the gaze).
    output.clear();
    ASSERT_EQ(test::run_a4d(arguments + " --out '" + out + "' --resume --imu-bridge 0", output), 0) << output;
    const std::vector<double> forward = expect_loss_handled(out, truth, trouble, 0.5, "--imu-bridge 0");
    EXPECT_GE(forward.size(), 40u) << "half a second of 100 Hz gaze on IMU-only poses (less a blink)";
    output.clear();
    ASSERT_EQ(test::run_a4d(arguments + " --out '" + out + "' --resume --imu-bridge 0 --imu-horizon 0.2", output), 0) << output;
    const std::vector<double> shorter = expect_loss_handled(out, truth, trouble, 0.2, "--imu-bridge 0 --imu-horizon 0.2");
    EXPECT_LT(shorter.size(), forward.size());
    EXPECT_GE(shorter.size(), 15u);

    // Without the IMU: nothing bridges the dark; the recovery search finds the view again.
    const std::string without = test::temporary_folder("synth_out_loss_no_imu");
    output.clear();
    ASSERT_EQ(test::run_a4d(arguments + " --no-imu --out '" + without + "'", output), 0) << output;
    // Without the IMU the first frame after the dark starts from the pose a second before it: on
    // the camera-like video it is tracked 65–82 mm off (NID 0.79–0.81 where the frames around it
    // score 0.67, within the loss margin; where in that wrong basin it stops moves with the
    // kernel's float rounding), and the next frame is back within 15 mm.
    EXPECT_TRUE(expect_loss_handled(without, truth, trouble, 0.5, "without the IMU", nullptr, false, 0.09).empty());
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// The picture types of a video's frames in display order (I, P, B), by ffprobe.
std::string picture_types(const std::string& video) {
    const std::string command = "ffprobe -v error -select_streams v:0 -show_entries frame=pict_type -of csv=p=0 '" + video + "'";
    std::FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return "";
    std::string types;
    for (int c; (c = std::fgetc(pipe)) != EOF;)
        if (c == 'I' || c == 'P' || c == 'B') types += static_cast<char>(c);
    EXPECT_EQ(pclose(pipe), 0) << command;
    return types;
}

TEST(SynthVideo, H264HasTheAskedBFramesAndEveryFrame) {
    const std::string h264 = synthesize("walk", 2.0, "320x180", "--codec h264 --b-frames 2");
    const std::string types = picture_types(h264 + "/scenevideo.mp4");
    const nlohmann::json description = read_json_file(h264 + "/truth/synth.json", "synth description");
    EXPECT_EQ(types.size(), description["frames"].get<std::size_t>()) << types;
    EXPECT_EQ(types.size(), 50u);
    EXPECT_EQ(types.front(), 'I');
    EXPECT_GT(std::count(types.begin(), types.end(), 'B'), 10) << types;
    EXPECT_EQ(types.find("BBB"), std::string::npos) << "at most 2 B-frames in a row: " << types;
    EXPECT_EQ(description["video"]["codec"], "h264");
    EXPECT_EQ(description["video"]["b_frames"], 2);

    const std::string mpeg4 = synthesize("walk", 1.0, "320x180", "--codec mpeg4");
    const std::string plain = picture_types(mpeg4 + "/scenevideo.mp4");
    EXPECT_EQ(plain.size(), 25u);
    EXPECT_EQ(plain.find('B'), std::string::npos) << plain;

    std::string output;
    EXPECT_NE(test::run_a4d("synth --codec mpeg4 --b-frames 2 --duration 1 --size 320x180 --out '" + test::temporary_folder("synth_bad_codec") + "'", output), 0);
    EXPECT_NE(output.find("--b-frames is for --codec h264"), std::string::npos) << output;
    EXPECT_NE(test::run_a4d("synth --codec vp9 --duration 1 --size 320x180 --out '" + test::temporary_folder("synth_bad_codec") + "'", output), 0);
    EXPECT_NE(output.find("--codec must be h264 or mpeg4"), std::string::npos) << output;
}

// Vertices of a part by its node's name.
std::map<std::string, std::vector<Eigen::Vector3d>> vertices_by_part(const SceneData& scene) {
    std::map<std::string, std::vector<Eigen::Vector3d>> parts;
    for (const Part& part : scene.parts) {
        auto& points = parts[scene.nodes[static_cast<std::size_t>(part.node)].name];
        for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
            const float* p = scene.vertices[static_cast<std::size_t>(part.vertex_offset) + v].position;
            points.emplace_back(p[0], p[1], p[2]);
        }
    }
    return parts;
}

std::map<std::string, std::uint32_t> triangles_by_part(const SceneData& scene) {
    std::map<std::string, std::uint32_t> parts;
    for (const Part& part : scene.parts) parts[scene.nodes[static_cast<std::size_t>(part.node)].name] += part.index_count / 3;
    return parts;
}

// --map-gap: map.glb is a scan of truth/world.glb (textures regraded, vertices moved by
// millimetres, the cups and a box missing).
TEST(SynthMapGap, TheMapIsAScanOfTheWorld) {
    const std::string folder = synthesize("static-walk", 1.0, "320x180", "--map-gap");
    EXPECT_EQ(test::validate_gltf({folder + "/map.glb", folder + "/truth/world.glb"}), 0);
    const SceneData map = load_gltf(folder + "/map.glb"), world = load_gltf(folder + "/truth/world.glb");

    const auto map_triangles = triangles_by_part(map), world_triangles = triangles_by_part(world);
    ASSERT_TRUE(world_triangles.count("cups") && world_triangles.count("boxes"));
    EXPECT_FALSE(map_triangles.count("cups")) << "the cups were not scanned";
    EXPECT_EQ(map_triangles.at("boxes") * 3, world_triangles.at("boxes") * 2) << "one of the three boxes missing";
    EXPECT_EQ(map_triangles.at("table"), world_triangles.at("table"));

    const auto map_vertices = vertices_by_part(map), world_vertices = vertices_by_part(world);
    double sum2 = 0, largest = 0;
    std::size_t n = 0, unmoved = 0;
    for (const auto& [name, points] : map_vertices) {
        ASSERT_EQ(points.size(), world_vertices.at(name).size()) << name;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const double d = (points[i] - world_vertices.at(name)[i]).norm();
            sum2 += d * d, largest = std::max(largest, d), ++n, unmoved += d < 1e-5;
        }
    }
    const double rms_per_axis = std::sqrt(sum2 / n / 3);
    EXPECT_GT(rms_per_axis, 0.0015);
    EXPECT_LT(rms_per_axis, 0.0025);
    EXPECT_LT(largest, 0.012);
    EXPECT_LT(unmoved, n / 100);

    ASSERT_EQ(map.textures.size(), world.textures.size());
    for (std::size_t t = 0; t < map.textures.size(); ++t) {
        ASSERT_EQ(map.textures[t].rgba.size(), world.textures[t].rgba.size());
        // The light of each channel (blurring keeps it) scaled by exposure × white balance.
        double map_light[3] = {0, 0, 0}, world_light[3] = {0, 0, 0};
        for (std::size_t i = 0; i < map.textures[t].rgba.size(); i += 4)
            for (std::size_t c = 0; c < 3; ++c) {
                map_light[c] += srgb_to_linear(map.textures[t].rgba[i + c] / 255.0);
                world_light[c] += srgb_to_linear(world.textures[t].rgba[i + c] / 255.0);
            }
        const double gains[3] = {0.8 * 1.08, 0.8 * 1.0, 0.8 * 0.9};
        for (std::size_t c = 0; c < 3; ++c)
            EXPECT_NEAR(map_light[c] / world_light[c], gains[c], 0.02) << map.textures[t].name << " channel " << c;
    }
    const nlohmann::json gap = read_json_file(folder + "/truth/synth.json", "synth description")["map_gap"];
    EXPECT_EQ(gap["geometry_noise_m"], 0.002);
    EXPECT_EQ(gap["missing"].size(), 3u);
}

}  // namespace
}  // namespace a4d
