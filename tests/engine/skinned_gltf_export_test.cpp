// Skinned people written as .glb: the skin, its joint hierarchy and animation clips survive
// write_glb → load_gltf (the same skinned vertices at every time of the clip), and the file
// passes the Khronos glTF-Validator. For the bundled walking figure and for real models.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/engine/skinning.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

// The largest distance between a vertex posed in the original and in the copy read back, over
// every clip at `samples` times across it (parts in the same order, vertices in the same order
// within each part, as write_glb keeps them).
double worst_pose_difference(const SceneData& original, const SceneData& copy, int samples) {
    double worst = 0;
    for (std::size_t a = 0; a < original.animations.size(); ++a) {
        for (int i = 0; i <= samples; ++i) {
            const double t = original.animations[a].duration * i / samples;
            const auto expected = pose_model(original, animated_locals(original, a, t));
            const auto got = pose_model(copy, animated_locals(copy, a, t));
            for (std::size_t p = 0; p < original.parts.size(); ++p) {
                const Part& from = original.parts[p];
                const Part& to = copy.parts[p];
                for (std::uint32_t v = 0; v < from.vertex_count; ++v) {
                    const Eigen::Vector3f e = expected->positions[static_cast<std::size_t>(from.vertex_offset) + v];
                    const Eigen::Vector3f g = got->positions[static_cast<std::size_t>(to.vertex_offset) + v];
                    worst = std::max(worst, double((e - g).norm()));
                }
            }
        }
    }
    return worst;
}

// What a skinned model must keep through a file: parts, skins and their joints (by name),
// clips with their names, channels and lengths, and every posed vertex.
void expect_same_skinned_model(const SceneData& original, const SceneData& copy, const char* what) {
    ASSERT_EQ(copy.parts.size(), original.parts.size());
    ASSERT_EQ(copy.vertices.size(), original.vertices.size());
    ASSERT_EQ(copy.triangle_count, original.triangle_count);
    ASSERT_EQ(copy.skins.size(), original.skins.size());
    for (std::size_t s = 0; s < original.skins.size(); ++s) {
        ASSERT_EQ(copy.skins[s].joints.size(), original.skins[s].joints.size());
        for (std::size_t j = 0; j < original.skins[s].joints.size(); ++j) {
            EXPECT_EQ(copy.nodes[static_cast<std::size_t>(copy.skins[s].joints[j])].name,
                      original.nodes[static_cast<std::size_t>(original.skins[s].joints[j])].name);
        }
    }
    for (std::size_t p = 0; p < original.parts.size(); ++p) EXPECT_EQ(copy.parts[p].skin, original.parts[p].skin);
    ASSERT_EQ(copy.animations.size(), original.animations.size());
    for (std::size_t a = 0; a < original.animations.size(); ++a) {
        EXPECT_EQ(copy.animations[a].name, original.animations[a].name);
        EXPECT_EQ(copy.animations[a].channels.size(), original.animations[a].channels.size());
        EXPECT_NEAR(copy.animations[a].duration, original.animations[a].duration, 1e-6);
    }
    const double worst = worst_pose_difference(original, copy, 20);
    std::printf("%s: %zu vertices, %zu joints, %zu clips through a .glb: posed vertices differ by at most %.3g m\n", what,
                original.vertices.size(), original.skins.empty() ? 0 : original.skins[0].joints.size(), original.animations.size(), worst);
    EXPECT_LT(worst, 1e-5);
}

TEST(GltfSkinExport, TheWalkingFigureRoundTripsPoseForPose) {
    const SceneData figure = make_walking_figure();
    const std::string file = test::temporary_folder("figure_export") + "/walking_figure.glb";
    write_glb(figure, file);
    const SceneData copy = load_gltf(file);
    EXPECT_TRUE(copy.warnings.empty()) << copy.warnings.front();
    expect_same_skinned_model(figure, copy, "walking figure");
    // The joints keep their names and hierarchy (a joint stream addresses them by name), and
    // the face, head and body their nodes' names (their AOI labels).
    ASSERT_EQ(copy.nodes.size(), figure.nodes.size());
    for (std::size_t n = 0; n < figure.nodes.size(); ++n) {
        EXPECT_EQ(copy.nodes[n].name, figure.nodes[n].name);
        EXPECT_EQ(copy.nodes[n].parent, figure.nodes[n].parent);
    }
    ASSERT_EQ(copy.parts.size(), 3u);
    EXPECT_EQ(copy.nodes[static_cast<std::size_t>(copy.parts[0].node)].name, "face");
    EXPECT_EQ(copy.nodes[static_cast<std::size_t>(copy.parts[2].node)].name, "body");
    EXPECT_EQ(copy.vertex_skins.size(), copy.vertices.size());
}

TEST(GltfSkinExport, TheWrittenWalkingFigurePassesTheKhronosValidator) {
    const std::string file = test::temporary_folder("figure_validator") + "/walking_figure.glb";
    write_glb(make_walking_figure(), file);
    EXPECT_EQ(test::validate_gltf({file}), 0) << "the Khronos glTF-Validator found errors (its report is above)";
}

class SkinnedGltfExport : public ::testing::TestWithParam<const char*> {};

TEST_P(SkinnedGltfExport, ARealModelRoundTripsPoseForPoseAndValidates) {
    A4D_REQUIRE_DATA(std::string("models/") + GetParam(), path);
    const SceneData original = load_gltf(path);
    ASSERT_FALSE(original.skins.empty());
    const std::string file = test::temporary_folder("skinned_export") + "/" + GetParam();
    write_glb(original, file);
    const SceneData copy = load_gltf(file);
    expect_same_skinned_model(original, copy, GetParam());
    EXPECT_EQ(copy.textures.size(), original.textures.size());
    EXPECT_EQ(test::validate_gltf({file}), 0) << "the Khronos glTF-Validator found errors (its report is above)";
}

// CesiumMan: the person the synth was written for (one clip, a Z-up root given as a matrix);
// Fox: three clips over another rig.
INSTANTIATE_TEST_SUITE_P(SharedData, SkinnedGltfExport, ::testing::Values("CesiumMan.glb", "Fox.glb"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             const std::string file = info.param;
                             return file.substr(0, file.find('.'));
                         });

}  // namespace
}  // namespace a4d
