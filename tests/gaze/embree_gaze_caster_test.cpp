// The feature baseline's gaze caster (Embree rays on the CPU) against the ID-pass lookup on the
// same queries: the demo room with a rigid object in it through a distorted camera, and a skinned
// person in three poses of its clip. Both must name the same object and triangle and put the
// point in the same place (the silhouette pixels, where a ray grazes an edge, may differ).
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/gaze/embree_gaze_caster.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

using EmbreeGazeCasting = test::RenderingTest;

struct Agreement {
    int hits = 0, same = 0, differ = 0, point_outliers = 0, texel_differ = 0;
    double worst_point = 0;  // metres, where both name the same triangle
};

Agreement compare(const std::vector<GazeHit>& ours, const std::vector<GazeHit>& reference) {
    Agreement a;
    for (std::size_t i = 0; i < ours.size(); ++i) {
        const GazeHit& e = ours[i];
        const GazeHit& r = reference[i];
        a.hits += r.status == GazeStatus::hit;
        if (e.status != r.status || e.object_id != r.object_id || (r.status == GazeStatus::hit && e.primitive != r.primitive)) {
            ++a.differ;
            continue;
        }
        ++a.same;
        if (r.status != GazeStatus::hit) continue;
        EXPECT_EQ(e.draw, r.draw);
        EXPECT_EQ(e.category, r.category);
        EXPECT_EQ(e.part, r.part);
        a.texel_differ += e.texel != r.texel;
        const double error = (e.world_point - r.world_point).norm();
        a.worst_point = std::max(a.worst_point, error);
        if (error > 1e-6 * r.distance || (e.model_point - r.model_point).norm() > 1e-6 * r.distance) ++a.point_outliers;
        EXPECT_NEAR(e.distance, r.distance, 1e-6 * r.distance);
    }
    return a;
}

TEST_F(EmbreeGazeCasting, AgreesWithTheIdPassInTheRoom) {
    DrawList draws(2);
    draws[0].model = renderer_->add_model(std::make_shared<SceneData>(make_demo_room()));
    draws[1].model = renderer_->add_model(std::make_shared<SceneData>(make_cube(0.3, true)));
    draws[1].object_id = 7;
    draws[1].category = static_cast<std::uint8_t>(Category::object);
    draws[1].world_from_model.translation() = Eigen::Vector3d(2.0, 1.0, 3.2);
    // The same cube elsewhere at other times: rigid objects are cast where the sample's scene has them.
    DrawList moved = draws;
    moved[1].world_from_model.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 0.3).normalized()).toRotationMatrix();
    moved[1].world_from_model.translation() = Eigen::Vector3d(1.6, 1.3, 2.8);
    const CalibratedCamera camera{{500, 500, 319.5, 239.5, 0, 640, 480}, {-0.05, 0.02, 0.0005, -0.0002, 0.0}};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<GazeQuery> queries;
    for (int i = 0; i < 3000; ++i) {
        const Eigen::Vector3d eye(0.6 + 2.8 * unit(rng), 1.2 + 0.6 * unit(rng), 0.8 + 4.4 * unit(rng));
        const Eigen::Vector3d target(1.6 + 0.8 * unit(rng), 0.8 + 0.6 * unit(rng), 2.6 + 1.2 * unit(rng));
        GazeQuery query{{unit(rng) * 639, unit(rng) * 479}, true, true, look_at(eye, target, {0, -1, 0})};
        query.draws = i % 2 ? &moved : &draws;
        queries.push_back(query);
    }
    queries[0].valid_gaze = false;
    queries[1].has_pose = false;
    queries[2].pixel = {-3, 10};
    GazeHitLookup lookup(*renderer_, camera);
    EmbreeGazeCaster caster(renderer_->scene(), camera);
    const Agreement a = compare(caster.lookup(queries, draws), lookup.lookup(queries, draws));
    int on_cube = 0;
    for (const GazeHit& hit : caster.lookup(queries, draws)) on_cube += hit.status == GazeStatus::hit && hit.object_id == 7;
    std::printf("room: %d of %zu queries agree (%d differ), %d hits (%d on the cube), worst point %.2g m, %d point outliers, %d texels differ\n",
                a.same, queries.size(), a.differ, a.hits, on_cube, a.worst_point, a.point_outliers, a.texel_differ);
    // Measured: 3000 of 3000 agree (721 on the cube), 2 texels differ; the points agree exactly,
    // both casters ending in the same double-precision intersection with the triangle.
    EXPECT_GE(a.same, 2990);
    EXPECT_GT(on_cube, 300);
    EXPECT_EQ(a.point_outliers, 0);
    EXPECT_LT(a.worst_point, 1e-5);
    EXPECT_LE(a.texel_differ, 3);  // the shader computes the texel in float
}

TEST_F(EmbreeGazeCasting, AgreesWithTheIdPassOnAPosedPerson) {
    A4D_REQUIRE_DATA("models/CesiumMan.glb", path);
    auto model = std::make_shared<SceneData>(load_gltf(path));
    DrawList draws(1);
    draws[0].model = renderer_->add_model(model);
    draws[0].object_id = 9;
    draws[0].category = static_cast<std::uint8_t>(Category::human);
    const CalibratedCamera camera{{300, 300, 159.5, 119.5, 0, 320, 240}, {}};
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> unit(0, 1);
    // Three poses of the clip, and the rest pose (an instance without a pose).
    std::vector<DrawList> scenes;
    for (double fraction : {0.15, 0.5, 0.85}) {
        scenes.push_back(draws);
        scenes.back()[0].pose = pose_model(*model, animated_locals(*model, 0, fraction * model->animations[0].duration));
    }
    scenes.push_back(draws);
    // Cameras around each pose's posed bounds, gaze near the middle of the image.
    std::vector<Eigen::AlignedBox3d> boxes;
    for (const DrawList& scene : scenes) boxes.push_back(scene[0].pose ? posed_copy(*model, *scene[0].pose).bounds() : model->bounds());
    const double radius = 0.5 * boxes.back().diagonal().norm();
    std::vector<GazeQuery> queries;
    for (int i = 0; i < 2000; ++i) {
        const Eigen::AlignedBox3d& box = boxes[std::size_t(i) % scenes.size()];
        const double a = 2 * 3.14159265 * unit(rng), e = -0.4 + 0.8 * unit(rng);
        const Eigen::Vector3d eye = box.center() + 2.6 * radius * Eigen::Vector3d(std::cos(a) * std::cos(e), std::sin(e), std::sin(a) * std::cos(e));
        GazeQuery query{{130 + 60 * unit(rng), 80 + 80 * unit(rng)}, true, true, look_at(eye, box.center(), {0, -1, 0})};
        query.draws = &scenes[std::size_t(i) % scenes.size()];
        queries.push_back(query);
    }
    GazeHitLookup lookup(*renderer_, camera, radius * 0.01);
    EmbreeGazeCaster caster(renderer_->scene(), camera, radius * 0.01);
    const Agreement a = compare(caster.lookup(queries, draws), lookup.lookup(queries, draws));
    std::printf("person: %d of %zu queries agree (%d differ), %d hits, worst point %.2g m, %d point outliers\n", a.same, queries.size(),
                a.differ, a.hits, a.worst_point, a.point_outliers);
    EXPECT_GT(a.hits, 500);
    EXPECT_GE(a.same, 1980);  // measured: 2000 of 2000 (844 hits)
    EXPECT_EQ(a.point_outliers, 0);
}

}  // namespace
}  // namespace a4d
