// The bundled walking person: human-sized and standing on the floor, a skin whose weights are
// sound, a clip that really walks (the feet swing, the loop closes) with only what a joint
// stream can carry, and the GPU's skinned ID pass drawing exactly the CPU-posed triangles that
// Embree casts on.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/gaze/embree_scene.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

int node_named(const SceneData& model, const std::string& name) {
    for (std::size_t n = 0; n < model.nodes.size(); ++n)
        if (model.nodes[n].name == name) return static_cast<int>(n);
    return -1;
}

// A node's origin in the model frame under the given local transforms.
Eigen::Vector3d node_origin(const SceneData& model, const std::vector<Eigen::Matrix4d>& locals, int node) {
    Eigen::Matrix4d global = Eigen::Matrix4d::Identity();
    for (int n = node; n >= 0; n = model.nodes[static_cast<std::size_t>(n)].parent) global = locals[static_cast<std::size_t>(n)] * global;
    return global.topRightCorner<3, 1>();
}

TEST(WalkingFigure, IsHumanSizedWithItsFeetOnTheFloorFacingZ) {
    const SceneData figure = make_walking_figure();
    const Eigen::AlignedBox3d box = figure.bounds();
    std::printf("walking figure: %u triangles, %zu vertices, %zu nodes; bounds (%.3f %.3f %.3f) to (%.3f %.3f %.3f)\n",
                figure.triangle_count, figure.vertices.size(), figure.nodes.size(), box.min().x(), box.min().y(), box.min().z(),
                box.max().x(), box.max().y(), box.max().z());
    EXPECT_GE(box.sizes().y(), 1.6);
    EXPECT_LE(box.sizes().y(), 1.9);
    EXPECT_NEAR(box.min().y(), 0.0, 1e-6);
    EXPECT_NEAR(box.center().x(), 0.0, 1e-6);  // left and right are mirror images
    EXPECT_GT(box.max().z(), -box.min().z() + 0.05) << "the toes point along +z";
    EXPECT_GE(figure.triangle_count, 200u);
    EXPECT_LE(figure.triangle_count, 600u);

    // One skin over all joints, names unique (a joint stream addresses joints by name).
    ASSERT_EQ(figure.skins.size(), 1u);
    EXPECT_EQ(figure.skins[0].joints.size(), 15u);
    std::set<std::string> names;
    for (const Node& node : figure.nodes) names.insert(node.name);
    EXPECT_EQ(names.size(), figure.nodes.size());
    for (const char* joint : {"hips", "spine", "chest", "neck", "head", "left_upper_arm", "right_lower_arm", "left_upper_leg",
                              "right_lower_leg", "left_foot", "right_foot"})
        EXPECT_GE(node_named(figure, joint), 0) << joint;
    // The left foot (+x) is the figure's left when it faces +z with y up.
    EXPECT_GT(node_origin(figure, rest_locals(figure), node_named(figure, "left_foot")).x(), 0.05);

    // Inverse bind matrices are joint_from_model in the bind pose: each joint's matrix is the
    // identity in the rest pose, so pose_model leaves the mesh where it was built.
    const auto rest = pose_model(figure, rest_locals(figure));
    for (const Eigen::Matrix4f& m : rest->joint_matrices[0]) EXPECT_TRUE(m.isIdentity(1e-6f));
    double moved = 0;
    for (std::size_t v = 0; v < figure.vertices.size(); ++v)
        moved = std::max(moved, double((rest->positions[v] - Eigen::Vector3f(figure.vertices[v].position)).norm()));
    EXPECT_LT(moved, 1e-6);
}

TEST(WalkingFigure, EveryVertexWeightSetSumsToOne) {
    const SceneData figure = make_walking_figure();
    ASSERT_EQ(figure.vertex_skins.size(), figure.vertices.size());
    ASSERT_EQ(figure.parts.size(), 3u);
    for (const Part& part : figure.parts) EXPECT_EQ(part.skin, 0);
    int blended = 0;
    double worst = 0;
    for (const VertexSkin& skin : figure.vertex_skins) {
        double sum = 0;
        int used = 0;
        for (int c = 0; c < 4; ++c) {
            EXPECT_GE(skin.weights[c], 0.0f);
            if (skin.weights[c] > 0) {
                ++used;
                EXPECT_LT(skin.joints[c], figure.skins[0].joints.size());
            }
            sum += skin.weights[c];
        }
        worst = std::max(worst, std::abs(sum - 1));
        blended += used == 2;
    }
    std::printf("weights: worst |sum - 1| = %.3g; %d of %zu vertices blend two joints\n", worst, blended, figure.vertices.size());
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(blended, 100) << "knees, elbows, hips and ankles blend their two joints";
}

// A wearer's figure: a hit on it names the face, the rest of the head or the body (its nodes'
// names), the face being the head's front (+z) side, where kFigureEyes sits 2 cm in front of.
TEST(WalkingFigure, ItsFaceHeadAndBodyAreNodesOfTheirOwn) {
    const SceneData figure = make_walking_figure();
    std::map<std::string, const Part*> by_node;
    for (const Part& part : figure.parts) by_node[figure.nodes[static_cast<std::size_t>(part.node)].name] = &part;
    ASSERT_EQ(by_node.size(), 3u);
    ASSERT_TRUE(by_node.count("face") && by_node.count("head_and_neck") && by_node.count("body"));
    const Part& face = *by_node["face"];
    EXPECT_EQ(face.index_count, 12u) << "the head box's front side: two rows of two triangles";
    for (std::uint32_t v = 0; v < face.vertex_count; ++v) {
        const Vertex& vertex = figure.vertices[static_cast<std::size_t>(face.vertex_offset) + v];
        EXPECT_GT(vertex.position[2], 0.085f);
        EXPECT_LT(vertex.position[2], kFigureEyes[2] - 0.015);
        EXPECT_GE(vertex.position[1], 1.55f - 1e-6f);
        EXPECT_LE(vertex.position[1], 1.75f + 1e-6f);
    }
    EXPECT_GT(kFigureEyes[1], 1.55);
    EXPECT_LT(kFigureEyes[1], 1.75);
}

TEST(WalkingFigure, ItsWalkSwingsTheFeetAndLoops) {
    const SceneData figure = make_walking_figure();
    ASSERT_EQ(figure.animations.size(), 1u);
    const Animation& walk = figure.animations[0];
    EXPECT_EQ(walk.name, "Walk");
    EXPECT_NEAR(walk.duration, 1.1, 1e-12);
    // A joint stream carries rotations only: the one translation channel is the root's bob.
    const int hips = node_named(figure, "hips");
    int rotations = 0;
    for (const AnimationChannel& channel : walk.channels) {
        EXPECT_EQ(walk.samplers[static_cast<std::size_t>(channel.sampler)].interpolation, AnimationSampler::Interpolation::linear);
        if (channel.path == AnimationChannel::Path::rotation) ++rotations;
        else EXPECT_EQ(channel.node, hips) << "only the hips may be translated";
    }
    EXPECT_GE(rotations, 10);

    const int left = node_named(figure, "left_foot"), right = node_named(figure, "right_foot");
    double lo = 1e9, hi = -1e9, lowest_sole = 1e9, highest_sole = -1e9, worst_edge = 0;
    const auto rest = pose_model(figure, rest_locals(figure));
    for (int i = 0; i <= 110; ++i) {
        const double t = walk.duration * i / 110;
        const auto locals = animated_locals(figure, 0, t);
        const double split = node_origin(figure, locals, left).z() - node_origin(figure, locals, right).z();
        lo = std::min(lo, split);
        hi = std::max(hi, split);
        const auto pose = pose_model(figure, locals);
        double sole = 1e9;
        for (const Eigen::Vector3f& p : pose->positions) sole = std::min(sole, double(p.y()));
        lowest_sole = std::min(lowest_sole, sole);
        highest_sole = std::max(highest_sole, sole);
        // Blended skinning bends the boxes without tearing them: no edge stretches or shrinks far
        // (a wrong inverse bind matrix or weight scatters vertices by tens of centimetres).
        for (std::size_t k = 0; k + 2 < figure.indices.size(); k += 3)
            for (int e = 0; e < 3; ++e) {
                const std::uint32_t a = figure.indices[k + e], b = figure.indices[k + (e + 1) % 3];
                const double bind = (rest->positions[a] - rest->positions[b]).norm();
                const double posed = (pose->positions[a] - pose->positions[b]).norm();
                worst_edge = std::max(worst_edge, std::abs(posed / bind - 1));
            }
    }
    std::printf("walk: left - right ankle along z from %.3f to %.3f m (swing %.3f m); lowest point of the body from %.3f to %.3f m; "
                "worst edge length change %.1f%%\n",
                lo, hi, hi - lo, lowest_sole, highest_sole, 100 * worst_edge);
    EXPECT_GT(hi - lo, 0.3);
    EXPECT_GT(hi, 0.15);
    EXPECT_LT(lo, -0.15);
    EXPECT_GT(lowest_sole, -0.03) << "the feet do not sink into the floor";
    EXPECT_LT(highest_sole, 0.03) << "one foot is always near the floor";
    EXPECT_LT(worst_edge, 0.25);

    // The loop closes: the end of the clip is its start.
    const auto start = pose_model(figure, animated_locals(figure, 0, 0.0));
    const auto end = pose_model(figure, animated_locals(figure, 0, walk.duration));
    double gap = 0;
    for (std::size_t v = 0; v < start->positions.size(); ++v) gap = std::max(gap, double((start->positions[v] - end->positions[v]).norm()));
    EXPECT_LT(gap, 1e-6);
}

using WalkingFigureRender = test::RenderingTest;

// The ID pass deforms the figure on the GPU; Embree casts on the CPU-posed copy. Where both see
// it they name the same triangle at the same depth, and the colour shows the shirt and trousers.
TEST_F(WalkingFigureRender, TheGpuDrawsTheCpuPosedTriangles) {
    auto figure = std::make_shared<SceneData>(make_walking_figure());
    DrawInstance person;
    person.model = renderer_->add_model(figure);
    person.object_id = 5;
    person.category = static_cast<std::uint8_t>(Category::human);
    const PinholeIntrinsics k{300, 300, 159.5, 119.5, 0, 320, 240};
    for (double fraction : {0.1, 0.35, 0.6, 0.85}) {
        const double time = fraction * figure->animations[0].duration;
        person.pose = pose_model(*figure, animated_locals(*figure, 0, time));
        const SceneData posed = posed_copy(*figure, *person.pose);
        EmbreeScene embree;
        embree.add(posed, Eigen::Isometry3d::Identity());
        embree.commit();
        const Eigen::AlignedBox3d box = posed.bounds();
        RenderView view;
        view.intrinsics = k;
        // From the front-left, a little above: both legs and arms are in view.
        view.world_from_camera = look_at(box.center() + Eigen::Vector3d(1.2, 0.4, 2.6), box.center(), {0, -1, 0});
        view.near = 0.05;
        view.colour = true;
        const IdPatch image = renderer_->render_full(view, {person});
        int covered = 0, compared = 0, same = 0, depth_outliers = 0, shirt = 0, trousers = 0, disagree_coverage = 0;
        for (std::uint32_t row = 0; row < k.height; ++row) {
            for (std::uint32_t column = 0; column < k.width; ++column) {
                const std::size_t i = image.index(column, row);
                const bool drawn = image.object[i] != gpu::kNoId;
                covered += drawn;
                if (drawn) {
                    const std::uint32_t c = image.colour[i];
                    auto near = [&](int r, int g, int b) {
                        return std::abs(int(c & 0xFF) - r) <= 2 && std::abs(int((c >> 8) & 0xFF) - g) <= 2 && std::abs(int((c >> 16) & 0xFF) - b) <= 2;
                    };
                    shirt += near(40, 110, 175);
                    trousers += near(55, 55, 70);
                }
                if (row % 2 || column % 2) continue;
                const auto ray = embree.cast_pixel(k, view.world_from_camera, column, row);
                if (drawn != ray.hit) ++disagree_coverage;
                if (!drawn || !ray.hit) continue;
                ++compared;
                EXPECT_EQ(image.object[i], 5u);
                EXPECT_EQ(image.category[i], static_cast<std::uint8_t>(Category::human));
                if (ray.primitive != image.primitive[i]) continue;
                ++same;
                const double z = ray.distance * pixel_direction(k, column, row).normalized().z();
                if (std::abs(image.depth_z[i] - z) > 1e-4 * ray.distance) ++depth_outliers;
            }
        }
        std::printf("figure at %.3f s: %d pixels drawn (%d shirt, %d trousers); %d of %d sampled pixels the oracle's triangle, %d off "
                    "in depth, %d differ in coverage\n",
                    time, covered, shirt, trousers, same, compared, depth_outliers, disagree_coverage);
        EXPECT_GT(compared, 1500);
        EXPECT_GE(same, compared * 99 / 100);
        EXPECT_EQ(depth_outliers, 0);
        EXPECT_LE(disagree_coverage, compared / 100);  // only silhouette pixels may differ
        EXPECT_GT(shirt, covered / 6);
        EXPECT_GT(trousers, covered / 6);
    }
}

}  // namespace
}  // namespace a4d
