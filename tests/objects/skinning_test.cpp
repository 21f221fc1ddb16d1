// Skinned people: glTF skins and animation clips posed on the CPU, drawn by the GPU's skinning
// vertex stage, and gaze hits on them — checked against Embree casting on the CPU-posed mesh.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "embree_scene.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

// One node, animated by one translation channel from (0, 0, 0) at t = 0 to (2, 0, 0) at t = 1.
SceneData one_animated_node(AnimationSampler::Interpolation interpolation) {
    SceneData model;
    model.nodes.resize(1);
    Animation clip;
    AnimationSampler sampler;
    sampler.interpolation = interpolation;
    sampler.times = {0.0, 1.0};
    if (interpolation == AnimationSampler::Interpolation::cubic_spline) {
        sampler.values = {Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(),
                          Eigen::Vector4d::Zero(), Eigen::Vector4d(2, 0, 0, 0), Eigen::Vector4d::Zero()};
    } else {
        sampler.values = {Eigen::Vector4d::Zero(), Eigen::Vector4d(2, 0, 0, 0)};
    }
    clip.samplers.push_back(sampler);
    clip.channels.push_back({0, AnimationChannel::Path::translation, 0});
    clip.duration = 1.0;
    model.animations.push_back(clip);
    return model;
}

TEST(Animation, SamplersInterpolateAsGltfSays) {
    using I = AnimationSampler::Interpolation;
    auto x_at = [](I interpolation, double t) { return animated_locals(one_animated_node(interpolation), 0, t)[0](0, 3); };
    EXPECT_NEAR(x_at(I::linear, 0.25), 0.5, 1e-12);
    EXPECT_NEAR(x_at(I::step, 0.75), 0.0, 1e-12);
    EXPECT_NEAR(x_at(I::cubic_spline, 0.25), 2 * (3 * 0.0625 - 2 * 0.015625), 1e-12);  // Hermite, zero tangents
    EXPECT_NEAR(x_at(I::linear, 7.0), 2.0, 1e-12);   // clamped to the clip
    EXPECT_NEAR(x_at(I::linear, -1.0), 0.0, 1e-12);
}

struct Clip {
    const char* file;
    std::size_t animation;
};
void PrintTo(const Clip& clip, std::ostream* out) { *out << clip.file << " clip " << clip.animation; }

class SkinnedModels : public test::RenderingTest, public ::testing::WithParamInterface<Clip> {};

// The mean ratio of posed to bind-pose edge lengths: a rig bends a mesh, it does not tear it
// (a wrong matrix order or a missing inverse bind matrix scatters the vertices).
double mean_edge_ratio(const SceneData& model, const SkinPose& pose) {
    double sum = 0;
    int n = 0;
    for (const Part& part : model.parts) {
        for (std::uint32_t i = 0; i + 2 < part.index_count; i += 3) {
            for (int e = 0; e < 3; ++e) {
                const std::size_t a = model.indices[part.first_index + i + e] + static_cast<std::uint32_t>(part.vertex_offset);
                const std::size_t b = model.indices[part.first_index + i + (e + 1) % 3] + static_cast<std::uint32_t>(part.vertex_offset);
                const float bind = (Eigen::Vector3f(model.vertices[a].position) - Eigen::Vector3f(model.vertices[b].position)).norm();
                if (bind < 1e-6f) continue;
                sum += (pose.positions[a] - pose.positions[b]).norm() / bind;
                ++n;
            }
        }
    }
    return sum / n;
}

TEST_P(SkinnedModels, GpuSkinningAndGazeHitsMatchTheCpuPosedMesh) {
    A4D_REQUIRE_DATA(std::string("models/") + GetParam().file, path);
    auto model = std::make_shared<SceneData>(load_gltf(path));
    ASSERT_FALSE(model->skins.empty());
    ASSERT_GT(model->animations.size(), GetParam().animation);
    const Animation& clip = model->animations[GetParam().animation];
    DrawInstance person;
    person.model = renderer_->add_model(model);
    person.object_id = 9;
    person.category = static_cast<std::uint8_t>(Category::human);
    const PinholeIntrinsics k{300, 300, 159.5, 119.5, 0, 320, 240};
    GazeHitLookup lookup(*renderer_, {k, {}});
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> unit(0, 1);
    for (double fraction : {0.15, 0.5, 0.85}) {
        const double time = fraction * clip.duration;
        person.pose = pose_model(*model, animated_locals(*model, GetParam().animation, time));
        const double ratio = mean_edge_ratio(*model, *person.pose);
        EXPECT_NEAR(ratio, 1.0, 0.05) << "t = " << time;
        const SceneData posed = posed_copy(*model, *person.pose);
        oracle::EmbreeScene embree;
        embree.add(posed, Eigen::Isometry3d::Identity());
        embree.commit();
        const Eigen::AlignedBox3d box = posed.bounds();
        const double radius = 0.5 * box.diagonal().norm();
        RenderView view;
        view.intrinsics = k;
        view.world_from_camera = look_at(box.center() + Eigen::Vector3d(0.4, 0.2, 1.0).normalized() * radius * 2.6, box.center(), {0, -1, 0});
        view.near = radius * 0.01;
        const IdPatch image = renderer_->render_full(view, {person}, false);

        // Depth at sampled pixels: where GPU and Embree name the same triangle, the same distance.
        int compared = 0, same = 0, depth_outliers = 0;
        for (std::uint32_t row = 0; row < k.height; row += 2) {
            for (std::uint32_t column = 0; column < k.width; column += 2) {
                const std::size_t i = image.index(column, row);
                const auto ray = embree.cast_pixel(k, view.world_from_camera, column, row);
                if (image.object[i] == gpu::kNoId || !ray.hit) continue;
                ++compared;
                if (ray.primitive != image.primitive[i]) continue;
                ++same;
                const Eigen::Vector3d direction = pixel_direction(k, column, row).normalized();
                const double z = ray.distance * direction.z();
                if (std::abs(image.depth_z[i] - z) > 1e-4 * ray.distance) ++depth_outliers;
            }
        }
        // Gaze on the person (anywhere the image shows it, sub-pixel): the same triangle as the
        // oracle, the same point.
        std::vector<std::size_t> covered;
        for (std::size_t i = 0; i < image.object.size(); ++i)
            if (image.object[i] != gpu::kNoId) covered.push_back(i);
        ASSERT_FALSE(covered.empty());
        std::vector<GazeQuery> queries;
        for (int q = 0; q < 400; ++q) {
            const std::size_t i = covered[static_cast<std::size_t>(unit(rng) * covered.size()) % covered.size()];
            const Eigen::Vector2d pixel(double(i % k.width) + unit(rng) - 0.5, double(i / k.width) + unit(rng) - 0.5);
            queries.push_back({pixel, true, true, view.world_from_camera});
        }
        DrawList draws{person};
        const auto hits = lookup.lookup(queries, draws);
        int both = 0, agree = 0, point_outliers = 0;
        for (std::size_t q = 0; q < hits.size(); ++q) {
            const Eigen::Vector3d direction = view.world_from_camera.linear() * pixel_to_ray({k, {}}, queries[q].pixel);
            const auto ray = embree.cast(view.world_from_camera.translation(), direction);
            if (!ray.hit || hits[q].status != GazeStatus::hit) continue;
            ++both;
            if (ray.primitive != hits[q].primitive) continue;
            ++agree;
            EXPECT_EQ(hits[q].category, static_cast<std::uint8_t>(Category::human));
            if (std::abs(hits[q].distance - ray.distance) > 1e-4 * ray.distance) ++point_outliers;
        }
        std::printf("%s '%s' at %.2f s: edge ratio %.4f; depth: %d of %d pixels same triangle, %d off by > 1e-4; gaze: %d of %d "
                    "same triangle, %d points off\n",
                    GetParam().file, clip.name.c_str(), time, ratio, same, compared, depth_outliers, agree, both, point_outliers);
        EXPECT_GT(compared, 500);
        EXPECT_GE(same, compared * 99 / 100);
        EXPECT_EQ(depth_outliers, 0);
        EXPECT_GT(both, 350);
        EXPECT_GE(agree, both * 99 / 100);
        EXPECT_EQ(point_outliers, 0);
    }
}

INSTANTIATE_TEST_SUITE_P(SharedData, SkinnedModels, ::testing::Values(Clip{"CesiumMan.glb", 0}, Clip{"Fox.glb", 1}),
                         [](const ::testing::TestParamInfo<Clip>& info) {
                             return std::string(info.param.file).substr(0, std::string(info.param.file).find('.'));
                         });

}  // namespace
}  // namespace a4d
