// The C* tracker on renders of the bundled room: from 5 cm / 3° off, the pose converges; with
// the live frame re-lit the way a camera differs from the map's albedo, it still does.
#include <cmath>
#include <memory>
#include <optional>
#include <random>

#include <algorithm>

#include <gtest/gtest.h>

#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/core/imu_sample.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/localization/nid_tracker.hpp"
#include "attention4d/localization/so3.hpp"
#include "camera_effects.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

class NidTracking : public test::RoomFramesTest {
protected:
    void expect_converges(bool relit, double offset_metres, double offset_degrees, double max_translation, double max_rotation_deg,
                          std::optional<NidKernel> kernel = std::nullopt) {
        NidTrackerConfig config;
        config.kernel = kernel;
        std::mt19937 rng(11);
        const std::vector<Pose> truths = {look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0}),
                                          look_at({3.2, 1.6, 1.0}, {1.5, 0.9, 4.0}, {0, -1, 0}),
                                          look_at({2.0, 1.7, 5.2}, {2.2, 0.9, 2.0}, {0, -1, 0})};
        int trial = 0;
        for (const Pose& truth : truths) {
            for (int repeat = 0; repeat < 2; ++repeat, ++trial) {
                NidTracker tracker(context(), *renderer_, {room_}, intrinsics_, config);
                GreyImage live = render(truth);
                if (relit) live = test::relight(live, trial % 2 ? 0.6 : 1.6, 100 + trial);
                const Pose guess = test::perturbed(truth, rng, offset_metres, offset_degrees);
                const TrackingResult result = tracker.track(live, 0.0, guess);
                const Eigen::Isometry3d error = truth.inverse() * result.world_from_camera;
                const double et = error.translation().norm();
                const double er = Eigen::AngleAxisd(error.linear()).angle() / kDegreesToRadians;
                std::printf("trial %d%s: %.1f mm, %.3f deg after %d evaluations (%d iterations), NID %.4f, overlap %.2f\n", trial,
                            relit ? " (re-lit)" : "", et * 1e3, er, result.evaluations, result.quality.iterations,
                            result.quality.final_nid, result.quality.overlap);
                EXPECT_EQ(result.status, TrackingStatus::tracked) << "trial " << trial;
                EXPECT_LT(et, max_translation) << "trial " << trial;
                EXPECT_LT(er, max_rotation_deg) << "trial " << trial;
            }
        }
    }

};

TEST_F(NidTracking, ConvergesFrom5cmAnd3Degrees) { expect_converges(false, 0.05, 3.0, 0.005, 0.2); }

// The tracker on either kind of evaluator: the default on lavapipe is the native kernel, so the
// Vulkan kernels are tracked with here too (a GPU's default is shared_atomics).
TEST_F(NidTracking, ConvergesWithEveryKernelItCanRun) {
    for (const NidKernel kernel : {NidKernel::native_cpu, NidKernel::private_chunks}) {
        std::printf("kernel %s\n", nid_kernel_name(kernel).c_str());
        expect_converges(false, 0.05, 3.0, 0.005, 0.2, kernel);
    }
}

TEST_F(NidTracking, ConvergesOnAReLitLiveFrame) { expect_converges(true, 0.05, 3.0, 0.01, 0.5); }

TEST(ImagePyramid, HalfSizeKeepsPixelCentres) {
    const PinholeIntrinsics k{500, 480, 319.5, 239.5, 0, 640, 480};
    const PinholeIntrinsics h = half_size(k);
    // The point at the full image's pixel (2i + 0.5, 2j + 0.5) is the half image's pixel (i, j).
    const Eigen::Vector3d p(0.3, -0.2, 2.0);
    const Eigen::Vector2d full = project(k, p), half = project(h, p);
    EXPECT_NEAR(half.x(), (full.x() - 0.5) / 2, 1e-12);
    EXPECT_NEAR(half.y(), (full.y() - 0.5) / 2, 1e-12);
    GreyImage image;
    image.width = 4;
    image.height = 2;
    image.pixels = {0, 1, 2, 3, 4, 5, 6, 7};
    const GreyImage small = half_size(image);
    ASSERT_EQ(small.pixels.size(), 2u);
    EXPECT_FLOAT_EQ(small.pixels[0], 2.5f);
    EXPECT_FLOAT_EQ(small.pixels[1], 4.5f);
}

}  // namespace
}  // namespace a4d


namespace a4d {
namespace {

// A head walking round the room: 10 s at 25 Hz, 0.84 m/s on a 1.2 m circle, yaw swinging at up
// to 60°/s on top of the turn, tracked frame to frame from a constant-velocity guess (which
// compounds poses: the tracker keeps them orthonormal), key frames re-rendered along the way.
TEST_F(NidTracking, TracksATenSecondWalk) {
    const double rate = 25.0;
    const int frames = 250;
    auto truth_at = [](double t) {
        const double angle = 0.7 * t;
        const Eigen::Vector3d eye(2.0 + 1.2 * std::cos(angle), 1.55 + 0.03 * std::sin(6.0 * t), 3.0 + 1.2 * std::sin(angle));
        // Heading along the circle (0.7 rad/s) plus 0.2·sin(1.5t) (≤ 0.3 rad/s): ≤ 1.0 rad/s ≈ 57°/s.
        const double heading = angle + 3.14159265 / 2 + 0.45 + 0.2 * std::sin(1.5 * t);
        const Eigen::Vector3d forward(-std::sin(heading), -0.2, std::cos(heading));
        return look_at(eye, eye + forward, {0, -1, 0});
    };
    NidTracker tracker(context(), *renderer_, {room_}, intrinsics_);
    Pose previous = truth_at(0.0), before = truth_at(-1.0 / rate);
    double sum_t = 0, sum_r = 0, max_t = 0;
    int lost = 0;
    for (int i = 0; i < frames; ++i) {
        const Pose truth = truth_at(i / rate);
        const Pose guess = previous * (before.inverse() * previous);  // constant velocity
        const TrackingResult result = tracker.track(render(truth), i / rate, guess);
        lost += result.status == TrackingStatus::lost;
        const Eigen::Isometry3d error = truth.inverse() * result.world_from_camera;
        const double et = error.translation().norm();
        sum_t += et;
        sum_r += Eigen::AngleAxisd(error.linear()).angle() / kDegreesToRadians;
        max_t = std::max(max_t, et);
        before = previous;
        previous = result.world_from_camera;
    }
    std::printf("10 s walk: mean error %.2f mm, %.3f deg (max %.2f mm), %zu key frames, %d lost\n", sum_t / frames * 1e3,
                sum_r / frames, max_t * 1e3, tracker.key_frames_rendered(), lost);
    EXPECT_EQ(lost, 0);
    EXPECT_LT(sum_t / frames, 0.01);
    EXPECT_LT(sum_r / frames, 0.3);
    EXPECT_GT(tracker.key_frames_rendered(), 10u) << "the walk should need new key frames";
}

}  // namespace
}  // namespace a4d

namespace a4d {
namespace {

// A black frame is lost, not tracked; a good frame whose guess is outside the basin (34 cm,
// 14° off: tracked directly it ends 34 cm away at NID 0.99) is found by the recovery search.
TEST_F(NidTracking, ReportsLossAndRecoversFromAPrior) {
    const Pose truth = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
    NidTrackerConfig config;
    config.recover = false;
    NidTracker plain(context(), *renderer_, {room_}, intrinsics_, config);
    GreyImage black = render(truth);
    std::fill(black.pixels.begin(), black.pixels.end(), 0.0f);
    const TrackingResult dark = plain.track(black, 0.0, truth);
    EXPECT_EQ(dark.status, TrackingStatus::lost) << "NID " << dark.quality.final_nid;

    Pose far = truth;
    far.translation() += Eigen::Vector3d(0.32, -0.08, 0.10);
    far.linear() = so3::exp(Eigen::Vector3d(0.04, -0.24, 0.06)).toRotationMatrix() * truth.linear();
    NidTrackerConfig searching;
    searching.recovery_translation = 0.24;
    searching.recovery_rotation = 0.2;
    NidTracker tracker(context(), *renderer_, {room_}, intrinsics_, searching);
    const TrackingResult result = tracker.track(render(truth), 0.04, far);
    const Eigen::Isometry3d error = truth.inverse() * result.world_from_camera;
    std::printf("recovery: %s%s, %.1f mm, %.3f deg after %d evaluations, NID %.4f\n",
                result.status == TrackingStatus::tracked ? "tracked" : "lost", result.recovered ? " (recovered)" : "",
                error.translation().norm() * 1e3, Eigen::AngleAxisd(error.linear()).angle() / kDegreesToRadians,
                result.evaluations, result.quality.final_nid);
    EXPECT_EQ(result.status, TrackingStatus::tracked);
    EXPECT_TRUE(result.recovered) << "the direct attempt should have been lost at 34 cm / 14 deg";
    EXPECT_LT(error.translation().norm(), 0.005);
    EXPECT_DOUBLE_EQ(result.time, 0.04);
}

// A frame that matches nothing (black): the search stays within its budget, a second attempt at
// the same frame gets what is left of it, and the next searches wait 1, 2, then 4 frames while
// plain attempts go on.
TEST_F(NidTracking, RecoveryIsBoundedAndWaitsAfterAFailure) {
    const Pose truth = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
    GreyImage black = render(truth);
    std::fill(black.pixels.begin(), black.pixels.end(), 0.0f);
    NidTrackerConfig config;
    NidTracker tracker(context(), *renderer_, {room_}, intrinsics_, config);
    std::vector<int> evaluations;
    for (int frame = 0; frame < 9; ++frame) evaluations.push_back(tracker.track(black, 0.04 * frame, truth).evaluations);
    const int again = tracker.track(black, 0.04 * 8, truth).evaluations;  // the same frame once more
    for (int e : evaluations) std::printf("%d ", e);
    std::printf("evaluations a frame; %d for a second attempt at the last\n", again);
    // Searched: frames 0, 2 (after waiting 1), 5 (after 2); the others are plain attempts.
    const int plain = *std::min_element(evaluations.begin(), evaluations.end());
    for (int frame : {0, 2, 5}) EXPECT_GT(evaluations[frame], 4 * plain) << frame;
    for (int frame : {1, 3, 4, 6, 7, 8}) EXPECT_LT(evaluations[frame], 3 * plain + 40) << frame;
    // A coarse evaluation is a quarter of a full one: the budget of 80 allows at most 4 × 80 of
    // them, and one refinement more (its 2 levels: at most 2 × 31 evaluations of each).
    EXPECT_LE(evaluations[0], 4 * int(config.recovery_budget) + 2 * (config.max_iterations + 1) * 2);
    EXPECT_LT(again, 3 * plain + 40) << "a search waiting: no second search at frame 8";
}

}  // namespace
}  // namespace a4d
