// Gaze hits through the ID pass: exact points on analytic scenes (through a distorted camera),
// occluders, every status, and agreement with Embree on real models.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "brute_force_ray_caster.hpp"
#include "attention4d/gaze/embree_scene.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

const CalibratedCamera kTobiiLike{{911.3, 910.8, 961.2, 541.7, 0, 1920, 1080}, {-0.052, 0.083, 0.0006, -0.0003, -0.041}};

using GazeHits = test::RenderingTest;

TEST_F(GazeHits, AnalyticScenesAreHitExactly) {
    // A plane, a cube and a sphere about 2 m in front of a camera with a real lens.
    auto plane = std::make_shared<SceneData>(make_textured_quad(1.5, 64));
    auto cube = std::make_shared<SceneData>(make_cube(0.25, true));
    auto sphere = std::make_shared<SceneData>(make_sphere_mesh(4000, 0.3));
    DrawList draws(3);
    draws[0].model = renderer_->add_model(plane);
    draws[0].object_id = 10;
    draws[0].world_from_model.translation() = Eigen::Vector3d(0, 0, 2.6);
    draws[1].model = renderer_->add_model(cube);
    draws[1].object_id = 11;
    draws[1].category = static_cast<std::uint8_t>(Category::object);
    draws[1].world_from_model.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    draws[1].world_from_model.translation() = Eigen::Vector3d(-0.5, 0.1, 2.0);
    draws[2].model = renderer_->add_model(sphere);
    draws[2].object_id = 12;
    draws[2].world_from_model.translation() = Eigen::Vector3d(0.5, -0.1, 2.0);
    const std::vector<std::shared_ptr<const SceneData>> models{plane, cube, sphere};

    GazeHitLookup lookup(*renderer_, kTobiiLike);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(500, 1420), v(250, 830);  // inside the plane behind
    std::vector<GazeQuery> queries;
    for (int i = 0; i < 300; ++i) queries.push_back({{u(rng), v(rng)}, true, true, Pose::Identity()});
    const auto hits = lookup.lookup(queries, draws);
    int checked = 0, occluder_hits = 0;
    double worst = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const Eigen::Vector3d ray = pixel_to_ray(kTobiiLike, queries[i].pixel);
        std::optional<oracle::ExactHit> nearest;
        std::size_t nearest_draw = 0;
        for (std::size_t d = 0; d < draws.size(); ++d) {
            auto h = oracle::cast_exact(*models[d], draws[d].world_from_model, Eigen::Vector3d::Zero(), ray);
            if (h && (!nearest || h->distance < nearest->distance)) {
                nearest = h;
                nearest_draw = d;
            }
        }
        ASSERT_TRUE(nearest.has_value()) << "every ray meets the plane behind";
        if (nearest->edge_margin < 1e-3) continue;  // a silhouette: either answer is right
        ++checked;
        ASSERT_EQ(hits[i].status, GazeStatus::hit);
        EXPECT_EQ(hits[i].object_id, draws[nearest_draw].object_id);
        EXPECT_EQ(hits[i].primitive, nearest->primitive);
        const Eigen::Vector3d expected = nearest->distance * ray.normalized();
        worst = std::max(worst, (hits[i].world_point - expected).norm());
        EXPECT_NEAR(hits[i].distance, nearest->distance, 1e-5);
        EXPECT_NEAR((hits[i].uv - nearest->uv).norm(), 0.0, 1e-6);
        occluder_hits += nearest_draw != 0;
        // Independently of the oracle: a point on the plane lies at z = 2.6 and inside it.
        if (nearest_draw == 0) {
            EXPECT_NEAR(hits[i].world_point.z(), 2.6, 1e-9);
            EXPECT_LE(std::abs(hits[i].model_point.x()), 1.5 + 1e-9);
        }
    }
    std::printf("%d exact hits checked (%d on the cube or sphere in front of the plane), worst point error %.2e m\n", checked,
                occluder_hits, worst);
    EXPECT_GT(checked, 250);
    EXPECT_GT(occluder_hits, 20);
    EXPECT_LT(worst, 1e-5);
}

TEST_F(GazeHits, EverySampleGetsAStatus) {
    auto plane = std::make_shared<SceneData>(make_textured_quad(0.5, 16));
    DrawList draws(1);
    draws[0].model = renderer_->add_model(plane);
    draws[0].world_from_model.translation() = Eigen::Vector3d(0, 0, 2.0);
    GazeHitLookup lookup(*renderer_, kTobiiLike);
    const std::vector<GazeQuery> queries = {
        {normalized_to_pixel({0.5, 0.5}, 1920, 1080), true, true, Pose::Identity()},  // centre: the plane
        {{100, 100}, true, true, Pose::Identity()},                                   // beside the small plane: nothing
        {{960, 540}, false, true, Pose::Identity()},                                  // a blink
        {{960, 540}, true, false, Pose::Identity()},                                  // no pose yet
        {{-40, 540}, true, true, Pose::Identity()},                                   // off the image
        {{960, std::nan("")}, true, true, Pose::Identity()},                          // garbage
    };
    const auto hits = lookup.lookup(queries, draws);
    ASSERT_EQ(hits.size(), queries.size());
    EXPECT_EQ(hits[0].status, GazeStatus::hit);
    EXPECT_NEAR(hits[0].distance, 2.0, 1e-3);
    EXPECT_EQ(hits[1].status, GazeStatus::miss);
    EXPECT_EQ(hits[2].status, GazeStatus::invalid_gaze);
    EXPECT_EQ(hits[3].status, GazeStatus::no_pose);
    EXPECT_EQ(hits[4].status, GazeStatus::outside_image);
    EXPECT_EQ(hits[5].status, GazeStatus::invalid_gaze);
    EXPECT_STREQ(to_string(GazeStatus::outside_image), "outside_image");
    // Tobii's normalized (0, 0) is the image corner, half a pixel before pixel (0, 0)'s centre.
    EXPECT_TRUE(normalized_to_pixel({0, 0}, 1920, 1080).isApprox(Eigen::Vector2d(-0.5, -0.5)));
}

// 10,000 random gaze rays on real models, against Embree casting the same rays.
class GazeOnRealModels : public GazeHits, public ::testing::WithParamInterface<const char*> {};

TEST_P(GazeOnRealModels, AgreeWithEmbree) {
    A4D_REQUIRE_DATA(std::string("models/") + GetParam(), path);
    auto model = std::make_shared<SceneData>(load_gltf(path));
    DrawList draws(1);
    draws[0].model = renderer_->add_model(model);
    draws[0].object_id = 1;
    EmbreeScene embree;
    embree.add(*model, Eigen::Isometry3d::Identity());
    embree.commit();
    const Eigen::AlignedBox3d box = model->bounds();
    const double radius = 0.5 * box.diagonal().norm();
    const CalibratedCamera camera{{400, 400, 319.5, 239.5, 0, 640, 480}, {-0.05, 0.02, 0.0005, -0.0002, 0.0}};
    GazeHitLookup lookup(*renderer_, camera, radius * 0.01);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<GazeQuery> queries;
    for (int i = 0; i < 10000; ++i) {
        // Cameras around the model looking at its middle, gaze anywhere in the central image.
        const double a = 2 * 3.14159265 * unit(rng), e = -0.4 + 0.8 * unit(rng);
        const Eigen::Vector3d eye = box.center() + 2.2 * radius * Eigen::Vector3d(std::cos(a) * std::cos(e), std::sin(e), std::sin(a) * std::cos(e));
        queries.push_back({{120 + 400 * unit(rng), 90 + 300 * unit(rng)}, true, true, look_at(eye, box.center(), {0, -1, 0})});
    }
    const auto hits = lookup.lookup(queries, draws);
    int same = 0, both = 0, disagree = 0, point_outliers = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const Eigen::Vector3d direction = queries[i].world_from_camera.linear() * pixel_to_ray(camera, queries[i].pixel);
        const auto ray = embree.cast(queries[i].world_from_camera.translation(), direction);
        const bool ours = hits[i].status == GazeStatus::hit;
        if (ours != ray.hit || (ours && hits[i].primitive != ray.primitive)) {
            ++disagree;
        } else {
            ++same;
        }
        if (ours && ray.hit) {
            ++both;
            if (std::abs(hits[i].distance - ray.distance) > 1e-4 * ray.distance && hits[i].primitive == ray.primitive) ++point_outliers;
        }
    }
    std::printf("%s: %d of 10000 rays agree with Embree (%d disagree: silhouettes), %d hit by both, %d point outliers\n", GetParam(),
                same, disagree, both, point_outliers);
    EXPECT_GE(same, 9990);
    EXPECT_EQ(point_outliers, 0);
}

INSTANTIATE_TEST_SUITE_P(SharedData, GazeOnRealModels, ::testing::Values("FlightHelmet/FlightHelmet.gltf", "DepthOfFieldExample.glb"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             return std::filesystem::path(info.param).stem().string();
                         });

}  // namespace
}  // namespace a4d

#include "attention4d/gaze/attention_texture.hpp"

namespace a4d {
namespace {

// Hit counting: the books balance, a fixation makes a peak where it looked, and a texel behind
// an occluder receives nothing.
TEST_F(GazeHits, AttentionIsConservedPeaksAtTheFixationAndSkipsOccludedTexels) {
    auto plane = std::make_shared<SceneData>(make_textured_quad(1.0, 64));
    auto box = std::make_shared<SceneData>(make_cube(0.15, true));
    DrawList draws(2);
    draws[0].model = renderer_->add_model(plane);
    draws[0].object_id = 1;
    draws[0].world_from_model.translation() = Eigen::Vector3d(0, 0, 2.0);
    draws[1].model = renderer_->add_model(box);
    draws[1].object_id = 2;
    draws[1].world_from_model.translation() = Eigen::Vector3d(0.3, 0.0, 1.5);  // in front of the plane, to the right
    const CalibratedCamera pinhole{{800, 800, 639.5, 359.5, 0, 1280, 720}, {}};
    GazeHitLookup lookup(*renderer_, pinhole);

    // A 0.5 s fixation (100 Hz) on the plane at (-0.4, -0.2) m with 0.3° of noise, then a scan
    // across the image that crosses the box.
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(0.0, 0.3 * 3.14159265 / 180);
    std::vector<GazeQuery> queries;
    const Eigen::Vector3d target(-0.4, -0.2, 2.0);
    for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d ray = target / target.z() + Eigen::Vector3d(noise(rng), noise(rng), 0);
        queries.push_back({project(pinhole.intrinsics, ray), true, true, Pose::Identity()});
    }
    for (int i = 0; i < 150; ++i) queries.push_back({{100.0 + 7.0 * i, 360.0}, true, true, Pose::Identity()});
    const auto hits = lookup.lookup(queries, draws);
    AttentionAccumulator attention;
    for (const auto& hit : hits) attention.add(hit, 0.01);

    // Mass: every sample's 10 ms is attributed or not, nothing lost or made up.
    double texture_sum = 0;
    for (std::uint32_t object : attention.object_ids()) texture_sum += attention.object_seconds(object);
    EXPECT_NEAR(texture_sum, attention.attributed(), 1e-6 * attention.attributed());  // texels hold floats, the books double
    EXPECT_NEAR(attention.attributed() + attention.unattributed(), 0.01 * queries.size(), 1e-12);

    // The peak of the plane's page is where the fixation was: UV of (-0.4, -0.2) on a 2 m quad.
    const std::vector<float> page = attention.page_image(1, *plane, 0);
    const auto peak = std::max_element(page.begin(), page.end()) - page.begin();
    const double peak_u = (peak % 64 + 0.5) / 64, peak_v = (peak / 64 + 0.5) / 64;
    std::printf("attention peak at uv (%.3f, %.3f), expected (0.300, 0.400); box got %.2f s\n", peak_u, peak_v,
                attention.object_seconds(2));
    EXPECT_NEAR(peak_u, 0.3, 0.03);
    EXPECT_NEAR(peak_v, 0.4, 0.03);

    // Occlusion: the plane texels straight behind the box (seen from the camera) got nothing,
    // although the scan crossed them; the box got the samples instead.
    ASSERT_TRUE(attention.has_object(2));
    int behind_checked = 0;
    for (std::size_t i = 52; i + 2 < hits.size(); ++i) {
        // Well inside the box's shadow: the two scan samples on each side hit the box too (a
        // texel is 3 cm, two samples; at the silhouette a texel is shared with plane hits).
        bool inside = true;
        for (std::size_t j = i - 2; j <= i + 2; ++j) inside &= hits[j].status == GazeStatus::hit && hits[j].object_id == 2;
        if (!inside) continue;
        const GazeHit& hit = hits[i];
        ++behind_checked;
        // Where this ray would have met the plane: z = 2.
        const Eigen::Vector3d behind = hit.ray * (2.0 / hit.ray.z());
        const double u = (behind.x() + 1.0) / 2.0, v = (behind.y() + 1.0) / 2.0;
        const std::uint32_t texel = plane->texel_pages[0].base + std::uint32_t(v * 64) * 64 + std::uint32_t(u * 64);
        EXPECT_EQ(attention.texel(1, texel), 0.0) << "texel " << texel << " behind the box";
    }
    EXPECT_GT(behind_checked, 10);
}

}  // namespace
}  // namespace a4d
