// Skinned people: glTF skins and animation clips posed on the CPU, drawn by the GPU's skinning
// vertex stage, and gaze hits on them — checked against Embree casting on the CPU-posed mesh;
// people driven by objects.json (their own clip, or a joint stream).
#include <cmath>
#include <fstream>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "attention4d/core/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/objects/object_scene.hpp"
#include "attention4d/gaze/embree_scene.hpp"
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
using ObjectsInMotion = test::RenderingTest;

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
        EmbreeScene embree;
        embree.add(posed, Eigen::Isometry3d::Identity());
        embree.commit();
        const Eigen::AlignedBox3d box = posed.bounds();
        const double radius = 0.5 * box.diagonal().norm();
        RenderView view;
        view.intrinsics = k;
        view.world_from_camera = look_at(box.center() + Eigen::Vector3d(0.4, 0.2, 1.0).normalized() * radius * 2.6, box.center(), {0, -1, 0});
        view.near = radius * 0.01;
        const IdPatch image = renderer_->render_full(view, {person});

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

// A walking person from objects.json (CesiumMan's own clip, looped): each gaze sample at 100 Hz
// is looked up with the person in that sample's pose, and hits the triangle Embree finds on the
// mesh posed at that time.
TEST_F(ObjectsInMotion, AnAnimatedPersonIsHitWhereItsPoseAtTheSampleTimePutsIt) {
    A4D_REQUIRE_DATA("models/CesiumMan.glb", path);
    const std::string folder = test::temporary_folder("animated_person");
    test::write_text_file(folder + "/objects.json", R"({"objects": [{"name": "walker", "model": ")" + path + R"(", "category": "human",
        "pose": {"source": "animation", "clip": 0, "world_from_object": [0, 0, 2.5, 0, 0, 0, 1], "speed": 1.0, "loop": true}}]})");
    const ModelHandle map = renderer_->add_model(std::make_shared<SceneData>(make_textured_quad(0.01, 4)));
    ObjectScene scene(*renderer_, map);
    const std::uint32_t walker = scene.add(read_objects_file(folder + "/objects.json")[0]);
    const ObjectScene::Object& object = *scene.find(walker);
    const double duration = object.data->animations[0].duration;
    const CalibratedCamera camera{{600, 600, 319.5, 239.5, 0, 640, 480}, {}};
    const Pose eye = look_at({0.0, 0.9, 0.0}, {0.0, 0.8, 2.5}, {0, -1, 0});
    GazeHitLookup lookup(*renderer_, camera);
    std::vector<DrawList> scenes;
    std::vector<GazeQuery> queries;
    std::vector<double> times;
    std::mt19937 rng(2);
    std::uniform_int_distribution<std::uint32_t> triangle(0, object.data->triangle_count - 1);
    for (int i = 0; i < 250; ++i) times.push_back(0.01 * i);
    scenes.reserve(times.size());
    for (double t : times) scenes.push_back(scene.draws_at(t));
    for (std::size_t i = 0; i < times.size(); ++i) {
        // Aim at the middle of a triangle of the posed body (the gaze follows the person; a
        // vertex or an edge would be shared by several triangles).
        const DrawInstance& person = scenes[i].at(1);
        Eigen::Vector3d corners[3];
        ASSERT_TRUE(posed_triangle(*object.data, person.pose.get(), triangle(rng), corners));
        const Eigen::Vector3d target = person.world_from_model * ((corners[0] + corners[1] + corners[2]) / 3);
        queries.push_back({project(camera.intrinsics, eye.inverse() * target), true, true, eye, &scenes[i]});
    }
    const auto hits = lookup.lookup(queries, scenes[0]);
    int on_person = 0, agree = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const DrawInstance& person = scenes[i].at(1);
        // Its pose is the clip's at this time, wrapped (2.49 s is 0.49 s into a 2 s clip).
        const auto expected = pose_model(*object.data, animated_locals(*object.data, 0, std::fmod(times[i], duration)));
        ASSERT_EQ(expected->positions[0], person.pose->positions[0]) << "t = " << times[i];
        if (hits[i].status != GazeStatus::hit || hits[i].object_id != walker) continue;
        ++on_person;
        EXPECT_EQ(hits[i].category, static_cast<std::uint8_t>(Category::human));
        EmbreeScene embree;
        embree.add(posed_copy(*object.data, *person.pose), person.world_from_model);
        embree.commit();
        const auto ray = embree.cast(eye.translation(), hits[i].ray);
        agree += ray.hit && ray.primitive == hits[i].primitive && std::abs(ray.distance - hits[i].distance) < 1e-4 * ray.distance;
    }
    std::printf("walking person: %d of %zu gaze samples on it, %d the oracle's triangle and point\n", on_person, hits.size(), agree);
    EXPECT_GT(on_person, 200);  // a triangle on the far side of the body is hidden: the gaze meets the near side
    EXPECT_GE(agree, on_person * 99 / 100);
}

// A body from a joint stream: the root moves, one joint turns; between lines both interpolate,
// unknown joint names are refused with the model's node names.
TEST_F(ObjectsInMotion, AJointStreamDrivesASkinnedPerson) {
    A4D_REQUIRE_DATA("models/CesiumMan.glb", path);
    const std::string folder = test::temporary_folder("joint_stream");
    auto model = std::make_shared<SceneData>(load_gltf(path));
    const std::string joint = model->nodes[static_cast<std::size_t>(model->skins[0].joints[3])].name;
    const Eigen::Quaterniond bent(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX()));
    char lines[1024];
    std::snprintf(lines, sizeof lines,
                  "{\"t\": 1.0, \"object\": \"person\", \"root\": [0, 0, 2, 0, 0, 0, 1], \"joints\": {}}\n"
                  "{\"t\": 2.0, \"object\": \"person\", \"root\": [1, 0, 2, 0, 0, 0, 1], \"joints\": {\"%s\": [%.17g, %.17g, %.17g, %.17g]}}\n",
                  joint.c_str(), bent.x(), bent.y(), bent.z(), bent.w());
    test::write_text_file(folder + "/body.jsonl", lines);
    test::write_text_file(folder + "/objects.json", R"({"objects": [{"name": "person", "model": ")" + path + R"(", "category": "human",
        "pose": {"source": "joints", "file": "body.jsonl", "max_gap_s": 2}}]})");
    const ModelHandle map = renderer_->add_model(std::make_shared<SceneData>(make_textured_quad(0.01, 4)));
    ObjectScene scene(*renderer_, map);
    const std::uint32_t id = scene.add(read_objects_file(folder + "/objects.json")[0]);
    EXPECT_EQ(scene.draws_at(0.5).size(), 1u) << "before the stream starts the person is absent";
    const DrawList mid = scene.draws_at(1.5);
    ASSERT_EQ(mid.size(), 2u);
    EXPECT_EQ(mid[1].object_id, id);
    EXPECT_NEAR((mid[1].world_from_model.translation() - Eigen::Vector3d(0.5, 0, 2)).norm(), 0, 1e-12);
    // Halfway, the joint has turned halfway from its rest rotation.
    const Node& node = model->nodes[static_cast<std::size_t>(model->skins[0].joints[3])];
    std::vector<Eigen::Matrix4d> locals = rest_locals(*model);
    Eigen::Matrix4d half = locals[static_cast<std::size_t>(model->skins[0].joints[3])];
    half.topLeftCorner<3, 3>() = node.rotation.slerp(0.5, bent).toRotationMatrix() * node.scale.asDiagonal();
    locals[static_cast<std::size_t>(model->skins[0].joints[3])] = half;
    const auto expected = pose_model(*model, locals);
    double worst = 0;
    for (std::size_t v = 0; v < expected->positions.size(); ++v) worst = std::max(worst, double((expected->positions[v] - mid[1].pose->positions[v]).norm()));
    EXPECT_LT(worst, 1e-6);
    const auto rest = pose_model(*model, rest_locals(*model));
    double moved = 0;
    for (std::size_t v = 0; v < rest->positions.size(); ++v) moved = std::max(moved, double((rest->positions[v] - mid[1].pose->positions[v]).norm()));
    EXPECT_GT(moved, 0.01) << "the turned joint moves part of the body";

    test::write_text_file(folder + "/bad.jsonl", "{\"t\": 1.0, \"object\": \"person\", \"root\": [0, 0, 2, 0, 0, 0, 1], \"joints\": {\"Elbo\": [0, 0, 0, 1]}}\n");
    auto samples = read_joint_stream(folder + "/bad.jsonl");
    try {
        JointTrack track(samples.at("person"), *model, {}, 1.0, folder + "/bad.jsonl");
        FAIL() << "an unknown joint was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("joint 'Elbo' is not a node"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("'" + joint + "'"), std::string::npos) << e.what();
    }
    test::write_text_file(folder + "/bad.jsonl", "{\"t\": 1.0, \"object\": \"person\", \"root\": [0, 0, 2, 0, 0, 0, 1], \"joints\": {\"a\": [0, 0, 1]}}\n");
    try {
        read_joint_stream(folder + "/bad.jsonl");
        FAIL() << "a three-number rotation was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.jsonl:1: joint 'a' must be [qx, qy, qz, qw]"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace a4d
