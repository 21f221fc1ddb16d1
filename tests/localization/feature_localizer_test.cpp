// The feature-based baseline (ORB + PnP against key frames rendered from the map) on renders of
// the bundled room: the pose from guesses a few centimetres and degrees off, on plain and re-lit
// live frames; and a frame with nothing to match comes out lost, not as a wrong pose.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/localization/feature_localizer.hpp"
#include "attention4d/core/imu_sample.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "camera_effects.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

class FeatureLocalization : public test::RoomFramesTest {
protected:
    struct Errors {
        double worst_mm = 0, worst_deg = 0, mean_mm = 0;
        int lost = 0;
    };
    // Three views of the room, two guesses each; the worst and mean errors of those tracked.
    Errors localize(bool relit, double offset_metres, double offset_degrees) {
        std::mt19937 rng(11);
        const std::vector<Pose> truths = {look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0}),
                                          look_at({3.2, 1.6, 1.0}, {1.5, 0.9, 4.0}, {0, -1, 0}),
                                          look_at({2.0, 1.7, 5.2}, {2.2, 0.9, 2.0}, {0, -1, 0})};
        Errors errors;
        int trial = 0, tracked = 0;
        for (const Pose& truth : truths) {
            for (int repeat = 0; repeat < 2; ++repeat, ++trial) {
                FeatureLocalizer localizer(context(), *renderer_, {room_}, intrinsics_);
                GreyImage live = render(truth);
                if (relit) live = test::relight(live, trial % 2 ? 0.6 : 1.6, 100 + trial);
                const Pose guess = test::perturbed(truth, rng, offset_metres, offset_degrees);
                const TrackingResult result = localizer.track(live, 0.0, guess);
                const Eigen::Isometry3d error = truth.inverse() * result.world_from_camera;
                const double et = error.translation().norm() * 1e3;
                const double er = Eigen::AngleAxisd(error.linear()).angle() / kDegreesToRadians;
                std::printf("trial %d%s from %.0f cm / %.0f deg: %s, %.2f mm, %.3f deg, inlier share %.2f\n", trial, relit ? " (re-lit)" : "",
                            offset_metres * 100, offset_degrees, result.status == TrackingStatus::tracked ? "tracked" : "lost", et, er,
                            result.quality.overlap);
                EXPECT_TRUE(result.new_key_frame);
                if (result.status != TrackingStatus::tracked) {
                    ++errors.lost;
                    continue;
                }
                ++tracked;
                errors.worst_mm = std::max(errors.worst_mm, et);
                errors.worst_deg = std::max(errors.worst_deg, er);
                errors.mean_mm += et;
            }
        }
        errors.mean_mm /= std::max(1, tracked);
        std::printf("%s from %.0f cm / %.0f deg: mean %.2f mm, worst %.2f mm / %.3f deg, %d lost\n", relit ? "re-lit" : "plain",
                    offset_metres * 100, offset_degrees, errors.mean_mm, errors.worst_mm, errors.worst_deg, errors.lost);
        return errors;
    }

};

TEST_F(FeatureLocalization, LocalizesFrom5cmAnd3Degrees) {
    // Measured: mean 15.2 mm, worst 25.9 mm / 0.34° (NidTracker: within 5 mm / 0.2°). ORB's
    // corners sit on whole pixels of their pyramid level (1 px = 12 mm at 3 m here). Textures
    // minified in light (as a camera sees them) keep less of their fine dark detail than they did
    // minified in code values (8.2 and 13.5 mm then): fewer corners at 320 px.
    const Errors errors = localize(false, 0.05, 3.0);
    EXPECT_EQ(errors.lost, 0);
    EXPECT_LT(errors.worst_mm, 35.0);
    EXPECT_LT(errors.worst_deg, 0.5);
}

TEST_F(FeatureLocalization, LocalizesAReLitLiveFrame) {
    // Measured: mean 16.8 mm, worst 27.5 mm / 0.46° (NidTracker: within 10 mm / 0.5°).
    const Errors errors = localize(true, 0.05, 3.0);
    EXPECT_EQ(errors.lost, 0);
    EXPECT_LT(errors.worst_mm, 35.0);
    EXPECT_LT(errors.worst_deg, 0.6);
}

// Further off, the key frame rendered at the guess shares fewer corners with the live frame:
// one of the six may be lost (reported so, not as a wrong pose), the others within 8.5 cm / 1.5°
// (measured: none lost, mean 42.6 mm, worst 73.7 mm / 0.88°; the bounds leave a tenth for other
// drivers).
TEST_F(FeatureLocalization, LocalizesMostFrom20cmAnd8Degrees) {
    const Errors errors = localize(true, 0.20, 8.0);
    EXPECT_LE(errors.lost, 1);
    EXPECT_LT(errors.worst_mm, 85.0);
    EXPECT_LT(errors.worst_deg, 1.5);
}

TEST_F(FeatureLocalization, AFrameWithNothingToMatchIsLost) {
    const Pose truth = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
    FeatureLocalizer localizer(context(), *renderer_, {room_}, intrinsics_);
    GreyImage grey = render(truth);
    std::fill(grey.pixels.begin(), grey.pixels.end(), 0.5f);
    const TrackingResult result = localizer.track(grey, 0.25, truth);
    EXPECT_EQ(result.status, TrackingStatus::lost);
    EXPECT_DOUBLE_EQ(result.quality.overlap, 0.0);
    EXPECT_DOUBLE_EQ(result.time, 0.25);
    // Noise has corners but none that match the room's.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (float& p : grey.pixels) p = unit(rng);
    EXPECT_EQ(localizer.track(grey, 0.29, truth).status, TrackingStatus::lost);
}

// With the keeping policy the key frame is kept while the guess stays within 10 cm / 5° of it,
// and re-rendered past that.
TEST_F(FeatureLocalization, KeepsTheKeyFrameUntilTheGuessHasMovedWhenAsked) {
    const Pose truth = look_at({0.8, 1.5, 0.9}, {2.0, 0.8, 3.0}, {0, -1, 0});
    FeatureLocalizerConfig config;
    config.key_frame_every_frame = false;
    FeatureLocalizer localizer(context(), *renderer_, {room_}, intrinsics_, config);
    EXPECT_TRUE(localizer.track(render(truth), 0.0, truth).new_key_frame);
    Pose near = truth;
    near.translation() += Eigen::Vector3d(0.03, 0, 0);
    const TrackingResult kept = localizer.track(render(near), 0.04, near);
    EXPECT_FALSE(kept.new_key_frame);
    EXPECT_EQ(kept.status, TrackingStatus::tracked);
    // The guess is the live frame's own pose: what is left is ORB's whole-pixel corners, the
    // same 25 mm as from a 5 cm guess.
    EXPECT_LT((kept.world_from_camera.translation() - near.translation()).norm(), 0.025);
    Pose far = truth;
    far.translation() += Eigen::Vector3d(0.15, 0, 0);
    EXPECT_TRUE(localizer.track(render(far), 0.08, far).new_key_frame);
    EXPECT_EQ(localizer.key_frames_rendered(), 2u);
}

}  // namespace
}  // namespace a4d
