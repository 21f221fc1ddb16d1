// Live frames: the distortion model against OpenCV's projectPoints, and undistortion of a
// distorted frame back to the render's pinhole model, checked against the render itself and by
// tracking it.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/core/imu_sample.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/live_frame.hpp"
#include "attention4d/localization/nid_tracker.hpp"
#include "attention4d/localization/so3.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

// Coefficients of the kind Tobii G3 (Brown, 5) and Pupil Cloud (rational, 8) calibrations carry.
const std::vector<double> kBrown = {-0.12, 0.09, 0.0012, -0.0007, -0.02};
const std::vector<double> kRational = {0.6, -0.05, 0.0009, 0.0004, 0.01, 0.95, 0.08, 0.02};

TEST(LensDistortion, MatchesOpenCvProjectPoints) {
    for (const auto& coefficients : {kBrown, kRational}) {
        std::vector<cv::Point3d> points;
        for (double x = -0.8; x <= 0.8; x += 0.2)
            for (double y = -0.6; y <= 0.6; y += 0.2) points.emplace_back(x, y, 1.0);
        std::vector<cv::Point2d> projected;
        const cv::Mat k = (cv::Mat_<double>(3, 3) << 1, 0, 0, 0, 1, 0, 0, 0, 1);
        cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, cv::Mat(coefficients), projected);
        for (std::size_t i = 0; i < points.size(); ++i) {
            const Eigen::Vector2d ours = distort_normalized(coefficients, {points[i].x, points[i].y});
            EXPECT_NEAR(ours.x(), projected[i].x, 1e-12);
            EXPECT_NEAR(ours.y(), projected[i].y, 1e-12);
        }
    }
    EXPECT_THROW(distort_normalized({0.1, 0.2, 0.3}, {0, 0}), Error);
}

class LiveFrames : public test::RenderingTest {
protected:
    void SetUp() override {
        test::RenderingTest::SetUp();
        room_.model = renderer_->add_model(std::make_shared<SceneData>(make_demo_room()));
    }
    // The frame a distorted camera would see: each distorted pixel looks up, through the inverse
    // model (OpenCV's undistortPoints), the pinhole render at 2× resolution.
    GreyImage distorted_view(const CalibratedCamera& camera, const Pose& pose) {
        // A pinhole render twice as fine and a little wider than the distorted view.
        const PinholeIntrinsics& c = camera.intrinsics;
        const PinholeIntrinsics fine{c.fx * 1.6, c.fy * 1.6, c.width - 0.5, c.height - 0.5, 0, 2 * c.width, 2 * c.height};
        RenderView view;
        view.intrinsics = fine;
        view.world_from_camera = pose;
        const GreyImage sharp = render_grey(*renderer_, view, {room_});
        std::vector<cv::Point2d> pixels, normalized;
        for (std::uint32_t y = 0; y < camera.intrinsics.height; ++y)
            for (std::uint32_t x = 0; x < camera.intrinsics.width; ++x) pixels.emplace_back(x, y);
        const PinholeIntrinsics& k = camera.intrinsics;
        const cv::Mat matrix = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
        cv::undistortPoints(pixels, normalized, matrix, cv::Mat(camera.distortion), cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-12));
        GreyImage out;
        out.width = k.width;
        out.height = k.height;
        out.pixels.resize(pixels.size());
        for (std::size_t i = 0; i < pixels.size(); ++i) {
            const Eigen::Vector2d p = project(fine, {normalized[i].x, normalized[i].y, 1.0});
            const double u = std::clamp(p.x(), 0.0, fine.width - 1.001), v = std::clamp(p.y(), 0.0, fine.height - 1.001);
            const auto x0 = static_cast<std::uint32_t>(u), y0 = static_cast<std::uint32_t>(v);
            const float fx = float(u - x0), fy = float(v - y0);
            out.pixels[i] = (1 - fy) * ((1 - fx) * sharp.at(x0, y0) + fx * sharp.at(x0 + 1, y0)) +
                            fy * ((1 - fx) * sharp.at(x0, y0 + 1) + fx * sharp.at(x0 + 1, y0 + 1));
        }
        return out;
    }
    DrawInstance room_;
};

TEST_F(LiveFrames, UndistortedFrameMatchesThePinholeRender) {
    CalibratedCamera camera{{260, 258, 161.3, 118.2, 0, 320, 240}, kBrown};
    const PinholeIntrinsics target{250, 250, 159.5, 119.5, 0, 320, 240};
    const Pose pose = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
    const GreyImage distorted = distorted_view(camera, pose);
    const LiveFrameUndistorter undistorter(camera, target);
    const GreyImage undistorted = undistorter.undistort(distorted);
    RenderView view;
    view.intrinsics = target;
    view.world_from_camera = pose;
    const GreyImage expected = render_grey(*renderer_, view, {room_});
    double error = 0, change = 0;
    std::size_t n = 0;
    for (std::uint32_t y = 20; y < 220; ++y)
        for (std::uint32_t x = 20; x < 300; ++x) {
            error += std::abs(undistorted.at(x, y) - expected.at(x, y));
            change += std::abs(distorted.at(x, y) - expected.at(x, y));
            ++n;
        }
    std::printf("mean |undistorted − pinhole render| %.4f (distorted frame: %.4f)\n", error / n, change / n);
    EXPECT_LT(error / n, 0.02);
    EXPECT_GT(change / n, 2 * error / n) << "the distortion should be visible before undistortion";
}

TEST_F(LiveFrames, DistortedFramesTrackAfterUndistortion) {
    CalibratedCamera camera{{260, 258, 161.3, 118.2, 0, 320, 240}, kRational};
    const PinholeIntrinsics target{250, 250, 159.5, 119.5, 0, 320, 240};
    const Pose truth = look_at({3.2, 1.6, 1.0}, {1.5, 0.9, 4.0}, {0, -1, 0});
    const LiveFrameUndistorter undistorter(camera, target);
    const GreyImage live = undistorter.undistort(distorted_view(camera, truth));
    Pose guess = truth;
    guess.translation() += Eigen::Vector3d(0.03, -0.02, 0.03);
    guess.linear() = so3::exp(Eigen::Vector3d(0.02, -0.03, 0.03)).toRotationMatrix() * truth.linear();
    NidTracker tracker(context(), *renderer_, {room_}, target);
    const TrackingResult result = tracker.track(live, 0.0, guess);
    const Eigen::Isometry3d error = truth.inverse() * result.world_from_camera;
    std::printf("tracked an undistorted frame: %.1f mm, %.3f deg\n", error.translation().norm() * 1e3,
                Eigen::AngleAxisd(error.linear()).angle() / kDegreesToRadians);
    EXPECT_EQ(result.status, TrackingStatus::tracked);
    EXPECT_LT(error.translation().norm(), 0.005);
    EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 0.2 * kDegreesToRadians);
}

}  // namespace
}  // namespace a4d
