// Objects in the world over time: pose tracks (interpolation, gaps, smoothing), pose streams and
// objects files (and their errors), tag boards tracked through rendered frames, and gaze on a
// moving object answered with the object where it was at the gaze sample's own time.
#include <cmath>
#include <fstream>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/objects/object_scene.hpp"
#include "attention4d/objects/tag_board_model.hpp"
#include "attention4d/objects/tag_detector.hpp"
#include "rendered_grey.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

Eigen::Isometry3d translation(double x, double y, double z) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, z);
    return pose;
}

TEST(PoseTracks, InterpolateInsideNeverAcrossGapsNeverBeyond) {
    PoseTrack track(0.25);
    // A turn about y and a straight line, sampled at 10 Hz, added out of order, then a gap.
    for (int i : {3, 0, 2, 1, 4, 9, 10}) {
        Eigen::Isometry3d pose = translation(0.1 * i, 0, 2);
        pose.linear() = Eigen::AngleAxisd(2 * kDegree * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
        track.add(0.1 * i, pose);
    }
    const auto mid = track.at(0.25);
    ASSERT_TRUE(mid.has_value());
    EXPECT_NEAR((mid->translation() - Eigen::Vector3d(0.25, 0, 2)).norm(), 0, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(mid->linear()).angle(), 5 * kDegree, 1e-12);
    EXPECT_TRUE(track.at(0.4).has_value());
    EXPECT_FALSE(track.at(0.6).has_value()) << "0.4 s to 0.9 s is a gap longer than 0.25 s";
    // Half a gap beyond the ends the end samples hold; further out there is no pose.
    EXPECT_NEAR(track.at(1.1)->translation().x(), 1.0, 1e-12);
    EXPECT_NEAR(track.at(-0.1)->translation().x(), 0.0, 1e-12);
    EXPECT_FALSE(track.at(-0.13).has_value());
    EXPECT_FALSE(track.at(1.13).has_value());
    track.add(0.2, translation(5, 5, 5));  // replaces the sample at 0.2 s
    EXPECT_EQ(track.size(), 7u);
    EXPECT_NEAR(track.at(0.2)->translation().x(), 5, 1e-12);
}

// Tags not decoded for a while (cut by the image's edge, blurred): the object is carried on at
// the velocity of its last sightings, forward after them and backward before the next, for the
// horizon; beyond it the object is absent. Each pose says how it was had.
TEST(PoseTracks, UnseenObjectsAreCarriedOnWithinTheHorizonThenAbsent) {
    PoseTrack track(0.1, 0.4);
    // 0–1 s at 30 Hz: 0.5 m/s along x turning 20°/s about y; then unseen until 2 s; then 2–2.5 s
    // moving 0.3 m/s along z.
    const auto first = [](double t) {
        Eigen::Isometry3d pose = translation(0.5 * t, 0, 2);
        pose.linear() = Eigen::AngleAxisd(20 * kDegree * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
        return pose;
    };
    const auto second = [](double t) { return translation(1, 0, 2 + 0.3 * (t - 2)); };
    for (int i = 0; i <= 30; ++i) track.add(i / 30.0, first(i / 30.0));
    for (int i = 0; i <= 15; ++i) track.add(2 + i / 30.0, second(2 + i / 30.0));
    EXPECT_EQ(track.sample_at(10 / 30.0)->origin, PoseOrigin::measured);
    EXPECT_EQ(track.sample_at(0.51)->origin, PoseOrigin::interpolated);
    // 0.3 s after the last sighting (shorter than the horizon): predicted, on the true path.
    for (const double t : {1.2, 1.39}) {
        const auto ahead = track.sample_at(t);
        ASSERT_TRUE(ahead.has_value()) << t;
        EXPECT_EQ(ahead->origin, PoseOrigin::predicted);
        EXPECT_NEAR((ahead->world_from_object.translation() - first(t).translation()).norm(), 0, 1e-9) << t;
        EXPECT_NEAR(Eigen::AngleAxisd(ahead->world_from_object.linear().transpose() * first(t).linear()).angle(), 0, 1e-9) << t;
    }
    // Before the next sighting, backward from it.
    const auto before = track.sample_at(1.7);
    ASSERT_TRUE(before.has_value());
    EXPECT_EQ(before->origin, PoseOrigin::predicted);
    EXPECT_NEAR((before->world_from_object.translation() - second(1.7).translation()).norm(), 0, 1e-9);
    // Further than the horizon from any sighting: absent.
    EXPECT_FALSE(track.sample_at(1.45).has_value()) << "0.45 s after the last sighting, 0.55 s before the next";
    EXPECT_FALSE(track.at(1.45).has_value());
    EXPECT_EQ(track.sample_at(2.5 + 0.35)->origin, PoseOrigin::predicted);
    EXPECT_FALSE(track.sample_at(2.5 + 0.45).has_value());
    EXPECT_FALSE(track.sample_at(-0.45).has_value());
    // A lone sighting has no velocity: held for the horizon.
    PoseTrack once(0.1, 0.4);
    once.add(5, translation(1, 2, 3));
    EXPECT_EQ(once.sample_at(5.3)->origin, PoseOrigin::held);
    EXPECT_NEAR((once.at(5.3)->translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-12);
    EXPECT_FALSE(once.at(5.5).has_value());
    // Smoothing keeps the horizon.
    EXPECT_EQ(track.smoothed(0.1).horizon(), 0.4);
}

TEST(PoseTracks, SmoothingRemovesJitterButNotMotion) {
    std::mt19937 rng(3);
    std::normal_distribution<double> jitter(0, 0.002);
    PoseTrack raw(0.2);
    for (int i = 0; i <= 300; ++i) {
        const double t = i / 30.0;
        raw.add(t, translation(0.5 * t + jitter(rng), jitter(rng), 1.5 + jitter(rng)));
    }
    const PoseTrack smooth = raw.smoothed(0.3);
    double raw_error = 0, smooth_error = 0;
    int n = 0;
    for (int i = 10; i <= 290; ++i) {
        const double t = i / 30.0;
        const Eigen::Vector3d truth(0.5 * t, 0, 1.5);
        raw_error += (raw.at(t)->translation() - truth).squaredNorm();
        smooth_error += (smooth.at(t)->translation() - truth).squaredNorm();
        ++n;
    }
    raw_error = std::sqrt(raw_error / n);
    smooth_error = std::sqrt(smooth_error / n);
    std::printf("tag jitter: %.2f mm rms raw, %.2f mm after a 0.3 s window\n", 1e3 * raw_error, 1e3 * smooth_error);
    EXPECT_LT(smooth_error, 0.4 * raw_error);
}

TEST(PoseStreams, WorldAndCameraFrameLinesBecomeWorldTracks) {
    const std::string folder = test::temporary_folder("pose_stream");
    test::write_text_file(folder + "/poses.jsonl",
               "{\"t\": 0.0, \"object\": \"mug\", \"pose\": [1, 0, 2, 0, 0, 0, 1]}\n"
               "\n"
               "{\"t\": 0.1, \"object\": \"mug\", \"pose\": [1.1, 0, 2, 0, 0, 0, 1], \"frame\": \"world\", \"confidence\": 0.5}\n"
               "{\"t\": 0.0, \"object\": \"robot\", \"pose\": [0, 0, 1, 0, 0, 0, 1], \"frame\": \"camera\"}\n"
               "{\"t\": 5.0, \"object\": \"robot\", \"pose\": [0, 0, 1, 0, 0, 0, 1], \"frame\": \"camera\"}\n");
    const auto samples = read_pose_stream(folder + "/poses.jsonl");
    ASSERT_EQ(samples.size(), 4u);
    EXPECT_DOUBLE_EQ(samples[1].confidence, 0.5);
    // The camera sits at x = 3 until t = 1 s and is unknown after.
    const CameraPoseAt camera = [](double t) -> std::optional<Eigen::Isometry3d> {
        if (t > 1) return std::nullopt;
        return translation(3, 0, 0);
    };
    const PoseStreamTracks tracks = pose_stream_tracks(samples, camera);
    EXPECT_EQ(tracks.without_camera_pose, 1u);
    EXPECT_NEAR((tracks.tracks.at("robot").at(0)->translation() - Eigen::Vector3d(3, 0, 1)).norm(), 0, 1e-12);
    EXPECT_NEAR(tracks.tracks.at("mug").at(0.05)->translation().x(), 1.05, 1e-12);

    auto line_error = [&](const std::string& line) {
        test::write_text_file(folder + "/bad.jsonl", "{\"t\": 0, \"object\": \"a\", \"pose\": [0, 0, 0, 0, 0, 0, 1]}\n" + line + "\n");
        return test::error_message([&] { read_pose_stream(folder + "/bad.jsonl"); });
    };
    const std::string at = folder + "/bad.jsonl:2: ";
    EXPECT_EQ(line_error("{oops").find(at + "not a JSON object"), 0u);
    EXPECT_EQ(line_error(R"({"object": "a", "pose": [0,0,0,0,0,0,1]})").find(at + "\"t\""), 0u);
    EXPECT_EQ(line_error(R"({"t": 1, "pose": [0,0,0,0,0,0,1]})").find(at + "\"object\""), 0u);
    EXPECT_EQ(line_error(R"({"t": 1, "object": "a", "pose": [0,0,0]})").find(at + "\"pose\" must be"), 0u);
    EXPECT_EQ(line_error(R"({"t": 1, "object": "a", "pose": [0,0,0,0,0,0,2]})").find(at + "\"pose\": its quaternion has norm 2"), 0u);
    EXPECT_EQ(line_error(R"({"t": 1, "object": "a", "pose": [0,0,0,0,0,0,1], "frame": "map"})").find(at + "\"frame\""), 0u);
    EXPECT_EQ(line_error(R"({"t": 1, "object": "a", "pose": [0,0,0,0,0,0,1], "confidence": 3})").find(at + "\"confidence\""), 0u);
    // A number beyond a double's range (nlohmann's out_of_range, not a parse_error: found by
    // tests/fuzz/fuzz_pose_streams) is refused like any malformed line.
    EXPECT_EQ(line_error(R"({"t": 1e99999, "object": "a", "pose": [0,0,0,0,0,0,1]})").find(at + "not a JSON object"), 0u);
}

TEST(ObjectsFiles, AreReadWithCategoriesAndRefusedWithTheReason) {
    const std::string folder = test::temporary_folder("objects_file");
    write_glb(make_cube(0.1, true), folder + "/cube.glb");
    test::write_text_file(folder + "/objects.json", R"({"objects": [
        {"name": "box", "model": "cube.glb", "pose": {"source": "fixed", "world_from_object": [1, 2, 3, 0, 0, 0, 1]}},
        {"name": "bot", "model": "cube.glb", "category": "robot", "visible": [1, 2],
         "pose": {"source": "stream", "file": "bot.jsonl", "max_gap_s": 0.2}},
        {"name": "tagged", "model": "cube.glb", "category": "human",
         "pose": {"source": "apriltag", "tag_size": 0.05, "tags": [{"id": 4}, {"id": 5, "object_from_tag": [0.1, 0, 0, 0, 0, 0, 1]}],
                  "predict_s": 0.25, "transfer": "linear"}},
        {"name": "cart", "model": "cube.glb", "category": "cart", "pose": {"source": "fixed", "world_from_object": [0, 0, 0, 0, 0, 0, 1]}}]})");
    const auto specs = read_objects_file(folder + "/objects.json");
    ASSERT_EQ(specs.size(), 4u);
    EXPECT_EQ(specs[0].category, 2);  // "object", the default
    EXPECT_EQ(specs[1].category, 4);  // the first label of the user's
    EXPECT_EQ(specs[2].category, 3);
    EXPECT_EQ(specs[3].category, 5);
    EXPECT_EQ(specs[1].pose.stream_file, folder + "/bot.jsonl");
    EXPECT_EQ(specs[1].pose.stream_object, "bot");
    EXPECT_DOUBLE_EQ(specs[1].visible->second, 2);
    EXPECT_EQ(specs[2].pose.tags.size(), 2u);
    EXPECT_NEAR(specs[2].pose.tags[1].object_from_tag.translation().x(), 0.1, 1e-15);
    EXPECT_EQ(specs[2].pose.predict_s, 0.25);
    EXPECT_EQ(specs[2].pose.transfer, TransferCurve::linear);
    EXPECT_EQ(specs[0].pose.transfer, TransferCurve::srgb);  // the default: 8-bit video is sRGB

    auto file_error = [&](const std::string& objects) {
        test::write_text_file(folder + "/bad.json", "{\"objects\": [" + objects + "]}");
        return test::error_message([&] { read_objects_file(folder + "/bad.json"); });
    };
    const std::string fixed = R"("pose": {"source": "fixed", "world_from_object": [0, 0, 0, 0, 0, 0, 1]})";
    EXPECT_NE(file_error(R"({"model": "cube.glb", )" + fixed + "}").find("\"name\" is missing"), std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "none.glb", )" + fixed + "}").find("none.glb does not exist"), std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb", "colour": 1, )" + fixed + "}").find("unknown key \"colour\""),
              std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb", )" + fixed + R"(}, {"name": "a", "model": "cube.glb", )" + fixed + "}")
                  .find("used twice"),
              std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb", "pose": {"source": "gps"}})").find("unknown pose source \"gps\""),
              std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb", "pose": {"source": "apriltag", "tag_size": 0.05}})").find("\"tags\""),
              std::string::npos);
    const std::string tagged = R"({"name": "a", "model": "cube.glb", "pose": {"source": "apriltag", "tag_size": 0.05, "tags": [{"id": 1}], )";
    EXPECT_NE(file_error(tagged + R"("transfer": "gamma"}})").find("unknown transfer curve \"gamma\" (known: srgb, linear)"), std::string::npos);
    EXPECT_NE(file_error(tagged + R"("predict_s": -1}})").find("\"predict_s\""), std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb", "visible": [3, 1], )" + fixed + "}").find("\"visible\""),
              std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb"})").find("('a'): \"pose\""), std::string::npos);
    EXPECT_NE(file_error(R"({"name": "a", "model": "cube.glb", "visible": [2E14211, 3], )" + fixed + "}").find("not valid JSON"),
              std::string::npos);  // found by tests/fuzz/fuzz_objects_file
}

using ObjectsInTheScene = test::RenderingTest;

// An objects-file entry for a tag-tracked board: its frame is the board's own, its tags where the
// board's layout puts them.
std::string board_entry(const std::string& name, const TagBoardModel& board) {
    std::string tags;
    for (const auto& [id, pose] : board.layout.board_from_tag) {
        const Eigen::Vector3d t = pose.translation();
        tags += std::string(tags.empty() ? "" : ", ") + "{\"id\": " + std::to_string(id) + ", \"object_from_tag\": [" +
                std::to_string(t.x()) + ", " + std::to_string(t.y()) + ", " + std::to_string(t.z()) + ", 0, 0, 0, 1]}";
    }
    return R"({"name": ")" + name + R"(", "model": ")" + name + R"(.glb", "pose": {"source": "apriltag", "tag_size": )" +
           std::to_string(board.layout.tag_size) + ", \"tags\": [" + tags + "]}}";
}

// A board on a moving object, seen by a moving camera in rendered frames at 10 Hz: the track of
// its poses follows the truth within 2 mm; its tags, large in the frame, are searched for at half
// size after the first frame and found with the whole image's corners.
TEST_F(ObjectsInTheScene, ATagTrackedObjectFollowsItsBoardThroughFrames) {
    const std::string folder = test::temporary_folder("tag_tracked");
    const TagFamily family("tag36h11");
    const TagBoardModel board = make_tag_board_model(family);
    write_glb(*board.model, folder + "/board.glb");
    test::write_text_file(folder + "/objects.json", R"({"objects": [)" + board_entry("board", board) + "]}");
    const auto specs = read_objects_file(folder + "/objects.json");
    const ModelHandle map = renderer_->add_model(std::make_shared<SceneData>(make_textured_quad(0.01, 4)));  // a speck of map far away
    ObjectScene scene(*renderer_, map);
    const std::uint32_t id = scene.add(specs[0]);
    const CalibratedCamera camera{{900, 900, 639.5, 359.5, 0, 1280, 720}, {}};
    auto truth_at = [](double t) {
        Eigen::Isometry3d pose = translation(-0.2 + 0.2 * t, 0.05 * std::sin(t), 1.4 + 0.1 * t);
        pose.linear() = Eigen::AngleAxisd((10 + 10 * t) * kDegree, Eigen::Vector3d::UnitY()).toRotationMatrix();
        return pose;
    };
    for (int frame = 0; frame < 20; ++frame) {
        const double t = 0.1 * frame;
        const Eigen::Isometry3d world_from_camera = translation(0.05 * t, -0.02 * t, 0);
        DrawList draws(1);
        draws[0].model = scene.objects()[0].model;
        draws[0].world_from_model = truth_at(t);
        RenderView view;
        view.intrinsics = camera.intrinsics;
        view.world_from_camera = world_from_camera;
        view.colour = true;
        const cv::Mat grey = test::grey_image(renderer_->render_full(view, draws));
        EXPECT_EQ(scene.observe_frame(t, grey, world_from_camera, camera), 1) << "frame " << frame;
        // From the second frame on the tags are large enough for quads on a half-size image: the
        // corners (refined on the whole image) are the whole image's detection's all the same.
        const std::vector<TagDetection> full = TagDetector().detect(grey);
        ASSERT_EQ(full.size(), 4u);
        double shortest = 1e9, worst_px = 0;
        for (std::size_t k = 0; k < 4; ++k) {
            const TagDetection& seen = scene.tag_observations()[scene.tag_observations().size() - 4 + k].detection;
            EXPECT_EQ(seen.id, full[k].id);
            for (std::size_t c = 0; c < 4; ++c) {
                worst_px = std::max(worst_px, (seen.corners[c] - full[k].corners[c]).norm());
                shortest = std::min(shortest, (full[k].corners[c] - full[k].corners[(c + 1) % 4]).norm());
            }
        }
        EXPECT_GE(shortest, ObjectScene::kDecimatingEdgePx) << "frame " << frame << ": the half-size search is not exercised";
        EXPECT_LT(worst_px, 0.01) << "frame " << frame;
    }
    double worst_mm = 0, worst_deg = 0;
    for (double t = 0.0; t <= 1.9; t += 0.05) {
        const auto pose = scene.pose_at(*scene.find(id), t);
        ASSERT_TRUE(pose.has_value()) << t;
        // Between frames the object moves on a curve, the track on a chord: compare at frames.
        if (std::abs(t * 10 - std::round(t * 10)) > 1e-6) continue;
        worst_mm = std::max(worst_mm, 1e3 * (pose->translation() - truth_at(t).translation()).norm());
        worst_deg = std::max(worst_deg, Eigen::AngleAxisd(pose->linear().transpose() * truth_at(t).linear()).angle() / kDegree);
    }
    std::printf("tag-tracked board over 20 frames: worst %.2f mm, %.3f deg\n", worst_mm, worst_deg);
    EXPECT_LT(worst_mm, 2.0);
    EXPECT_LT(worst_deg, 0.5);
    // After the last frame (1.9 s) the board is carried on at its velocity for predict_s (0.4 s
    // by default), on its true path within what the tag jitter leaves of the velocity.
    const auto carried = scene.located_at(*scene.find(id), 2.1);
    ASSERT_TRUE(carried.has_value()) << "carried on after the last frame";
    EXPECT_EQ(carried->origin, PoseOrigin::predicted);
    EXPECT_LT((carried->world_from_object.translation() - truth_at(2.1).translation()).norm(), 0.01);
    EXPECT_EQ(scene.located_at(*scene.find(id), 1.0)->origin, PoseOrigin::measured);
    EXPECT_EQ(scene.located_at(*scene.find(id), 1.05)->origin, PoseOrigin::interpolated);
    EXPECT_FALSE(scene.pose_at(*scene.find(id), 2.5).has_value()) << "no pose long after the last frame";
    // Every tag seen in every frame, with its corners and own pose.
    ASSERT_EQ(scene.tag_observations().size(), 20u * 4u);
    for (const TagObservation& seen : scene.tag_observations()) {
        EXPECT_EQ(seen.object_id, id);
        EXPECT_LT(seen.reprojection_rms_px, 0.5);
        const Eigen::Isometry3d world_from_camera = translation(0.05 * seen.time, -0.02 * seen.time, 0);
        const Eigen::Isometry3d truth_tag = world_from_camera.inverse() * truth_at(seen.time) * board.layout.board_from_tag.at(seen.detection.id);
        EXPECT_LT((seen.camera_from_tag.translation() - truth_tag.translation()).norm(), 0.01) << seen.time << " tag " << seen.detection.id;
    }
}

// Two boards: the first in view throughout, searched in a window around its tags between
// whole-image searches; the second comes into view at frame 3 on the image's other side, outside
// that window, and is found within kWholeImageEvery frames, with every frame after.
TEST_F(ObjectsInTheScene, ABoardComingIntoViewAwayFromTheOthersIsFoundWithinTheWholeImageInterval) {
    const std::string folder = test::temporary_folder("second_board");
    const TagFamily family("tag36h11");
    const TagBoardModel left = make_tag_board_model(family), right = make_tag_board_model(family, 0.24, 4);
    write_glb(*left.model, folder + "/left.glb");
    write_glb(*right.model, folder + "/right.glb");
    test::write_text_file(folder + "/objects.json", R"({"objects": [)" + board_entry("left", left) + ", " + board_entry("right", right) + "]}");
    const auto specs = read_objects_file(folder + "/objects.json");
    const ModelHandle map = renderer_->add_model(std::make_shared<SceneData>(make_textured_quad(0.01, 4)));
    ObjectScene scene(*renderer_, map);
    const std::uint32_t left_id = scene.add(specs[0]), right_id = scene.add(specs[1]);
    const CalibratedCamera camera{{900, 900, 639.5, 359.5, 0, 1280, 720}, {}};
    // 1.6 m ahead: the left board spans x ≈ 375…510 px, the window around it ends near 700 px;
    // the right one spans ≈ 770…905 px.
    const Eigen::Isometry3d left_pose = translation(-0.35, 0, 1.6), right_pose = translation(0.35, 0, 1.6);
    constexpr int kAppears = 3;
    int first_seen = -1;
    for (int frame = 0; frame < kAppears + ObjectScene::kWholeImageEvery + 2; ++frame) {
        const double t = 0.04 * frame;
        DrawList draws(1);
        draws[0].model = scene.objects()[0].model;
        draws[0].world_from_model = left_pose;
        if (frame >= kAppears) {
            draws.push_back(draws[0]);
            draws[1].model = scene.objects()[1].model;
            draws[1].world_from_model = right_pose;
        }
        RenderView view;
        view.intrinsics = camera.intrinsics;
        view.colour = true;
        const cv::Mat grey = test::grey_image(renderer_->render_full(view, draws));
        const std::size_t before = scene.tag_observations().size();
        const int seen = scene.observe_frame(t, grey, Eigen::Isometry3d::Identity(), camera);
        bool right_seen = false;
        for (std::size_t k = before; k < scene.tag_observations().size(); ++k) right_seen |= scene.tag_observations()[k].object_id == right_id;
        EXPECT_TRUE(scene.located_at(*scene.find(left_id), t).has_value()) << "frame " << frame;
        if (right_seen && first_seen < 0) first_seen = frame;
        if (first_seen >= 0) {
            EXPECT_TRUE(right_seen) << "frame " << frame << ": seen since frame " << first_seen;
        }
        EXPECT_EQ(seen, right_seen ? 2 : 1) << "frame " << frame;
    }
    std::printf("the second board, in view from frame %d, was first found in frame %d\n", kAppears, first_seen);
    EXPECT_GT(first_seen, kAppears) << "the frames after the first are searched in the window around the left board";
    EXPECT_LT(first_seen, kAppears + ObjectScene::kWholeImageEvery);
    const auto right_at = scene.pose_at(*scene.find(right_id), 0.04 * (kAppears + ObjectScene::kWholeImageEvery + 1));
    ASSERT_TRUE(right_at.has_value());
    EXPECT_LT((right_at->translation() - right_pose.translation()).norm(), 0.01);
}

// A cube crossing the view at 1 m/s, its pose streamed at 10 Hz (the frame rate); gaze at 100 Hz
// follows its centre. Looked up with the scene as it is at each sample's time, every sample hits
// the cube exactly where the ray through its centre meets the front face; with the scene of the
// latest frame, gaze lands up to 10 cm away (the cube moved on) and misses it at times.
TEST_F(ObjectsInTheScene, GazeOnAMovingObjectUsesItsPoseAtTheSampleTime) {
    const std::string folder = test::temporary_folder("moving_object");
    write_glb(make_cube(0.05, true), folder + "/cube.glb");
    std::string lines;
    auto centre_at = [](double t) { return Eigen::Vector3d(-0.5 + 1.0 * t, 0, 2.0); };
    for (int frame = 0; frame <= 10; ++frame) {
        const Eigen::Vector3d c = centre_at(0.1 * frame);
        lines += "{\"t\": " + std::to_string(0.1 * frame) + ", \"object\": \"cube\", \"pose\": [" + std::to_string(c.x()) + ", " +
                 std::to_string(c.y()) + ", " + std::to_string(c.z()) + ", 0, 0, 0, 1]}\n";
    }
    test::write_text_file(folder + "/cube.jsonl", lines);
    test::write_text_file(folder + "/objects.json", R"({"objects": [{"name": "cube", "model": "cube.glb", "category": "toy", "visible": [0.0, 0.8],
        "pose": {"source": "stream", "file": "cube.jsonl", "max_gap_s": 0.15}}]})");
    // The map: a wall 3 m ahead, behind the cube (the map's frame is the world's).
    auto wall = std::make_shared<SceneData>(make_textured_quad(3.0, 64));
    for (Vertex& v : wall->vertices) v.position[2] += 3.0f;
    finalize_parts(*wall);
    const ModelHandle map = renderer_->add_model(wall);
    ObjectScene scene(*renderer_, map);
    const std::uint32_t cube = scene.add(read_objects_file(folder + "/objects.json")[0]);

    const CalibratedCamera camera{{800, 800, 639.5, 359.5, 0, 1280, 720}, {}};
    GazeHitLookup lookup(*renderer_, camera);
    std::vector<DrawList> at_sample, at_frame;
    std::vector<GazeQuery> with_sample_time, with_frame_time;
    std::vector<double> times;
    for (int i = 0; i < 100; ++i) {
        const double t = 0.01 * i;
        times.push_back(t);
        at_sample.push_back(scene.draws_at(t));
        at_frame.push_back(scene.draws_at(std::floor(t * 10 + 1e-9) / 10));
    }
    for (std::size_t i = 0; i < times.size(); ++i) {
        const Eigen::Vector2d pixel = project(camera.intrinsics, centre_at(times[i]));
        with_sample_time.push_back({pixel, true, true, Pose::Identity(), &at_sample[i]});
        with_frame_time.push_back({pixel, true, true, Pose::Identity(), &at_frame[i]});
    }
    const auto hits = lookup.lookup(with_sample_time, at_sample[0]);
    const auto stale = lookup.lookup(with_frame_time, at_frame[0]);
    double worst = 0, stale_worst = 0;
    int on_cube = 0, stale_on_cube = 0, after_visible = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        ASSERT_EQ(hits[i].status, GazeStatus::hit);
        if (times[i] > 0.8) {  // the cube is gone: the gaze meets the wall behind
            EXPECT_EQ(hits[i].object_id, 0u);
            ++after_visible;
            continue;
        }
        ASSERT_EQ(hits[i].object_id, cube) << "t = " << times[i];
        EXPECT_EQ(hits[i].category, 4);
        ++on_cube;
        // The ray through the centre meets the front face (z = 1.95 in the world) at c · 1.95 / 2.
        const Eigen::Vector3d c = centre_at(times[i]);
        const Eigen::Vector3d expected = c * (1.95 / c.z()) - c;
        worst = std::max(worst, (hits[i].model_point - expected).norm());
        if (stale[i].object_id == cube) {
            ++stale_on_cube;
            const Eigen::Vector3d c = centre_at(times[i]);
            stale_worst = std::max(stale_worst, (stale[i].world_point - c * (1.95 / c.z())).norm());
        }
    }
    std::printf("moving cube: %d samples on it, worst %.2e m from the exact point; with the frame's scene %d on it, worst %.3f m\n",
                on_cube, worst, stale_on_cube, stale_worst);
    EXPECT_EQ(on_cube, 81);
    EXPECT_EQ(after_visible, 19);
    EXPECT_LT(worst, 1e-4);
    EXPECT_GT(stale_worst, 0.03);
}

}  // namespace
}  // namespace a4d
