// AprilTags: real photos against hand-checked corners, real multi-tag images with their camera
// matrix, and a tag board rendered by the engine at a known pose, recovered within 2 mm / 0.5°.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/objects/tag_detector.hpp"
#include "attention4d/objects/tag_pose.hpp"
#include "attention4d/objects/tag_board_model.hpp"
#include "rendered_grey.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

struct TruthTag {
    int id;
    std::array<Eigen::Vector2d, 4> corners;
};

// "id, (x y), (x y), (x y), (x y)" per line.
std::vector<TruthTag> read_truth(const std::string& path) {
    std::ifstream in(path);
    std::vector<TruthTag> tags;
    std::string line;
    const std::regex number(R"([-+]?[0-9]*\.?[0-9]+)");
    while (std::getline(in, line)) {
        std::vector<double> values;
        for (auto it = std::sregex_iterator(line.begin(), line.end(), number); it != std::sregex_iterator(); ++it)
            values.push_back(std::stod(it->str()));
        if (values.size() != 9) continue;
        TruthTag t{static_cast<int>(values[0]), {}};
        for (int c = 0; c < 4; ++c) t.corners[static_cast<std::size_t>(c)] = {values[1 + 2 * c], values[2 + 2 * c]};
        tags.push_back(t);
    }
    return tags;
}

// The three NASA photos together: 47 hand-checked tags, many small and seen obliquely. Debian's
// libapriltag 3.3.0 finds 46 (the 13-pixel tag on a cube face at (702, 114) of the second photo
// it does not, with any decimation, blur, sharpening or quad-threshold setting tried), and puts
// the corners of 45 within 1.5 px; the exception is a cube's top face at a grazing angle (60 × 10
// px, third photo at (682, 365)), whose corners lie up to 2.35 px along its long side.
TEST(RealPhotos, TheHandCheckedTagsAreFoundWithTheirCorners) {
    A4D_REQUIRE_DATA("apriltag-real", folder);
    const TagDetector detector;
    int truth_count = 0, found = 0, within = 0, refined = 0, corners = 0;
    double worst = 0, corner_sum = 0;
    for (const char* name : {"33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c", "34139872896_defdb2f8d9_c"}) {
        const std::vector<TruthTag> truth = read_truth(folder + "/" + name + ".txt");
        ASSERT_FALSE(truth.empty()) << name;
        const cv::Mat grey = cv::imread(folder + "/" + name + ".jpg", cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(grey.empty()) << name;
        const auto detections = detector.detect(grey);
        for (const TruthTag& t : truth) {
            ++truth_count;
            // The files use libapriltag's pixel convention (a pixel's corner at 0); ours puts
            // pixel centres at integers.
            const Eigen::Vector2d centre = (t.corners[0] + t.corners[1] + t.corners[2] + t.corners[3]) / 4 - Eigen::Vector2d(0.5, 0.5);
            const TagDetection* match = nullptr;
            for (const TagDetection& d : detections)
                if (d.id == t.id && (!match || (d.centre - centre).norm() < (match->centre - centre).norm())) match = &d;
            if (!match || (match->centre - centre).norm() > 3) {
                std::printf("%s: tag %d at (%.1f, %.1f) not found\n", name, t.id, centre.x(), centre.y());
                continue;
            }
            ++found;
            double tag_worst = 0;
            for (std::size_t c = 0; c < 4; ++c) {
                tag_worst = std::max(tag_worst, (match->corners[c] + Eigen::Vector2d(0.5, 0.5) - t.corners[c]).norm());
                corner_sum += (match->corners[c] + Eigen::Vector2d(0.5, 0.5) - t.corners[c]).norm();
                ++corners;
            }
            refined += match->linear_edges;
            within += tag_worst < 1.5;
            worst = std::max(worst, tag_worst);
        }
    }
    std::printf("%d hand-checked tags: %d found (%d refined in linear light), %d with every corner within 1.5 px, mean corner %.3f px, "
                "worst %.2f px\n",
                truth_count, found, refined, within, corner_sum / std::max(corners, 1), worst);
    EXPECT_EQ(truth_count, 47);
    EXPECT_GE(found, 46);
    EXPECT_GE(within, 45);
    EXPECT_LT(worst, 2.5);
}

class DuckietownImages : public ::testing::TestWithParam<int> {};

TEST_P(DuckietownImages, AllTagsFoundWithPlausibleRepeatablePoses) {
    char name[64];
    std::snprintf(name, sizeof name, "apriltag-duckietown/test_image_multiple_%02d.png", GetParam());
    A4D_REQUIRE_DATA(name, image_path);
    const cv::Mat grey = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(grey.empty());
    // test_info.yaml, multiple_tags_test: the images are already rectified.
    const CalibratedCamera camera{{338.563277422543, 338.939280638548, 336.45495347495824, 230.486982216255, 0, 640, 480}, {}};
    const double tag_size = 0.065;
    const TagDetector detector;
    const auto first = detector.detect(grey);
    const auto again = detector.detect(grey);
    ASSERT_EQ(first.size(), again.size());
    std::printf("%s: %zu tags:", name, first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
        const TagPose pose = estimate_tag_pose(first[i], camera, tag_size);
        const TagPose repeat = estimate_tag_pose(again[i], camera, tag_size);
        const Eigen::Vector3d t = pose.camera_from_tag.translation();
        std::printf(" id %d at (%.3f %.3f %.3f) m rms %.2f px;", first[i].id, t.x(), t.y(), t.z(), pose.reprojection_rms_px);
        EXPECT_EQ(first[i].id, again[i].id);
        EXPECT_EQ((pose.camera_from_tag.matrix() - repeat.camera_from_tag.matrix()).norm(), 0.0);  // same input, same answer
        // In front of the camera, on a desk: between 0.1 and 3 m; the corners fit to a pixel or so
    // (the rectification left some distortion).
        EXPECT_GT(t.z(), 0.1);
        EXPECT_LT(t.norm(), 3.0);
        EXPECT_LT(pose.reprojection_rms_px, 1.5);
        // The tag faces the camera (its z axis, into the tag, points away from the camera).
        EXPECT_GT(pose.camera_from_tag.linear().col(2).dot(t.normalized()), 0.2);
    }
    std::printf("\n");
    // Counted by eye: six signs in the first and third image, five in the second; the scene's
    // tags are ids 22, 24, 58, 85, 144 and 198.
    const std::size_t visible[] = {6, 5, 6};
    EXPECT_EQ(first.size(), visible[GetParam() - 1]);
    for (const TagDetection& d : first) EXPECT_TRUE(std::set<int>({22, 24, 58, 85, 144, 198}).count(d.id)) << d.id;
}

INSTANTIATE_TEST_SUITE_P(SharedData, DuckietownImages, ::testing::Values(1, 2, 3));

using RenderedBoard = test::RenderingTest;

TEST_F(RenderedBoard, IsRecoveredWithin2MillimetresAndHalfADegreeAt1p5Metres) {
    const TagFamily family("tag36h11");
    const TagBoardModel board = make_tag_board_model(family);
    DrawInstance instance;
    instance.model = renderer_->add_model(board.model);
    const CalibratedCamera camera{{900, 900, 639.5, 359.5, 0, 1280, 720}, {}};
    // The engine filters in light and stores sRGB code values, as a camera's video does: the
    // detector's default curve.
    const TagDetector detector;
    double worst_mm = 0, worst_deg = 0, worst_corner = 0;
    for (int pose_index = 0; pose_index < 4; ++pose_index) {
        // 1.5 m ahead, turned by up to 35°, off the optical axis.
        Pose world_from_board = Pose::Identity();
        world_from_board.linear() = (Eigen::AngleAxisd((10 + 8 * pose_index) * kDegree, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd((-15 + 9 * pose_index) * kDegree, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
        world_from_board.translation() = Eigen::Vector3d(-0.2 + 0.12 * pose_index, 0.1 - 0.05 * pose_index, 1.5);
        instance.world_from_model = world_from_board;
        RenderView view;
        view.intrinsics = camera.intrinsics;
        view.colour = true;
        const IdPatch image = renderer_->render_full(view, {instance});
        const cv::Mat grey = test::grey_image(image);
        const auto detections = detector.detect(grey);
        ASSERT_EQ(detections.size(), 4u) << "pose " << pose_index;
        // Corners where the tag's corners project.
        for (const TagDetection& d : detections) {
            for (std::size_t c = 0; c < 4; ++c) {
                const Eigen::Vector3d p = world_from_board * board.layout.board_from_tag.at(d.id) * tag_corners(board.layout.tag_size)[c];
                worst_corner = std::max(worst_corner, (d.corners[c] - project(camera.intrinsics, p)).norm());
            }
        }
        const auto pose = estimate_board_pose(detections, board.layout, camera);
        ASSERT_TRUE(pose.has_value());
        EXPECT_EQ(pose->tags_used, 4);
        const double mm = 1e3 * (pose->camera_from_tag.translation() - world_from_board.translation()).norm();
        const double deg = Eigen::AngleAxisd(pose->camera_from_tag.linear().transpose() * world_from_board.linear()).angle() / kDegree;
        worst_mm = std::max(worst_mm, mm);
        worst_deg = std::max(worst_deg, deg);
        // One tag alone, for comparison (coarser: a quarter of the corners, a smaller square).
        const TagPose single = estimate_tag_pose(detections[0], camera, board.layout.tag_size);
        const Pose truth_single = world_from_board * board.layout.board_from_tag.at(detections[0].id);
        std::printf("pose %d: board %.2f mm %.3f deg (rms %.2f px); tag %d alone %.2f mm %.3f deg\n", pose_index, mm, deg,
                    pose->reprojection_rms_px, detections[0].id,
                    1e3 * (single.camera_from_tag.translation() - truth_single.translation()).norm(),
                    Eigen::AngleAxisd(single.camera_from_tag.linear().transpose() * truth_single.linear()).angle() / kDegree);
    }
    std::printf("worst: %.2f mm, %.3f deg, corner %.3f px\n", worst_mm, worst_deg, worst_corner);
    EXPECT_LT(worst_mm, 2.0);
    EXPECT_LT(worst_deg, 0.5);
    EXPECT_LT(worst_corner, 0.5);
}

// A tag elsewhere in view with one of the board's ids (the field case's photographed walls put
// a second tag 0 into frames 9.2–9.5 s, and the board's track went 0.95 m off): counted once,
// where the board's other tags put it, and the board's pose is the same as without it.
TEST_F(RenderedBoard, ASecondTagWithOneOfItsIdsDoesNotMoveIt) {
    const TagFamily family("tag36h11");
    const TagBoardModel board = make_tag_board_model(family);
    DrawInstance instance;
    instance.model = renderer_->add_model(board.model);
    instance.world_from_model.translation() = Eigen::Vector3d(-0.1, 0.05, 1.5);
    const CalibratedCamera camera{{900, 900, 639.5, 359.5, 0, 1280, 720}, {}};
    RenderView view;
    view.intrinsics = camera.intrinsics;
    view.colour = true;
    const std::vector<TagDetection> detections = TagDetector().detect(test::grey_image(renderer_->render_full(view, {instance})));
    ASSERT_EQ(detections.size(), 4u);
    const auto alone = estimate_board_pose(detections, board.layout, camera);
    ASSERT_TRUE(alone.has_value());
    // The same tag 0 400 px to the right, a weaker detection, before and after the board's.
    TagDetection elsewhere = *std::find_if(detections.begin(), detections.end(), [](const TagDetection& d) { return d.id == 0; });
    for (Eigen::Vector2d& c : elsewhere.corners) c.x() += 400;
    elsewhere.centre.x() += 400;
    elsewhere.decision_margin *= 0.5;
    for (bool first : {true, false}) {
        std::vector<TagDetection> with = detections;
        with.insert(first ? with.begin() : with.end(), elsewhere);
        const auto pose = estimate_board_pose(with, board.layout, camera);
        ASSERT_TRUE(pose.has_value());
        EXPECT_EQ(pose->tags_used, 4);
        EXPECT_LT((pose->camera_from_tag.translation() - alone->camera_from_tag.translation()).norm(), 1e-9) << (first ? "first" : "last");
        EXPECT_NEAR(pose->reprojection_rms_px, alone->reprojection_rms_px, 1e-9);
        // What it was fitted to: the board's four, not the tag elsewhere (tag_detections.csv lists these).
        ASSERT_EQ(pose->fitted.size(), 4u);
        for (const TagDetection& d : pose->fitted) EXPECT_LT(d.centre.x(), elsewhere.centre.x() - 100) << "tag " << d.id;
    }
    // Only tag 0 seen, twice: the more decisive detection (nothing else to check against).
    const auto only_zero = [&](const TagDetection& d) { return d.id == 0; };
    std::vector<TagDetection> twice{elsewhere, *std::find_if(detections.begin(), detections.end(), only_zero)};
    const auto pose = estimate_board_pose(twice, board.layout, camera);
    const auto real = estimate_board_pose({twice[1]}, board.layout, camera);
    ASSERT_TRUE(pose && real);
    EXPECT_LT((pose->camera_from_tag.translation() - real->camera_from_tag.translation()).norm(), 1e-9);
}

TEST(TagFamilies, UnknownFamiliesAndIdsAreRefusedWithTheChoices) {
    try {
        TagFamily family("tag99h1");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("tag36h11"), std::string::npos) << e.what();
    }
    const TagFamily family("tag16h5");
    EXPECT_EQ(family.code_count(), 30);
    EXPECT_THROW(family.image(30, 4), Error);
    const TextureImage image = family.image(0, 4);
    EXPECT_EQ(image.width, std::uint32_t(family.total_cells() * 4));
    EXPECT_EQ(tag_family_names().size(), 9u);
}

}  // namespace
}  // namespace a4d
