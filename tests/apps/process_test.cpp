// `a4d process` end to end on a recording made here: the demo room rendered along a known head
// path into a Tobii Pro Glasses 3 folder (recording.g3 with its calibration, an MP4 scene video,
// gazedata.gz with fixations on known points and a blink). The outputs are checked against the
// truth: the trajectory, every gaze row, the hit points, the fixations, the books.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/core/json_file.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/recordings/csv_rows.hpp"
#include "attention4d/recordings/gzip_lines.hpp"
#include "attention4d/recordings/tobii_writer.hpp"
#include "attention4d/recordings/tum_trajectory.hpp"
#include "attention4d/objects/tag_board_model.hpp"
#include "attention4d/pipeline/synthetic_recording.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

const PinholeIntrinsics kCamera{500, 500, 319.5, 239.5, 0, 640, 480};

Pose truth_at(double t) {
    const Eigen::Vector3d eye(0.8 + 0.25 * t, 1.6, 1.0 + 0.12 * t);
    const Eigen::Vector3d target(2.0 + 0.3 * std::sin(0.8 * t), 1.1, 4.5);
    return look_at(eye, target, {0, -1, 0});
}

// A 0.48 m AprilTag board standing in the room, facing the wearer (an object, tracked by its tags).
const Eigen::Vector3d kBoardCentre(2.2, 1.2, 3.6);

// What the wearer looks at: the poster, the table top, the board.
Eigen::Vector3d fixated_at(double t) {
    if (t < 1.0) return {1.9, 1.4, 5.99};
    if (t < 2.0) return {2.0, 0.76, 3.0};
    return kBoardCentre + Eigen::Vector3d(0.03, -0.02, 0);
}

// The test board at twice its size: tags of 19 cm, big enough in a 640-pixel frame at 2.5 m.
TagBoardModel large_board() { return make_tag_board_model(TagFamily("tag36h11"), 0.48); }

class ProcessCommand : public test::RenderingTest {
protected:
    // Writes the recording; returns its folder.
    std::string make_recording() {
        const std::string folder = test::temporary_folder("synthetic_tobii");
        DrawInstance room;
        room.model = renderer_->add_model(std::make_shared<SceneData>(make_demo_room()));
        const TagBoardModel board = large_board();
        DrawInstance board_instance;
        board_instance.model = renderer_->add_model(board.model);
        board_instance.object_id = 1;
        board_instance.world_from_model.translation() = kBoardCentre;
        write_glb(*board.model, folder + "/board.glb");
        std::string tags;
        for (const auto& [id, pose] : board.layout.board_from_tag) {
            char tag[160];
            std::snprintf(tag, sizeof tag, "%s{\"id\": %d, \"object_from_tag\": [%.9f, %.9f, 0, 0, 0, 0, 1]}", tags.empty() ? "" : ", ", id,
                          pose.translation().x(), pose.translation().y());
            tags += tag;
        }
        char objects[1024];
        std::snprintf(objects, sizeof objects,
                      R"({"objects": [{"name": "board", "model": "board.glb", "category": "object",
                          "pose": {"source": "apriltag", "tag_size": %.9f, "tags": [%s], "max_gap_s": 0.5}}]})",
                      board.layout.tag_size, tags.c_str());
        test::write_text_file(folder + "/objects.json", objects);
        // The same board as an anchor: fixed where it stands, its tags telling the camera's pose.
        std::snprintf(objects, sizeof objects,
                      R"({"objects": [{"name": "board", "model": "board.glb", "category": "object",
                          "pose": {"source": "fixed", "world_from_object": [%.9f, %.9f, %.9f, 0, 0, 0, 1], "tag_size": %.9f, "tags": [%s]}}]})",
                      kBoardCentre.x(), kBoardCentre.y(), kBoardCentre.z(), board.layout.tag_size, tags.c_str());
        test::write_text_file(folder + "/anchored.json", objects);
        cv::VideoWriter video(folder + "/scenevideo.mp4", cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 25.0,
                              cv::Size(640, 480));
        EXPECT_TRUE(video.isOpened());
        for (int i = 0; i < frames_; ++i) {
            RenderView view;
            view.intrinsics = kCamera;
            view.world_from_camera = truth_at(i / 25.0);
            view.colour = true;
            const IdPatch image = renderer_->render_full(view, {room, board_instance});
            cv::Mat rgba(480, 640, CV_8UC4, const_cast<std::uint32_t*>(image.colour.data())), bgr;
            cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
            video.write(bgr);
        }
        video.release();
        // gazedata.gz, imudata.gz and recording.g3 through the writer real-format recordings
        // are made with: the camera is the glasses' frame here. Gaze on the fixated points with a
        // blink; the IMU the head path produces, 200 Hz (y-up map: g = (0, -9.81, 0)).
        TobiiRecordingWriter writer(folder, {kCamera, {}}, Eigen::Isometry3d::Identity());
        for (int i = 0; i < gaze_samples_; ++i) {
            const double t = 0.003 + i / 100.0;
            if (t > 0.5 && t < 0.55) {
                writer.add_gaze(t, std::nullopt);
            } else {
                writer.add_gaze(t, project(kCamera, truth_at(t).inverse() * fixated_at(t)));
            }
        }
        for (int i = 0; i <= 600; ++i) writer.add_imu(imu_on_path(truth_at, i / 200.0, Eigen::Isometry3d::Identity(), {0, -9.81, 0}));
        writer.finish(3.0);
        GzipLines written(folder + "/gazedata.gz");
        for (std::string line; written.next(line);) gaze_lines_ += line + "\n";
        return folder;
    }

    std::string gaze_lines_;         // gazedata.gz as written, for tests that damage it
    const int frames_ = 75;          // 3 s at 25 fps
    const int gaze_samples_ = 299;   // 100 Hz
};

// The true first pose as --initial-pose's argument.
std::string true_start_argument() { return "\"" + tum_pose_text(truth_at(0.0)) + "\""; }

nlohmann::json read_summary(const std::string& out) { return read_json_file(out + "/summary.json", "summary"); }

// Runs a4d process; returns its exit status, its output in `output`.
int run_process(const std::string& arguments, std::string& output) { return test::run_a4d("process " + arguments, output); }

// The paper's baseline on the same recording: ORB + PnP against key frames rendered from the
// map, gaze rays cast with Embree (the board where its tags put it). Everything else — the IMU
// filter, the rows, the books — is the same pipeline's.
TEST_F(ProcessCommand, TheFeatureBaselineTracksTheSameRecording) {
    const std::string recording = make_recording();
    const std::string out = test::temporary_folder("process_features_out");
    std::string output;
    const int status = run_process("--recording '" + recording + "' --map demo --initial-pose " + true_start_argument() +
                                       " --tracking-width 320 --localizer features --no-overlay --objects '" + recording +
                                       "/objects.json' --out '" + out + "'",
                                   output);
    ASSERT_EQ(status, 0) << output;
    EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
    const nlohmann::json summary = read_summary(out);
    EXPECT_EQ(summary["localizer"], "features");
    EXPECT_FALSE(summary.contains("nid_kernel"));
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["gaze_samples"], gaze_samples_);
    const Trajectory trajectory = read_tum(out + "/trajectory.tum");
    std::vector<double> errors;
    for (const StampedPose& p : trajectory) errors.push_back((p.pose.translation() - truth_at(p.time).translation()).norm());
    std::sort(errors.begin(), errors.end());
    const auto share = [](const std::vector<double>& sorted, double q) { return sorted.empty() ? 0.0 : sorted[std::size_t(q * double(sorted.size() - 1))]; };
    std::printf("features: %zu of %d frames tracked, median %.2f mm, 95th percentile %.2f mm, worst %.2f mm from the truth\n",
                trajectory.size(), frames_, 1e3 * share(errors, 0.5), 1e3 * share(errors, 0.95), 1e3 * share(errors, 1.0));
    EXPECT_EQ(trajectory.size(), std::size_t(frames_));
    // The baseline's typical frame is what the comparison is about; its single worst frame moves
    // with any change to the render (14.9, 44.1 and 108 mm in three versions of the engine: a pose
    // that a majority of the matches agree on, 85 % inliers, yet 0.1 m off). Measured with
    // textures filtered in light: median 7.5 mm, 95th percentile 14.3 mm, worst 108 mm (nid:
    // worst 3.5 mm).
    EXPECT_LT(share(errors, 0.5), 0.015);
    EXPECT_LT(share(errors, 0.95), 0.03);
    EXPECT_LT(share(errors, 1.0), 0.15);
    // Every gaze sample a row; the hits near the fixated points.
    CsvRows rows(out + "/gaze_hits.csv");
    const std::size_t time = rows.column("time_s"), state = rows.column("status"), object = rows.column("object");
    const std::size_t wx = rows.column("world_x_m"), wy = rows.column("world_y_m"), wz = rows.column("world_z_m");
    std::vector<std::string> fields;
    int count = 0, hits = 0, on_board = 0;
    std::vector<double> misses;
    while (rows.next(fields)) {
        ++count;
        if (fields[state] != "hit") continue;
        ++hits;
        const double t = rows.number(fields, time);
        on_board += fields[object] == "board";
        const Eigen::Vector3d point(rows.number(fields, wx), rows.number(fields, wy), rows.number(fields, wz));
        misses.push_back((point - fixated_at(t)).norm());
    }
    std::sort(misses.begin(), misses.end());
    std::printf("features gaze: %d rows, %d hits (%d on the board), 95th percentile %.2f mm, worst %.2f mm from the fixated point\n",
                count, hits, on_board, 1e3 * share(misses, 0.95), 1e3 * share(misses, 1.0));
    EXPECT_EQ(count, gaze_samples_);
    EXPECT_EQ(hits, gaze_samples_ - 5);  // all but the blink
    // Measured: worst 50.5 mm, on the worst frame (nid: 1.5 mm on the map, 3.5 mm on the board).
    EXPECT_LT(share(misses, 0.95), 0.025);
    EXPECT_LT(share(misses, 1.0), 0.075);
}

// A rough hint (12 cm and 4° off the truth) and a search around it: the run starts from the
// best-matching pose and tracks as from the true one.
TEST_F(ProcessCommand, ARoughHintIsRefinedByASearch) {
    const std::string recording = make_recording();
    const std::string out = test::temporary_folder("process_hint");
    Pose hint = truth_at(0.0);
    hint.translation() += Eigen::Vector3d(0.07, -0.05, 0.08);
    hint.linear() = hint.linear() * Eigen::AngleAxisd(4.0 * 3.14159265358979323846 / 180, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
    std::string output;
    const int status = run_process("--recording '" + recording + "' --map demo --initial-pose \"" + tum_pose_text(hint) +
                                       "\" --hint-radius 0.15 --hint-angle 5 --tracking-width 320 --no-overlay --out '" + out + "'",
                                   output);
    ASSERT_EQ(status, 0) << output;
    const Trajectory trajectory = read_tum(out + "/trajectory.tum");
    ASSERT_FALSE(trajectory.empty());
    const double first = (trajectory.front().pose.translation() - truth_at(trajectory.front().time).translation()).norm();
    double worst = 0;
    for (const StampedPose& p : trajectory) worst = std::max(worst, (p.pose.translation() - truth_at(p.time).translation()).norm());
    std::printf("from a hint 12.0 cm and 4 deg off: first frame %.2f mm from the truth, %zu frames, worst %.2f mm\n", 1e3 * first,
                trajectory.size(), 1e3 * worst);
    EXPECT_NE(output.find("relocalized the first frame"), std::string::npos) << output;
    EXPECT_EQ(trajectory.size(), std::size_t(frames_));
    EXPECT_LT(worst, 0.01);
}

// No --initial-pose: the board, declared as a fixed object with its tags, anchors the map and
// gives the first frame's pose.
TEST_F(ProcessCommand, AnchorTagsOrTheMapWideSearchGiveTheFirstPose) {
    const std::string recording = make_recording();
    const std::string out = test::temporary_folder("process_anchored");
    std::string output;
    const int status = run_process("--recording '" + recording + "' --map demo --objects '" + recording + "/anchored.json' --tracking-width 320 "
                                   "--no-overlay --out '" + out + "'", output);
    ASSERT_EQ(status, 0) << output;
    const Trajectory trajectory = read_tum(out + "/trajectory.tum");
    ASSERT_FALSE(trajectory.empty());
    double worst = 0;
    for (const StampedPose& p : trajectory) worst = std::max(worst, (p.pose.translation() - truth_at(p.time).translation()).norm());
    std::printf("anchored start: %zu frames tracked from t = %.2f s, worst %.2f mm from the truth\n", trajectory.size(),
                trajectory.front().time, 1e3 * worst);
    EXPECT_EQ(trajectory.size(), std::size_t(frames_));  // located in the first frame
    EXPECT_LT(worst, 0.01);
    // Neither a pose nor anchors: the whole map is searched for the first frame's pose.
    const std::string searched = test::temporary_folder("process_searched");
    output.clear();
    ASSERT_EQ(run_process("--recording '" + recording + "' --map demo --tracking-width 320 --no-overlay --no-report --out '" + searched + "'", output), 0)
        << output;
    const nlohmann::json summary = read_json_file(searched + "/summary.json", "summary");
    EXPECT_EQ(summary["first_pose"]["source"], "map search") << summary.dump(1);
    EXPECT_EQ(summary["first_pose"]["frame"], 0);
    const Trajectory found = read_tum(searched + "/trajectory.tum");
    ASSERT_FALSE(found.empty());
    EXPECT_EQ(found.front().time, trajectory.front().time);
    const Pose& start = found.front().pose;
    const double off_deg = Eigen::AngleAxisd(start.linear().transpose() * truth_at(found.front().time).linear()).angle() * 180 / 3.14159265358979;
    std::printf("searched start: %.2f mm and %.3f deg from the truth\n", 1e3 * (start.translation() - truth_at(found.front().time).translation()).norm(), off_deg);
    EXPECT_LT((start.translation() - truth_at(found.front().time).translation()).norm(), 0.02);
    EXPECT_LT(off_deg, 1.0);
    // ... and with the search off, refused with the reason.
    output.clear();
    EXPECT_NE(run_process("--recording '" + recording + "' --map demo --no-map-search --out '" + out + "'", output), 0);
    EXPECT_NE(output.find("neither --initial-pose nor anchor tags"), std::string::npos) << output;
}

TEST_F(ProcessCommand, ARecordingWithKnownTruthComesOutRight) {
    const std::string recording = make_recording();
    const std::string out = test::temporary_folder("process_out");
    test::write_text_file(recording + "/room_aoi.json", R"({"models": [{"model": "map", "default": "room",
        "nodes": {"poster": "poster", "table": "table"}}]})");
    // Sync-port pulses (and a damaged line) for events.csv.
    test::write_gzip_file(recording + "/eventdata.gz", R"({"type":"syncport","timestamp":0.25,"data":{"direction":"in","value":1}}
{"type":"syncport","timestamp":0.75,"data":{"direction":"in","value":0}}
{"type":"syncport","timestamp":1.0}
{"type":"event","timestamp":2.5,"data":{"tag":"trial, 1"}}
)");
    std::string output;
    const int status = run_process("--recording '" + recording + "' --map demo --initial-pose " + true_start_argument() +
                                       " --tracking-width 320 --map-aoi '" + recording + "/room_aoi.json' --objects '" + recording +
                                       "/objects.json' --out '" + out + "'",
                                   output);
    ASSERT_EQ(status, 0) << output;
    EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;

    // The events as they came, the damaged one named.
    const std::string events = test::read_text_file(out + "/events.csv");
    EXPECT_EQ(events, "time_s,type,name,value,detail\n0.25,syncport,in,1,\n0.75,syncport,in,0,\n2.5,event,\"trial, 1\",,\"{\"\"tag\"\":\"\"trial, 1\"\"}\"\n");
    const nlohmann::json events_summary = read_summary(out);
    EXPECT_EQ(events_summary["events"].get<int>(), 3);
    EXPECT_NE(events_summary["warnings"].dump().find("eventdata.gz:3: a syncport event without"), std::string::npos) << events_summary["warnings"];

    // The head: every frame tracked, within a centimetre of the truth.
    const Trajectory trajectory = read_tum(out + "/trajectory.tum");
    ASSERT_EQ(trajectory.size(), std::size_t(frames_));
    double worst = 0;
    for (const StampedPose& p : trajectory) worst = std::max(worst, (p.pose.translation() - truth_at(p.time).translation()).norm());
    std::printf("trajectory: %zu frames, worst %.2f mm from the truth\n", trajectory.size(), 1e3 * worst);
    EXPECT_LT(worst, 0.01);
    // And at IMU rate, from the filter: between the frames too.
    const Trajectory imu_rate = read_tum(out + "/trajectory_imu.tum");
    double worst_imu = 0;
    for (const StampedPose& p : imu_rate) worst_imu = std::max(worst_imu, (p.pose.translation() - truth_at(p.time).translation()).norm());
    std::printf("IMU-rate trajectory: %zu poses, worst %.2f mm from the truth\n", imu_rate.size(), 1e3 * worst_imu);
    EXPECT_GT(imu_rate.size(), 500u);
    EXPECT_LT(worst_imu, 0.015);  // measured 10.5 mm (the frames: 3.5 mm)

    // Every gaze sample a row: the blink's invalid, the rest hits near the fixated points.
    CsvRows rows(out + "/gaze_hits.csv");
    const std::size_t time = rows.column("time_s"), state = rows.column("status"), wx = rows.column("world_x_m"),
                      wy = rows.column("world_y_m"), wz = rows.column("world_z_m");
    std::vector<std::string> fields;
    const std::size_t object = rows.column("object");
    int count = 0, hits = 0, invalid = 0, no_pose = 0, on_board = 0;
    double worst_point = 0, worst_board = 0;
    while (rows.next(fields)) {
        ++count;
        if (fields[state] == "invalid_gaze") {
            ++invalid;
            continue;
        }
        if (fields[state] == "no_pose") {
            ++no_pose;
            continue;
        }
        // Between tracked frames interpolated; after the last one (2.96 s) the IMU alone.
        EXPECT_EQ(fields[rows.column("pose_source")], rows.number(fields, time) > trajectory.back().time ? "imu_only" : "tracked");
        ASSERT_EQ(fields[state], "hit") << "line " << rows.line_number();
        ++hits;
        const Eigen::Vector3d point(rows.number(fields, wx), rows.number(fields, wy), rows.number(fields, wz));
        const double t = rows.number(fields, time);
        const double error = (point - fixated_at(t)).norm();
        if (t < 2.0) {
            EXPECT_EQ(fields[object], "map") << t;
            worst_point = std::max(worst_point, error);
        } else {
            // On the board, where its tags (seen in the frames) put it.
            EXPECT_EQ(fields[object], "board") << t;
            on_board += fields[object] == "board";
            worst_board = std::max(worst_board, error);
        }
    }
    std::printf("gaze: %d rows, %d hits, %d invalid, %d without a pose; worst hit %.2f mm from the fixated point on the map, "
                "%.2f mm on the tag-tracked board (%d samples)\n",
                count, hits, invalid, no_pose, 1e3 * worst_point, 1e3 * worst_board, on_board);
    EXPECT_EQ(count, gaze_samples_);
    EXPECT_EQ(invalid, 5);
    EXPECT_EQ(no_pose, 0);  // the three samples after the last frame (2.96 s) get IMU-only poses
    EXPECT_LT(worst_point, 0.01);  // measured 1.5 mm
    EXPECT_GT(on_board, 90);
    EXPECT_LT(worst_board, 0.01);  // measured 3.5 mm

    // Three fixations (the blink is filled in), and the books balance.
    CsvRows fixations(out + "/fixations.csv");
    int fixation_count = 0;
    while (fixations.next(fields)) ++fixation_count;
    EXPECT_EQ(fixation_count, 3);
    const nlohmann::json summary = read_summary(out);
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["gaze_samples"], gaze_samples_);
    EXPECT_EQ(summary["tracked_frames"], frames_);
    EXPECT_FALSE(summary["interrupted"].get<bool>());
    // The AOIs: the poster first fixated at once, the table at 1 s, each for about a second.
    CsvRows metrics(out + "/aoi_metrics.csv");
    std::map<std::string, std::vector<std::string>> by_aoi;
    while (metrics.next(fields)) by_aoi[fields[metrics.column("aoi")]] = fields;
    ASSERT_TRUE(by_aoi.count("poster") && by_aoi.count("table") && by_aoi.count("*")) << "AOIs in aoi_metrics.csv";
    EXPECT_NEAR(metrics.number(by_aoi["poster"], metrics.column("time_to_first_fixation_ms")), 3, 1);
    EXPECT_NEAR(metrics.number(by_aoi["table"], metrics.column("time_to_first_fixation_ms")), 1013, 1);
    EXPECT_EQ(metrics.integer(by_aoi["table"], metrics.column("fixation_count")), 1);
    EXPECT_EQ(metrics.integer(by_aoi["poster"], metrics.column("fixation_count")), 1);
    // The last row with aoi "*" is the board's (objects after the map): first fixated at 2 s.
    EXPECT_EQ(by_aoi["*"][metrics.column("object")], "board");
    EXPECT_NEAR(metrics.number(by_aoi["*"], metrics.column("time_to_first_fixation_ms")), 2013, 1);
    EXPECT_NEAR(metrics.number(by_aoi["table"], metrics.column("total_fixation_duration_ms")), 980, 15);
    EXPECT_TRUE(std::ifstream(out + "/attention/map_attention.glb").good());
    // attention.glb: the room and the board in one file, the board where its tags put it.
    const SceneData whole = load_gltf(out + "/attention/attention.glb");
    EXPECT_EQ(whole.triangle_count, make_demo_room().triangle_count + large_board().model->triangle_count);
    Eigen::AlignedBox3d board_box;
    for (const Part& part : whole.parts)
        if (whole.nodes.at(static_cast<std::size_t>(part.node)).name.rfind("board/", 0) == 0)
            board_box.extend(part.bounds.transformed(Eigen::Affine3d(part.model_from_part)));
    EXPECT_LT((board_box.center() - kBoardCentre).norm(), 0.01);
    EXPECT_TRUE(std::ifstream(out + "/profile.json").good());

    // overlay.mp4 as FFmpeg's ffprobe reads it: every frame, at the video's rate.
    const std::string probe = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,avg_frame_rate,width,height "
                              "-of json '" + out + "/overlay.mp4' 2>&1";
    FILE* ffprobe = popen(probe.c_str(), "r");
    ASSERT_NE(ffprobe, nullptr);
    std::string probed;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, ffprobe)) probed += buffer;
    ASSERT_EQ(WEXITSTATUS(pclose(ffprobe)), 0) << "ffprobe (scripts/setup installs ffmpeg): " << probed;
    const nlohmann::json streams = nlohmann::json::parse(probed)["streams"];
    ASSERT_EQ(streams.size(), 1u) << probed;
    EXPECT_EQ(streams[0]["nb_read_frames"], std::to_string(frames_));
    EXPECT_EQ(streams[0]["avg_frame_rate"], "25/1");
    EXPECT_EQ(streams[0]["width"], 640);
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// Damaged gaze input: a malformed line, a sample out of order, gaze running on after the video,
// a last line cut short. Each is named in the warnings; every line still gets its row.
TEST_F(ProcessCommand, DamagedGazeIsNamedAndEveryLineKeepsItsRow) {
    const std::string recording = make_recording();
    std::istringstream in(gaze_lines_);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    lines[99] = R"({"type":"gaze","timestamp":1.003,"data":{"gaze2d":[0.5,)";  // line 100: broken JSON
    const std::string line_150 = lines[149];
    lines[149] = std::regex_replace(line_150, std::regex("\"timestamp\":[0-9.]+"), "\"timestamp\":0.203");  // line 150: back in time
    for (int i = 0; i < 50; ++i) {  // half a second after the video's last frame (2.96 s)
        char line[128];
        std::snprintf(line, sizeof line, R"({"type":"gaze","timestamp":%.6f,"data":{"gaze2d":[0.5,0.5]}})", 3.003 + i / 100.0);
        lines.push_back(line);
    }
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    text += R"({"type":"gaze","timestamp":3.6,"da)";  // cut short
    test::write_gzip_file(recording + "/gazedata.gz", text);
    const std::string out = test::temporary_folder("process_damaged");
    std::string output;
    const int status = run_process("--recording '" + recording + "' --map demo --initial-pose " + true_start_argument() +
                                       " --tracking-width 160 --nid-kernel private-chunks --no-overlay --out '" + out + "'",
                                   output);
    ASSERT_EQ(status, 0) << output;
    EXPECT_NE(output.find("gazedata.gz:100: not a JSON object"), std::string::npos) << output;
    const nlohmann::json summary = read_summary(out);
    EXPECT_EQ(summary["nid_kernel"], "private-chunks") << "the Vulkan kernel, as asked (lavapipe's default is native-cpu)";
    EXPECT_EQ(summary["gaze_samples"].get<int>(), int(lines.size()));
    EXPECT_EQ(summary["gaze_rows"].get<int>(), int(lines.size()));
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["malformed_gaze_lines"].get<int>(), 1);
    EXPECT_EQ(summary["gaze_rows_by_status"]["malformed"].get<int>(), 1);
    EXPECT_EQ(summary["out_of_order_gaze_samples"].get<int>(), 1);
    EXPECT_EQ(summary["gaze_samples_after_video"].get<int>(), 50 + 3);  // the 50 added, and the recording's own last 3 (2.97–2.99 s)
    std::string warnings;
    for (const auto& w : summary["warnings"]) warnings += w.get<std::string>() + "\n";
    EXPECT_NE(warnings.find("gazedata.gz:150: gaze time 0.203"), std::string::npos) << warnings;
    EXPECT_NE(warnings.find("after the scene video's last frame at 2.960 s: " + std::to_string(summary["gaze_samples_after_video_without_pose"].get<int>()) +
                            " of the 53 samples after it have no pose"),
              std::string::npos)
        << warnings;
    EXPECT_NE(warnings.find("ends inside a line"), std::string::npos) << warnings;
    // The rows: the malformed one at line 100's place, the late ones without a pose.
    CsvRows rows(out + "/gaze_hits.csv");
    const std::size_t status_column = rows.column("status"), time_column = rows.column("time_s");
    std::vector<std::string> fields;
    std::map<std::string, int> late;
    int row = 0;
    while (rows.next(fields)) {
        ++row;
        if (row == 100) {
            EXPECT_EQ(fields[status_column], "malformed");
        }
        if (rows.number(fields, time_column) > 3.25) ++late[fields[status_column]];
        if (rows.number(fields, time_column) > 2.96 && fields[status_column] == "no_pose") ++late["after the last frame"];
    }
    EXPECT_EQ(row, int(lines.size()));
    EXPECT_EQ(late["no_pose"], 50 - 25);
    // The count the warning gives is the rows': every sample after the last frame without a pose.
    EXPECT_EQ(late["after the last frame"], summary["gaze_samples_after_video_without_pose"].get<int>());
    EXPECT_GT(late["after the last frame"], 0);
}

// Input that cannot be processed stops the run with the file's name and exit status 1.
TEST_F(ProcessCommand, UnreadableVideoAndMissingGazeAreNamed) {
    const std::string recording = make_recording();
    const std::string out = test::temporary_folder("process_unreadable");
    const std::string arguments = "--recording '" + recording + "' --map demo --initial-pose " + true_start_argument() + " --out '" + out + "'";
    test::write_text_file(recording + "/scenevideo.mp4", "this is not a video");
    std::string output;
    EXPECT_EQ(run_process(arguments, output), 1) << output;
    EXPECT_NE(output.find("scenevideo.mp4"), std::string::npos) << output;
    std::filesystem::remove(recording + "/gazedata.gz");
    output.clear();
    EXPECT_EQ(run_process(arguments, output), 1) << output;
    EXPECT_NE(output.find("gazedata.gz"), std::string::npos) << output;
}

// Ctrl-C (SIGINT) while frames are tracked: exit status 3, and what was written is whole — a row
// for every sample read, none after the stop, the trajectory of the frames tracked so far.
TEST_F(ProcessCommand, CtrlCEndsCleanlyWithConsistentOutputs) {
    const std::string recording = make_recording();
    const std::string out = test::temporary_folder("process_interrupted");
    // The signal goes when the progress line of frame 26 (of 75) is in the log: mid-run however
    // fast the machine (a fixed sleep let a faster run finish first).
    const std::string log_path = out + ".log";
    const std::string command = "A4D_VALIDATION=1 '" A4D_CLI "' process --recording '" + recording + "' --map demo --initial-pose " +
                                true_start_argument() + " --out '" + out + "' > '" + log_path + "' 2>&1 & child=$!; " +
                                "while kill -0 $child 2>/dev/null && ! grep -q '^frames: 26/' '" + log_path + "'; do sleep 0.02; done; " +
                                "kill -INT $child; wait $child";
    const int status = std::system(command.c_str());  // sh runs it
    std::ifstream log_file(log_path);
    const std::string log((std::istreambuf_iterator<char>(log_file)), std::istreambuf_iterator<char>());
    ASSERT_EQ(WEXITSTATUS(status), 3) << log;
    const nlohmann::json summary = read_summary(out);
    EXPECT_TRUE(summary["interrupted"].get<bool>());
    EXPECT_TRUE(summary["accounted"].get<bool>());
    const double stopped_at = summary["stopped_at_s"].get<double>();
    EXPECT_LT(stopped_at, 2.96) << "the run ended before the signal: make the recording longer";
    CsvRows rows(out + "/gaze_hits.csv");
    const std::size_t time_column = rows.column("time_s");
    std::vector<std::string> fields;
    int count = 0;
    while (rows.next(fields)) {
        ++count;
        EXPECT_LE(rows.number(fields, time_column), stopped_at);
    }
    EXPECT_EQ(count, summary["gaze_samples"].get<int>());
    EXPECT_EQ(read_tum(out + "/trajectory.tum").size(), summary["tracked_frames"].get<std::size_t>());
    EXPECT_FALSE(std::filesystem::exists(out + "/overlay.mp4"));
    std::printf("interrupted at %.2f s: %d rows, %zu frames tracked\n", stopped_at, count, summary["tracked_frames"].get<std::size_t>());
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// A table as its lines split at commas (tracking.csv and these gaze rows have no quoted fields).
// Fails the test unless it is whole: ends with a newline, every row as wide as the header.
std::vector<std::vector<std::string>> whole_table(const std::string& path) {
    const std::string text = test::read_text_file(path);
    std::vector<std::vector<std::string>> lines;
    EXPECT_TRUE(!text.empty() && text.back() == '\n') << path << ": does not end at a whole row";
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> fields;
        std::istringstream split(line + ",");
        for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
        if (!lines.empty()) {
            EXPECT_EQ(fields.size(), lines.front().size()) << path << ": a row of another width: " << line;
        }
        lines.push_back(std::move(fields));
    }
    return lines;
}

std::size_t column_of(const std::vector<std::vector<std::string>>& table, const std::string& name) {
    const auto& header = table.at(0);
    const auto found = std::find(header.begin(), header.end(), name);
    EXPECT_NE(found, header.end()) << name;
    return static_cast<std::size_t>(found - header.begin());
}

// The outputs of a run that was stopped and resumed against those of a run that never was: every
// frame once, in order, with the same status and pose (a resumed run restores the tracker's key
// frame and replays the filter, so it goes on as the uninterrupted run did, to rounding); a row
// for every gaze sample with the same status and hit point.
void expect_same_run(const std::string& out, const std::string& reference, int frames, int samples) {
    const nlohmann::json summary = read_summary(out);
    EXPECT_EQ(summary["state"], "finished");
    EXPECT_TRUE(summary["accounted"].get<bool>());
    EXPECT_EQ(summary["gaze_rows"].get<int>(), samples);
    const auto tracking = whole_table(out + "/tracking.csv"), expected_tracking = whole_table(reference + "/tracking.csv");
    ASSERT_EQ(tracking.size(), std::size_t(frames) + 1);
    ASSERT_EQ(expected_tracking.size(), tracking.size());
    const std::size_t frame = column_of(tracking, "frame"), status = column_of(tracking, "status"), tx = column_of(tracking, "tx");
    double worst = 0;
    for (int i = 1; i <= frames; ++i) {
        EXPECT_EQ(tracking[i][frame], std::to_string(i - 1));
        EXPECT_EQ(tracking[i][status], expected_tracking[i][status]) << "frame " << i - 1;
        if (tracking[i][status] != "tracked") continue;
        for (std::size_t c = tx; c < tx + 7; ++c) worst = std::max(worst, std::abs(std::stod(tracking[i][c]) - std::stod(expected_tracking[i][c])));
    }
    EXPECT_LT(worst, 1e-9) << "the resumed run's poses left the uninterrupted run's";
    const auto rows = whole_table(out + "/gaze_hits.csv"), expected_rows = whole_table(reference + "/gaze_hits.csv");
    ASSERT_EQ(rows.size(), std::size_t(samples) + 1);
    ASSERT_EQ(expected_rows.size(), rows.size());
    const std::size_t row_status = column_of(rows, "status"), wx = column_of(rows, "world_x_m");
    double worst_hit = 0;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        EXPECT_EQ(rows[i][0], expected_rows[i][0]) << "row " << i;  // time_s
        EXPECT_EQ(rows[i][row_status], expected_rows[i][row_status]) << "row " << i;
        if (rows[i][row_status] != "hit") continue;
        for (std::size_t c = wx; c < wx + 3; ++c) worst_hit = std::max(worst_hit, std::abs(std::stod(rows[i][c]) - std::stod(expected_rows[i][c])));
    }
    EXPECT_LT(worst_hit, 1e-9);
    std::printf("  resumed: %d frames, %d rows; poses within %.1e m, hits within %.1e m of the uninterrupted run\n", frames, samples, worst,
                worst_hit);
}

// Failures part-way — a device allocation refused, the device lost at a submission, the disk
// full under tracking.csv or gaze_hits.csv (injected: A4D_FAULT_INJECTION), and a real SIGKILL —
// each end the run with its error named and the validation layer silent; summary.json says the
// run failed and where; the tables hold whole rows, as many as summary.json says; and --resume
// finishes the run as if nothing had happened. An undecodable frame does not stop a run at all.
TEST_F(ProcessCommand, FailuresPartWayLoseNothingAndResumeFinishesTheRun) {
    const std::string recording = make_recording();
    const std::string arguments = "process --recording '" + recording + "' --map demo --objects '" + recording + "/objects.json' --initial-pose " +
                                  true_start_argument() + " --tracking-width 160 --no-overlay --out ";
    // The uninterrupted run, counting how often each fault site is reached.
    const std::string reference = test::temporary_folder("process_reference");
    std::string output;
    ASSERT_EQ(test::run_a4d(arguments + "'" + reference + "'", output, "A4D_FAULT_INJECTION=report"), 0) << output;
    std::smatch counted;
    ASSERT_TRUE(std::regex_search(output, counted, std::regex("\\[fault injection\\] allocation=([0-9]+) submit=([0-9]+) frame=([0-9]+)")))
        << output;
    const long allocations = std::stol(counted[1]), submissions = std::stol(counted[2]);
    EXPECT_EQ(std::stol(counted[3]), frames_);
    ASSERT_TRUE(read_summary(reference)["accounted"].get<bool>());

    struct Fault {
        std::string plan, stage, error;
    };
    // Half-way through the run's allocations and submissions lands among the frames (each frame
    // renders a key frame now and then and submits its NID evaluations).
    std::vector<Fault> faults{
        {"allocation=" + std::to_string(allocations / 2), "frames", "failed: VK_ERROR_OUT_OF_DEVICE_MEMORY"},
        {"submit=" + std::to_string(submissions / 2), "frames", "vkQueueSubmit2 (injected by A4D_FAULT_INJECTION) failed: VK_ERROR_DEVICE_LOST"},
        {"disk_full=gaze_hits.csv:9000", "gaze", "gaze_hits.csv: the disk refused a write (No space left on device)"},
        {"disk_full=tracking.csv:9000", "frames", "tracking.csv: the disk refused a write (No space left on device)"},
    };
    for (const Fault& fault : faults) {
        SCOPED_TRACE(fault.plan);
        const std::string out = test::temporary_folder("process_fault");
        output.clear();
        EXPECT_EQ(test::run_a4d(arguments + "'" + out + "'", output, "A4D_FAULT_INJECTION=" + fault.plan), 1) << output;
        EXPECT_NE(output.find(fault.error), std::string::npos) << output;
        EXPECT_NE(output.find("[validation] 0 errors, 0 warnings"), std::string::npos) << output;
        const nlohmann::json summary = read_summary(out);
        EXPECT_EQ(summary["state"], "failed");
        EXPECT_TRUE(summary["interrupted"].get<bool>());
        EXPECT_NE(summary["error"].get<std::string>().find(fault.error), std::string::npos);
        EXPECT_EQ(summary["stopped_in"], fault.stage);
        EXPECT_FALSE(summary["accounted"].get<bool>());
        const auto tracking = whole_table(out + "/tracking.csv");
        EXPECT_EQ(tracking.size() - 1, summary["frames"].get<std::size_t>());
        for (std::size_t i = 1; i < tracking.size(); ++i) EXPECT_EQ(tracking[i][0], std::to_string(i - 1));
        if (fault.stage == "gaze") {
            // The rows that made it are the uninterrupted run's first ones, whole.
            const auto rows = whole_table(out + "/gaze_hits.csv"), expected = whole_table(reference + "/gaze_hits.csv");
            EXPECT_EQ(rows.size() - 1, summary["gaze_rows"].get<std::size_t>());
            EXPECT_GT(rows.size(), 1u);
            EXPECT_LT(rows.size(), expected.size());
            for (std::size_t i = 0; i < rows.size() && i < expected.size(); ++i) EXPECT_EQ(rows[i], expected[i]) << "row " << i;
        } else {
            EXPECT_LT(tracking.size() - 1, std::size_t(frames_)) << "the fault came after the frames";
            EXPECT_FALSE(std::filesystem::exists(out + "/gaze_hits.csv"));
        }
        std::printf("%s: stopped in %s after %zu frames, %d gaze rows on disk\n", fault.plan.c_str(), summary["stopped_in"].get<std::string>().c_str(),
                    tracking.size() - 1, summary["gaze_rows"].get<int>());
        output.clear();
        ASSERT_EQ(test::run_a4d(arguments + "'" + out + "' --resume", output), 0) << output;
        EXPECT_NE(output.find("resuming: " + std::to_string(tracking.size() - 1) + " frames done before"), std::string::npos) << output;
        expect_same_run(out, reference, frames_, gaze_samples_);
    }

    {
        SCOPED_TRACE("SIGKILL");
        const std::string out = test::temporary_folder("process_killed");
        // Killed outright once 30 frames are on disk: no handler runs, summary.json still says
        // "running", tracking.csv may end in a part row.
        const int status = test::run_a4d_killed_when(arguments + "'" + out + "'", out + "/tracking.csv", 31, out + ".log");
        ASSERT_TRUE(WIFEXITED(status));
        ASSERT_EQ(WEXITSTATUS(status), 128 + SIGKILL) << test::read_text_file(out + ".log");
        EXPECT_EQ(read_summary(out)["state"], "running");
        output.clear();
        ASSERT_EQ(test::run_a4d(arguments + "'" + out + "' --resume", output), 0) << output;
        EXPECT_NE(output.find("resuming: "), std::string::npos) << output;
        expect_same_run(out, reference, frames_, gaze_samples_);
    }

    {
        SCOPED_TRACE("an undecodable frame");
        const std::string out = test::temporary_folder("process_bad_frame");
        output.clear();
        ASSERT_EQ(test::run_a4d(arguments + "'" + out + "'", output, "A4D_FAULT_INJECTION=frame=30"), 0) << output;
        EXPECT_NE(output.find("scenevideo.mp4: frame 29 (1.160000 s) could not be decoded"), std::string::npos) << output;
        const nlohmann::json summary = read_summary(out);
        EXPECT_EQ(summary["state"], "finished");
        EXPECT_TRUE(summary["accounted"].get<bool>());
        EXPECT_EQ(summary["gaze_rows"].get<int>(), gaze_samples_);
        EXPECT_EQ(summary["tracked_frames"].get<int>(), frames_ - 1);
        const auto tracking = whole_table(out + "/tracking.csv");
        ASSERT_EQ(tracking.size(), std::size_t(frames_) + 1);
        EXPECT_EQ(tracking[30][column_of(tracking, "status")], "undecodable");
        // Its gaze is posed from the frames either side, 80 ms apart, with the IMU's motion between
        // them (the recording has an IMU).
        const auto rows = whole_table(out + "/gaze_hits.csv");
        int near_it = 0, bridged = 0;
        for (std::size_t i = 1; i < rows.size(); ++i) {
            const double t = std::stod(rows[i][0]);
            if (t < 1.12 || t > 1.20) continue;
            ++near_it;
            const std::string source = rows[i][column_of(rows, "pose_source")];
            EXPECT_TRUE(source == "imu_bridged" || source == "tracked") << t << ": " << source;  // tracked: at a tracked frame's own time
            bridged += source == "imu_bridged";
        }
        EXPECT_GE(near_it, 7);
        EXPECT_GE(bridged, 6);
    }
}

}  // namespace
}  // namespace a4d
