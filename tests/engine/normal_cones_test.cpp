// Back faces (normal_cones.hpp, RenderView::cull_back_faces): a cone holds every normal of its
// triangles and says "away" only where every one of them shows its back; a closed single-sided
// mesh rendered without its back faces gives the same image from fewer triangles, with and
// without simplified nodes; an open single-sided surface seen from behind is left out of key
// frames but still hit by gaze views, and a double-sided one is drawn either way; glTF's
// doubleSided is read and written.
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

#include <unistd.h>

#include <gtest/gtest.h>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/normal_cones.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

// One part of a square of side 2 at z = 0, facing +z (counter-clockwise seen from +z), cut into
// side × side quads so that it has many clusters.
SceneData square(std::uint32_t side, bool double_sided) {
    SceneData scene;
    scene.source = "test:square";
    for (std::uint32_t j = 0; j <= side; ++j) {
        for (std::uint32_t i = 0; i <= side; ++i) {
            Vertex v{};
            v.position[0] = static_cast<float>(2.0 * i / side - 1.0);
            v.position[1] = static_cast<float>(2.0 * j / side - 1.0);
            v.color = 0xFF40C080u;
            scene.vertices.push_back(v);
        }
    }
    scene.indices = test::grid_triangles(side);
    Material material;
    material.name = "square";
    material.double_sided = double_sided;
    scene.materials.push_back(material);
    Part part;
    part.index_count = static_cast<std::uint32_t>(scene.indices.size());
    part.vertex_count = static_cast<std::uint32_t>(scene.vertices.size());
    part.material = 0;
    scene.parts.push_back(part);
    finalize_parts(scene);
    assign_texel_pages(scene);
    return scene;
}

std::size_t drawn_pixels(const IdPatch& patch) {
    std::size_t drawn = 0;
    for (std::uint32_t id : patch.object) drawn += id != gpu::kNoId;
    return drawn;
}

TEST(NormalCones, AFlatRunFacesOneWayAndMergedConesHoldEveryNormal) {
    const SceneData flat = square(8, false);
    const Part& part = flat.parts[0];
    const NormalCone cone = cone_of_triangles(flat, part, {flat.indices.data(), flat.indices.size()});
    ASSERT_TRUE(cone.usable());
    EXPECT_NEAR(cone.axis.z(), 1.0, 1e-6);
    EXPECT_NEAR(cone.spread, 0.0, 1e-5);
    EXPECT_NEAR(cone.area, 4.0, 1e-4);
    const Eigen::AlignedBox3d bounds = part.bounds;
    EXPECT_EQ(facing(cone, bounds, {0, 0, 3}), Facing::toward);
    EXPECT_EQ(facing(cone, bounds, {0.5, -0.5, -3}), Facing::away);
    EXPECT_EQ(facing(cone, bounds, {3, 0, 0.1}), Facing::mixed);  // nearly edge-on: not sure for every point
    EXPECT_EQ(facing(cone, bounds, {0, 0, -0.1}), Facing::mixed);  // too close to say for the whole square

    // Two runs at right angles: the merged cone holds both normals, and is too wide for anything
    // seen from where one of them faces the eye.
    NormalCone up, side;
    up.axis = {0, 0, 1}, side.axis = {1, 0, 0};
    up.area = side.area = 1;
    up.spread = side.spread = 0.1f;
    up.sin_spread = side.sin_spread = std::sin(0.1f);
    const NormalCone both[2] = {up, side};
    const NormalCone merged = merge_cones(both);
    ASSERT_TRUE(merged.usable());
    for (const NormalCone& c : both) {
        const float angle = std::acos(std::clamp(merged.axis.dot(c.axis), -1.0f, 1.0f));
        EXPECT_LE(angle + c.spread, merged.spread + 1e-5f);
    }
    NormalCone opposite = up;
    opposite.axis = {0, 0, -1};
    const NormalCone facing_both[2] = {up, opposite};
    EXPECT_FALSE(merge_cones(facing_both).usable());
}

class BackFaces : public test::RenderingTest {};

TEST_F(BackFaces, AClosedSingleSidedMeshGivesTheSameImageFromFewerTriangles) {
    auto sphere = std::make_shared<SceneData>(make_sphere_mesh(100'000));
    DrawInstance instance;
    instance.model = renderer_->add_model(sphere);
    instance.object_id = 3;
    for (const double max_pixel_error : {0.0, 0.5}) {
        SCOPED_TRACE(max_pixel_error);
        RenderView both;
        both.intrinsics = {260, 260, 159.5, 119.5, 0, 320, 240};
        both.world_from_camera = look_at({0, 0.3, -2.6}, {0, 0, 0}, {0, -1, 0});
        both.colour = true;
        both.max_pixel_error = max_pixel_error;
        RenderView front = both;
        front.cull_back_faces = true;
        const RenderResult a = renderer_->render(both, {instance}, std::array{PixelRect{0, 0, 320, 240}});
        const RenderResult b = renderer_->render(front, {instance}, std::array{PixelRect{0, 0, 320, 240}});
        std::printf("max pixel error %.1f: triangles drawn %llu with back faces, %llu without (%u clusters and nodes facing away)\n",
                    max_pixel_error, static_cast<unsigned long long>(a.stats.triangles_drawn),
                    static_cast<unsigned long long>(b.stats.triangles_drawn), b.stats.back_facing_culled);
        EXPECT_GT(b.stats.back_facing_culled, 0u);
        EXPECT_LT(b.stats.triangles_drawn, a.stats.triangles_drawn);
        // The full mesh loses most of its far half; simplified nodes there are coarse already.
        if (max_pixel_error == 0) {
            EXPECT_LT(b.stats.triangles_drawn * 10, a.stats.triangles_drawn * 5);
        }
        const IdPatch& x = a.patches[0];
        const IdPatch& y = b.patches[0];
        ASSERT_GT(drawn_pixels(x), 10'000u);
        // The far half is hidden behind the near one: nothing it drew is seen.
        EXPECT_EQ(x.object, y.object);
        EXPECT_EQ(x.colour, y.colour);
        EXPECT_EQ(x.depth_z, y.depth_z);
    }
}

TEST_F(BackFaces, ASingleSidedSurfaceSeenFromBehindIsLeftOutOfKeyFramesOnly) {
    for (const bool double_sided : {false, true}) {
        SCOPED_TRACE(double_sided);
        auto quad = std::make_shared<SceneData>(square(40, double_sided));  // 3,200 triangles, 200 clusters
        DrawInstance instance;
        instance.model = renderer_->add_model(quad);
        instance.object_id = 5;
        RenderView gaze;
        gaze.intrinsics = {200, 200, 79.5, 59.5, 0, 160, 120};
        gaze.world_from_camera = look_at({0.2, 0.1, -3}, {0, 0, 0}, {0, -1, 0});  // behind: the square faces +z
        RenderView key = gaze;
        key.colour = true;
        key.cull_back_faces = true;
        const RenderResult ids = renderer_->render(gaze, {instance}, std::array{PixelRect{0, 0, 160, 120}});
        const RenderResult image = renderer_->render(key, {instance}, std::array{PixelRect{0, 0, 160, 120}});
        EXPECT_GT(drawn_pixels(ids.patches[0]), 2000u);
        if (double_sided) {
            EXPECT_EQ(image.patches[0].object, ids.patches[0].object);
            EXPECT_EQ(image.stats.back_facing_culled, 0u);
        } else {
            EXPECT_EQ(drawn_pixels(image.patches[0]), 0u);
            EXPECT_EQ(image.stats.triangles_drawn, 0u) << "every cluster faces away: none should reach the driver";
        }
        // From the front both are drawn whole.
        key.world_from_camera = look_at({0.2, 0.1, 3}, {0, 0, 0}, {0, -1, 0});
        gaze.world_from_camera = key.world_from_camera;
        EXPECT_EQ(renderer_->render(key, {instance}, std::array{PixelRect{0, 0, 160, 120}}).patches[0].object,
                  renderer_->render(gaze, {instance}, std::array{PixelRect{0, 0, 160, 120}}).patches[0].object);
    }
}

TEST_F(BackFaces, AMirroredInstanceKeepsItsFrontFaces) {
    // A node's negative scale turns the winding on screen around: the instance is drawn with
    // its back faces rather than culled by the wrong side.
    SceneData mirrored = square(40, false);
    mirrored.parts[0].model_from_part.diagonal() << -1, 1, 1, 1;
    auto quad = std::make_shared<SceneData>(std::move(mirrored));
    DrawInstance instance;
    instance.model = renderer_->add_model(quad);
    instance.object_id = 5;
    RenderView key;
    key.intrinsics = {200, 200, 79.5, 59.5, 0, 160, 120};
    key.world_from_camera = look_at({0.2, 0.1, 3}, {0, 0, 0}, {0, -1, 0});
    key.colour = true;
    key.cull_back_faces = true;
    RenderView gaze = key;
    gaze.cull_back_faces = false;
    EXPECT_EQ(renderer_->render(key, {instance}, std::array{PixelRect{0, 0, 160, 120}}).patches[0].object,
              renderer_->render(gaze, {instance}, std::array{PixelRect{0, 0, 160, 120}}).patches[0].object);
}

TEST(DoubleSided, GltfDoubleSidedIsReadAndWritten) {
    const auto folder = std::filesystem::temp_directory_path() / ("a4d_double_sided_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder);
    for (const bool double_sided : {false, true}) {
        const std::string path = (folder / (double_sided ? "two.glb" : "one.glb")).string();
        write_glb(square(4, double_sided), path);
        const SceneData read = load_gltf(path);
        ASSERT_EQ(read.materials.size(), 1u);
        EXPECT_EQ(read.materials[0].double_sided, double_sided);
    }
    std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace a4d
