// Foveal attention: the Gaussian has the shape and the reach it should, an occluder takes its
// share and shadows what is behind it, and the books balance over a whole session.
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/foveal_attention.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

using FovealAttention = test::RenderingTest;

constexpr double kDegree = std::numbers::pi / 180;
const CalibratedCamera kPinhole{{800, 800, 639.5, 359.5, 0, 1280, 720}, {}};

// World-frame centre of a texel of a quad page (the quad of make_textured_quad, placed by `pose`).
Eigen::Vector3d texel_centre(const SceneData& quad, double half_size, const Eigen::Isometry3d& pose, std::uint32_t texel,
                             double du = 0.5, double dv = 0.5) {
    const TexelPage& page = quad.texel_pages[0];
    const std::uint32_t local = texel - page.base;
    const double u = (local % page.width + du) / page.width, v = (local / page.width + dv) / page.height;
    return pose * Eigen::Vector3d((2 * u - 1) * half_size, (2 * v - 1) * half_size, 0);
}

double total(const AttentionAccumulator& attention, std::uint32_t object) {
    return attention.object_seconds(object);
}

TEST_F(FovealAttention, FollowsAGaussianInVisualAngle) {
    // A wall 2 m ahead, square to the gaze, with 5.9 mm texels (σ = 1° is 35 mm there).
    const double half = 1.5;
    auto wall = std::make_shared<SceneData>(make_textured_quad(half, 512));
    DrawList draws(1);
    draws[0].model = renderer_->add_model(wall);
    draws[0].object_id = 4;
    draws[0].world_from_model.translation() = Eigen::Vector3d(0, 0, 2.0);
    GazeHitLookup lookup(*renderer_, kPinhole);
    FovealSplatter splatter(*renderer_);
    const std::vector<GazeQuery> queries{{{639.5, 359.5}, true, true, Pose::Identity()}};
    const auto hits = lookup.lookup(queries, draws);
    ASSERT_EQ(hits[0].status, GazeStatus::hit);
    AttentionAccumulator attention;
    const std::vector<double> weights{0.25};
    splatter.accumulate(queries, hits, weights, draws, attention);

    // Spread: a 2D Gaussian cut at 3σ has E[θ²] = 2σ² (1 − 5.5 e^−4.5) / (1 − e^−4.5) = 1.899 σ².
    // (A fraction of mass within some radius would measure the pixel grid as much as the
    // Gaussian: with one ID sample per pixel, the count of pixel centres inside a 5-pixel disc is
    // 6% off its area. The second moment is off by only Sheppard's 1/12 pixel².)
    double second_moment = 0, sum = 0, farthest = 0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    ASSERT_TRUE(attention.has_object(4));
    attention.for_each_texel(4, [&](std::uint32_t texel, double seconds) {
        const Eigen::Vector3d p = texel_centre(*wall, half, draws[0].world_from_model, texel);
        const double angle = std::atan2(p.head<2>().norm(), p.z());
        sum += seconds;
        second_moment += seconds * angle * angle;
        farthest = std::max(farthest, angle);
        mean += seconds * p.head<2>();
    });
    mean /= sum;
    second_moment /= sum * kDegree * kDegree;
    const double expected = 2 * (1 - 5.5 * std::exp(-4.5)) / (1 - std::exp(-4.5));
    std::printf("E[angle^2] = %.4f sigma^2 (expected %.4f), reach %.3f deg, centroid (%.2f, %.2f) mm\n", second_moment, expected,
                farthest / kDegree, 1e3 * mean.x(), 1e3 * mean.y());
    EXPECT_NEAR(sum, 0.25, 1e-6 * 0.25);  // the texels hold floats; the books are in double
    EXPECT_NEAR(attention.attributed(), 0.25, 1e-12);
    EXPECT_NEAR(second_moment, expected, 0.02 * expected);
    EXPECT_LT(farthest, 3.2 * kDegree);  // nothing beyond the window's reach (plus a pixel)
    EXPECT_GT(farthest, 2.8 * kDegree);
    EXPECT_LT(mean.norm(), 0.002);        // centred on the gaze point (σ is 35 mm)
}

TEST_F(FovealAttention, AnOccluderTakesItsShareAndShadowsWhatIsBehind) {
    // A 10 cm cube about 1.4 m ahead in front of a wall at 2 m; gaze on the cube's centre with
    // σ = 2°, so the window (6°) reaches well past the cube's ~2° half-width onto the wall. The
    // cube is placed so that its front face's edges fall between window pixel centres (10.5
    // pixels out): the share then measures the Gaussian, not how a pixel row at the edge rounds.
    const double focal = 30.5 / std::tan(6 * kDegree);
    const double front = 0.05 * focal / 10.5;
    const double half = 1.0;
    auto wall = std::make_shared<SceneData>(make_textured_quad(half, 256));
    auto cube = std::make_shared<SceneData>(make_cube(0.05, true));
    DrawList draws(2);
    draws[0].model = renderer_->add_model(wall);
    draws[0].object_id = 1;
    draws[0].world_from_model.translation() = Eigen::Vector3d(0, 0, 2.0);
    draws[1].model = renderer_->add_model(cube);
    draws[1].object_id = 2;
    draws[1].category = static_cast<std::uint8_t>(Category::object);
    draws[1].world_from_model.translation() = Eigen::Vector3d(0, 0, front + 0.05);
    GazeHitLookup lookup(*renderer_, kPinhole);
    FovealSplatter splatter(*renderer_, {2.0, 3.0, 61});
    const std::vector<GazeQuery> queries{{{639.5, 359.5}, true, true, Pose::Identity()}};
    const auto hits = lookup.lookup(queries, draws);
    ASSERT_EQ(hits[0].object_id, 2u);
    AttentionAccumulator attention;
    splatter.accumulate(queries, hits, std::vector<double>{1.0}, draws, attention);

    // The cube's front face spans ±atan(0.05 / front) = ±2.07° square: under a 2° Gaussian cut
    // at 6°, erf(2.07° / (2°·√2))² / (1 − e^−4.5) of the mass.
    const double face = std::atan(0.05 / front) / (2.0 * kDegree * std::sqrt(2.0));
    const double expected = std::pow(std::erf(face), 2) / (1 - std::exp(-4.5));
    std::printf("cube share %.4f (expected %.4f), wall %.4f\n", total(attention, 2), expected, total(attention, 1));
    EXPECT_NEAR(total(attention, 2), expected, 0.01);
    EXPECT_NEAR(total(attention, 1) + total(attention, 2), 1.0, 1e-6);  // texels hold floats

    // Wall texels whose four corners are all hidden behind the cube (seen from the eye at the
    // origin) got nothing; some wall texels around it got something.
    const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.05, -0.05, front), Eigen::Vector3d(0.05, 0.05, front + 0.1));
    auto hidden = [&](const Eigen::Vector3d& p) {
        // The segment from the eye to p crosses the box (slab test).
        double enter = 0, leave = 1;
        for (int a = 0; a < 3; ++a) {
            if (std::abs(p[a]) < 1e-15) {
                if (box.min()[a] > 0 || box.max()[a] < 0) return false;
                continue;
            }
            double t0 = box.min()[a] / p[a], t1 = box.max()[a] / p[a];
            if (t0 > t1) std::swap(t0, t1);
            enter = std::max(enter, t0);
            leave = std::min(leave, t1);
        }
        return enter <= leave;
    };
    int shadowed = 0;
    const TexelPage& page = wall->texel_pages[0];
    for (std::uint32_t texel = page.base; texel < page.base + page.width * page.height; ++texel) {
        bool all_hidden = true;
        for (double du : {0.0, 1.0})
            for (double dv : {0.0, 1.0}) all_hidden &= hidden(texel_centre(*wall, half, draws[0].world_from_model, texel, du, dv));
        if (!all_hidden) continue;
        ++shadowed;
        EXPECT_EQ(attention.texel(1, texel), 0.0) << "wall texel " << texel << " is behind the cube";
    }
    EXPECT_GT(shadowed, 100);
    EXPECT_GT(attention.texels_attended(1), 500u);
}

TEST_F(FovealAttention, BooksBalanceOverASession) {
    auto room = std::make_shared<SceneData>(make_demo_room());
    DrawList draws(1);
    draws[0].model = renderer_->add_model(room);
    draws[0].object_id = 7;
    GazeHitLookup lookup(*renderer_, kPinhole);
    FovealSplatter splatter(*renderer_, {}, 0.02, 16);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<GazeQuery> queries;
    std::vector<double> weights;
    for (int i = 0; i < 150; ++i) {
        const Eigen::Vector3d eye(0.8 + 2.4 * unit(rng), 1.6, 0.8 + 4.4 * unit(rng));
        GazeQuery q{{-50 + 1380 * unit(rng), 360 * unit(rng) + 100}, unit(rng) > 0.1, true,
                    look_at(eye, {2.0, 1.2, 3.0}, {0, -1, 0})};
        queries.push_back(q);
        weights.push_back(0.004 + 0.008 * unit(rng));  // uneven sample durations
    }
    const auto hits = lookup.lookup(queries, draws);
    AttentionAccumulator attention;
    splatter.accumulate(queries, hits, weights, draws, attention);
    double hit_weight = 0, all_weight = 0;
    int hit_count = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        all_weight += weights[i];
        if (hits[i].status == GazeStatus::hit) hit_weight += weights[i], ++hit_count;
    }
    ASSERT_GT(hit_count, 100);
    ASSERT_LT(hit_count, 150);  // invalid gaze and gaze outside the image are in the mix
    EXPECT_NEAR(total(attention, 7), hit_weight, 1e-6 * hit_weight);  // texels hold floats
    EXPECT_NEAR(attention.attributed(), hit_weight, 1e-12);
    EXPECT_NEAR(attention.attributed() + attention.unattributed(), all_weight, 1e-12);
}

TEST(FovealWeightingSettings, BadSettingsAreRefusedWithTheReason) {
    auto message = [](FovealWeighting w) {
        try {
            validate(w);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(message({}), "");
    EXPECT_NE(message({1.0, 3.0, 30}).find("odd number"), std::string::npos);
    EXPECT_NE(message({0.0, 3.0, 31}).find("positive"), std::string::npos);
    EXPECT_NE(message({std::nan(""), 3.0, 31}).find("positive"), std::string::npos);
    EXPECT_NE(message({30.0, 3.0, 31}).find("160"), std::string::npos);
}

}  // namespace
}  // namespace a4d
