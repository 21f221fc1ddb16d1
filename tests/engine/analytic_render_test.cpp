// The ID render pass against exact ray casts: a textured quad and a cube at known poses. For
// every pixel whose centre ray hits a triangle clearly inside (away from edges, where either
// answer is right), the texel, object and primitive ids must be exactly what the ray predicts
// and the depth must match to 1e-5 relative.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "brute_force_ray_caster.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

struct Placed {
    std::shared_ptr<const SceneData> model;
    DrawInstance instance;
};

struct Comparison {
    int checked = 0;        // pixels whose exact hit is clear of edges and texel borders
    int mismatched_ids = 0;
    int mismatched_depth = 0;
    int background_checked = 0;
};

// Every clear pixel matched: ids exactly, depth to 1e-5 relative; and enough pixels were clear.
void expect_exact(const Comparison& c, int minimum_checked) {
    EXPECT_GT(c.checked, minimum_checked);
    EXPECT_EQ(c.mismatched_ids, 0);
    EXPECT_EQ(c.mismatched_depth, 0);
}

class AnalyticRender : public test::ValidatedTest {
protected:
    // Renders the placed models and compares every `step`-th pixel with the exact ray cast.
    Comparison compare(const std::vector<Placed>& placed, const PinholeIntrinsics& k, const Pose& world_from_camera, int step) {
        OffscreenRenderer renderer(context());
        DrawList draws;
        for (const auto& p : placed) {
            DrawInstance instance = p.instance;
            instance.model = renderer.add_model(p.model);
            draws.push_back(instance);
        }
        RenderView view;
        view.intrinsics = k;
        view.world_from_camera = world_from_camera;
        view.near = 0.05;
        view.colour = true;
        const IdPatch image = renderer.render_full(view, draws);

        Comparison c;
        for (std::uint32_t row = 0; row < k.height; row += step) {
            for (std::uint32_t column = 0; column < k.width; column += step) {
                const Eigen::Vector3d direction_camera = pixel_direction(k, column, row);
                const Eigen::Vector3d direction = world_from_camera.linear() * direction_camera;
                std::optional<oracle::ExactHit> nearest;
                const Placed* hit_model = nullptr;
                for (const auto& p : placed) {
                    auto hit = oracle::cast_exact(*p.model, p.instance.world_from_model, world_from_camera.translation(), direction);
                    if (hit && (!nearest || hit->distance < nearest->distance)) {
                        nearest = hit;
                        hit_model = &p;
                    }
                }
                const std::size_t i = image.index(column, row);
                if (!nearest) {
                    ++c.background_checked;
                    EXPECT_EQ(image.object[i], gpu::kNoId) << "pixel " << column << "," << row << " should be empty";
                    EXPECT_EQ(image.category[i], 0);
                    EXPECT_FALSE(std::isfinite(image.depth_z[i]));
                    continue;
                }
                // A triangle edge passes within ~1e-3 of the hit's barycentric range, or a texel
                // border within 1% of a texel: both neighbours are valid rasterizations.
                const TexelPage& page = hit_model->model->texel_pages[hit_model->model->parts[0].texel_page];
                const double tu = (nearest->uv.x() - page.uv_origin.x()) / page.uv_extent.x() * page.width;
                const double tv = (nearest->uv.y() - page.uv_origin.y()) / page.uv_extent.y() * page.height;
                const bool near_texel_border = !page.per_triangle &&
                                               (std::abs(tu - std::round(tu)) < 0.01 || std::abs(tv - std::round(tv)) < 0.01);
                if (nearest->edge_margin < 2e-3 || near_texel_border) continue;
                ++c.checked;
                const bool ids_match = image.object[i] == hit_model->instance.object_id &&
                                       image.category[i] == hit_model->instance.category &&
                                       image.primitive[i] == nearest->primitive && image.texel[i] == nearest->texel;
                if (!ids_match) {
                    ++c.mismatched_ids;
                    ADD_FAILURE() << "pixel " << column << "," << row << ": object " << image.object[i] << " primitive "
                                  << image.primitive[i] << " texel " << image.texel[i] << ", expected object "
                                  << hit_model->instance.object_id << " primitive " << nearest->primitive << " texel "
                                  << nearest->texel;
                }
                const double expected_z = nearest->distance * direction_camera.z() / direction_camera.norm();
                if (std::abs(image.depth_z[i] - expected_z) > 1e-5 * expected_z) {
                    ++c.mismatched_depth;
                    ADD_FAILURE() << "pixel " << column << "," << row << ": depth " << image.depth_z[i] << " expected "
                                  << expected_z;
                }
            }
        }
        return c;
    }
};

TEST_F(AnalyticRender, TexturedQuadFacingTheCamera) {
    Placed quad{std::make_shared<SceneData>(make_textured_quad(1.0, 64)), {}};
    quad.instance.object_id = 7;
    quad.instance.world_from_model.translation() = Eigen::Vector3d(0.1, -0.05, 2.0);
    const PinholeIntrinsics k{300, 300, 159.5, 119.5, 0, 320, 240};
    const Comparison c = compare({quad}, k, Pose::Identity(), 3);
    expect_exact(c, 2000);
    EXPECT_GT(c.background_checked, 100);
}

TEST_F(AnalyticRender, TiltedQuadAtAGeneralPose) {
    Placed quad{std::make_shared<SceneData>(make_textured_quad(0.8, 32)), {}};
    quad.instance.object_id = 123456789;
    quad.instance.category = static_cast<std::uint8_t>(Category::object);
    quad.instance.world_from_model.linear() =
        (Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
    quad.instance.world_from_model.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
    const Pose camera = look_at({1.3, 1.6, 1.2}, {1.0, 2.0, 3.0}, {0, -1, 0});
    const PinholeIntrinsics k{280, 260, 150.2, 122.7, 0, 320, 240};
    const Comparison c = compare({quad}, k, camera, 3);
    expect_exact(c, 1000);
}

TEST_F(AnalyticRender, CubeInFrontOfQuadOccludesIt) {
    Placed quad{std::make_shared<SceneData>(make_textured_quad(1.5, 16)), {}};
    quad.instance.object_id = 1;
    quad.instance.world_from_model.translation() = Eigen::Vector3d(0, 0, 4.0);
    Placed cube{std::make_shared<SceneData>(make_cube(0.4, true)), {}};
    cube.instance.object_id = 2;
    cube.instance.category = static_cast<std::uint8_t>(Category::human);
    cube.instance.world_from_model.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    cube.instance.world_from_model.translation() = Eigen::Vector3d(0.2, 0.1, 2.5);
    const PinholeIntrinsics k{320, 320, 159.5, 119.5, 0, 320, 240};
    const Comparison c = compare({quad, cube}, k, Pose::Identity(), 2);
    expect_exact(c, 3000);
}

TEST_F(AnalyticRender, CubeWithoutUvsGetsPerTriangleTexels) {
    Placed cube{std::make_shared<SceneData>(make_cube(0.5, false)), {}};
    ASSERT_TRUE(cube.model->texel_pages[0].per_triangle);
    ASSERT_EQ(cube.model->texel_pages[0].width, 12u);
    cube.instance.object_id = 5;
    cube.instance.world_from_model.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    cube.instance.world_from_model.translation() = Eigen::Vector3d(0, 0, 2.2);
    const PinholeIntrinsics k{300, 300, 159.5, 119.5, 0, 320, 240};
    const Comparison c = compare({cube}, k, Pose::Identity(), 2);
    expect_exact(c, 2000);
}

TEST_F(AnalyticRender, InstancesOfOneModelKeepTheirOwnIds) {
    auto model = std::make_shared<SceneData>(make_cube(0.3, true));
    std::vector<Placed> placed;
    for (int i = 0; i < 3; ++i) {
        Placed p{model, {}};
        p.instance.object_id = 100 + i;
        p.instance.category = static_cast<std::uint8_t>(i + 1);
        p.instance.world_from_model.translation() = Eigen::Vector3d(-0.9 + 0.9 * i, 0, 3.0);
        placed.push_back(p);
    }
    const PinholeIntrinsics k{300, 300, 159.5, 119.5, 0, 320, 240};
    const Comparison c = compare(placed, k, Pose::Identity(), 2);
    expect_exact(c, 1000);
}

// A mesh of several clusters: each draw restarts gl_PrimitiveID, so the ids must still count
// across the whole part; the full frame and a cropped window (which culls clusters) both agree.
TEST_F(AnalyticRender, ClusteredMeshKeepsModelWideTriangleIds) {
    auto sphere = std::make_shared<SceneData>(make_sphere_mesh(6000, 1.0));
    ASSERT_GT(sphere->parts[0].clusters.size(), 4u);
    Placed placed{sphere, {}};
    placed.instance.object_id = 77;
    placed.instance.world_from_model.translation() = Eigen::Vector3d(0, 0, 3.0);
    const PinholeIntrinsics k{260, 260, 159.5, 119.5, 0, 320, 240};
    const Comparison c = compare({placed}, k, Pose::Identity(), 4);
    expect_exact(c, 1500);
    const Comparison window = compare({placed}, crop(k, 190, 60, 48, 40), Pose::Identity(), 1);
    expect_exact(window, 800);
}

TEST_F(AnalyticRender, CroppedWindowCullsClustersOutsideIt) {
    auto sphere = std::make_shared<SceneData>(make_sphere_mesh(20000, 1.0));
    OffscreenRenderer renderer(context());
    DrawInstance instance;
    instance.model = renderer.add_model(sphere);
    instance.world_from_model.translation() = Eigen::Vector3d(0, 0, 3.0);
    RenderView full;
    full.intrinsics = {260, 260, 159.5, 119.5, 0, 320, 240};
    const RenderResult whole = renderer.render(full, {instance});
    RenderView window = full;
    window.intrinsics = crop(full.intrinsics, 200, 100, 16, 16);
    const RenderResult tile = renderer.render(window, {instance});
    EXPECT_EQ(whole.stats.clusters_culled, 0u);
    EXPECT_GT(tile.stats.clusters_culled, sphere->parts[0].clusters.size() / 2);
    EXPECT_LT(tile.stats.triangles_drawn, whole.stats.triangles_drawn / 2);
}

TEST_F(AnalyticRender, ColourTargetSamplesTheBaseColourTexture) {
    auto quad = std::make_shared<SceneData>(make_textured_quad(1.0, 64));
    OffscreenRenderer renderer(context());
    DrawInstance instance;
    instance.model = renderer.add_model(quad);
    instance.world_from_model.translation() = Eigen::Vector3d(0, 0, 3.0);
    RenderView view;
    view.intrinsics = {400, 400, 199.5, 199.5, 0, 400, 400};
    view.colour = true;
    const IdPatch image = renderer.render_full(view, {instance});
    // Centres of checker cells (8 cells across): the colour is the cell's texel colour.
    const TextureImage& texture = quad->textures[0];
    int checked = 0;
    for (int cell_y = 0; cell_y < 8; ++cell_y) {
        for (int cell_x = 0; cell_x < 8; ++cell_x) {
            const double u = (cell_x + 0.5) / 8, v = (cell_y + 0.5) / 8;
            const Eigen::Vector3d point(-1 + 2 * u, -1 + 2 * v, 3.0);
            const Eigen::Vector2d pixel = project(view.intrinsics, point);
            const std::uint32_t column = static_cast<std::uint32_t>(std::lround(pixel.x()));
            const std::uint32_t row = static_cast<std::uint32_t>(std::lround(pixel.y()));
            ASSERT_LT(column, view.intrinsics.width);
            ASSERT_LT(row, view.intrinsics.height);
            ASSERT_EQ(image.colour.size(), std::size_t(view.intrinsics.width) * view.intrinsics.height);
            const std::uint32_t rendered = image.colour[image.index(column, row)];
            const std::size_t texel = (std::size_t(v * 64) * 64 + std::size_t(u * 64)) * 4;
            for (int channel = 0; channel < 3; ++channel) {
                const int expected = texture.rgba[texel + channel];
                const int got = (rendered >> (8 * channel)) & 0xFF;
                EXPECT_NEAR(got, expected, 2) << "cell " << cell_x << "," << cell_y << " channel " << channel;
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 64);
}

}  // namespace
// A camera 5 mm below the demo room's ceiling (where a tracker that lost its way may ask for a
// key frame): the ceiling passes almost through the eye. With lavapipe's anisotropic filtering
// this one frame took minutes; now it renders like any other (the test's timeout guards it) and
// every pixel drawn lands on the room's box, many on the ceiling's plane.
TEST_F(AnalyticRender, ASurfaceMillimetresFromTheEyeRendersLikeAnyOther) {
    OffscreenRenderer renderer(context());
    DrawInstance room;
    room.model = renderer.add_model(std::make_shared<SceneData>(make_demo_room()));
    RenderView view;
    view.intrinsics = {303.77, 303.6, 320.07, 180.23, 0, 640, 360};
    view.world_from_camera = parse_pose("2.12056126 2.595 1.02228291 0.0124168225 -0.136438131 0.990569394 0.00165361373");
    view.colour = true;
    const IdPatch image = renderer.render_full(view, {room});
    int ceiling = 0, inside = 0, drawn = 0;
    for (std::uint32_t row = 0; row < 360; ++row) {
        for (std::uint32_t column = 0; column < 640; ++column) {
            const double z = image.depth_z[image.index(column, row)];
            if (!std::isfinite(z)) continue;
            const Eigen::Vector3d ray(((column - view.intrinsics.cx) / view.intrinsics.fx), (row - view.intrinsics.cy) / view.intrinsics.fy, 1.0);
            const Eigen::Vector3d world = view.world_from_camera * (ray * z);
            ++drawn;
            inside += world.x() > -1e-3 && world.x() < 4.001 && world.y() > -1e-3 && world.y() < 2.601 && world.z() > -1e-3 && world.z() < 6.001;
            ceiling += std::abs(world.y() - 2.6) < 1e-3;
        }
    }
    EXPECT_GT(drawn, 640 * 360 * 3 / 4);  // the rest looks up at the ceiling closer than the near plane
    EXPECT_EQ(inside, drawn);
    EXPECT_GT(ceiling, 1000);
}

}  // namespace a4d
