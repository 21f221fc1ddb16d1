// Attention written out: float pages read back bit for bit, heatmaps transparent where nothing
// was seen and hottest at the peak, and baked .glb files that keep the base colour where nobody
// looked, show heat where they did, load back, and pass the Khronos glTF-Validator.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/scene_merge.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/attention_export.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "test_support.hpp"

namespace a4d {
namespace {

// A fixation's worth of attention on a block of texels of the quad (page 0 is 64 × 64).
AttentionAccumulator block_attention(const SceneData& quad, std::uint32_t object) {
    AttentionAccumulator attention;
    const TexelPage& page = quad.texel_pages.at(0);
    for (std::uint32_t row = 20; row < 30; ++row) {
        for (std::uint32_t column = 40; column < 52; ++column) {
            GazeHit hit;
            hit.status = GazeStatus::hit;
            hit.object_id = object;
            hit.texel = page.base + row * page.width + column;
            attention.add(hit, 0.01 * (1 + (row == 25 && column == 45 ? 9 : 0)));  // a peak at (45, 25)
        }
    }
    return attention;
}

TEST(AttentionExport, FloatPagesReadBackExactlyAndHeatmapsShowThePeak) {
    const std::string folder = test::temporary_folder("attention_export");
    const SceneData quad = make_textured_quad(0.5, 64);
    const AttentionAccumulator attention = block_attention(quad, 3);
    HeatmapStyle style;
    style.max_seconds = 0.1;  // the peak's value: the rest of the block sits at a tenth of the scale
    const auto files = write_attention_images(attention, 3, quad, folder, "quad", style);
    ASSERT_EQ(files.size(), 2u);
    EXPECT_EQ(files[0], folder + "/quad_page0.tiff");

    const cv::Mat seconds = cv::imread(files[0], cv::IMREAD_UNCHANGED);
    ASSERT_EQ(seconds.type(), CV_32FC1);
    ASSERT_EQ(seconds.cols, 64);
    ASSERT_EQ(seconds.rows, 64);
    const std::vector<float> expected = attention.page_image(3, quad, 0);
    for (int row = 0; row < 64; ++row)
        for (int column = 0; column < 64; ++column) ASSERT_EQ(seconds.at<float>(row, column), expected[std::size_t(row) * 64 + column]);

    const cv::Mat heat = cv::imread(files[1], cv::IMREAD_UNCHANGED);
    ASSERT_EQ(heat.type(), CV_8UC4);
    EXPECT_EQ(heat.at<cv::Vec4b>(5, 5)[3], 0);      // nothing seen: transparent
    EXPECT_EQ(heat.at<cv::Vec4b>(22, 41)[3], 79);   // in the block: visible, (0.25 + 0.6 × 0.1) × 255
    const cv::Vec4b peak = heat.at<cv::Vec4b>(25, 45);
    EXPECT_EQ(peak[3], 217);  // full opacity 0.85
    // The top of turbo is a dark red: red dominates.
    EXPECT_GT(peak[2], 100);
    EXPECT_LT(peak[0], 40);
}

TEST(AttentionExport, BakedTexturesKeepTheBaseWhereNobodyLookedAndShowHeatWhereTheyDid) {
    const SceneData quad = make_textured_quad(0.5, 64);
    const AttentionAccumulator attention = block_attention(quad, 3);
    const SceneData baked = bake_attention(quad, attention, 3);
    ASSERT_EQ(baked.textures.size(), 1u);
    const TextureImage& base = quad.textures.at(0);
    const TextureImage& out = baked.textures.at(0);
    ASSERT_EQ(out.width, 64u);
    int changed = 0;
    for (std::uint32_t row = 0; row < 64; ++row) {
        for (std::uint32_t column = 0; column < 64; ++column) {
            const bool looked = row >= 20 && row < 30 && column >= 40 && column < 52;
            int difference = 0;
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = (std::size_t(row) * 64 + column) * 4 + c;
                difference = std::max(difference, std::abs(int(out.rgba[i]) - int(base.rgba[i])));
            }
            if (looked) {
                changed += difference > 3;
            } else {
                EXPECT_LE(difference, 1) << "texel (" << column << ", " << row << ") nobody looked at";
            }
        }
    }
    EXPECT_EQ(changed, 120);  // every texel looked at
    EXPECT_EQ(baked.materials.at(static_cast<std::size_t>(baked.parts.at(0).material)).base_color_texture, 0);
}

TEST(AttentionExport, PartsWithoutUvsAreColouredPerTriangle) {
    const SceneData cube = make_cube(0.5, false);
    AttentionAccumulator attention;
    GazeHit hit;
    hit.status = GazeStatus::hit;
    hit.object_id = 1;
    hit.texel = cube.texel_pages.at(0).base + 4;  // triangle 4 of the part
    attention.add(hit, 0.5);
    const SceneData baked = bake_attention(cube, attention, 1);
    const Part& part = baked.parts.at(0);
    EXPECT_EQ(part.vertex_count, 36u);
    EXPECT_EQ(part.index_count, 36u);
    // White vertices × the material's factor (0.8, 0.5, 0.2) in light where nobody looked, as
    // Vertex::color holds it (sRGB codes 231, 188, 124); COLOR_0 carries it now, under a plain material.
    const std::uint32_t base = 0xFF000000u | (124u << 16) | (188u << 8) | 231u;
    EXPECT_EQ(baked.materials.at(static_cast<std::size_t>(part.material)).base_color_factor, Eigen::Vector4f::Ones());
    for (std::uint32_t t = 0; t < 12; ++t) {
        const std::uint32_t colour = baked.vertices[static_cast<std::size_t>(part.vertex_offset) + t * 3].color;
        if (t == 4) {
            EXPECT_NE(colour, base);
        } else {
            EXPECT_EQ(colour, base) << "triangle " << t;
        }
    }
    // The geometry is unchanged: every un-welded corner is the original corner.
    for (std::uint32_t t = 0; t < 12; ++t) {
        Eigen::Vector3d before[3], after[3];
        ASSERT_TRUE(cube.triangle(t, before));
        ASSERT_TRUE(baked.triangle(t, after));
        for (int k = 0; k < 3; ++k) EXPECT_EQ(before[k], after[k]);
    }
}

// Real gaze on the demo room and (where the shared data is present) FlightHelmet, baked and
// written; each .glb loads back with its geometry and passes the Khronos validator.
using BakedGltf = test::RenderingTest;

TEST_F(BakedGltf, BakedModelsAreValidGltf) {
    const std::string folder = test::temporary_folder("attention_glb");
    std::vector<std::string> files;
    std::vector<std::unique_ptr<SceneData>> baked;
    auto bake_and_write = [&](std::shared_ptr<const SceneData> model, const std::string& name, Eigen::Vector3d eye,
                              Eigen::Vector3d target) {
        DrawList draws(1);
        draws[0].model = renderer_->add_model(model);
        draws[0].object_id = 5;
        GazeHitLookup lookup(*renderer_, {{800, 800, 639.5, 359.5, 0, 1280, 720}, {}});
        std::mt19937 rng(1);
        std::normal_distribution<double> spread(0, 120);
        std::vector<GazeQuery> queries;
        for (int i = 0; i < 500; ++i) queries.push_back({{639.5 + spread(rng), 359.5 + spread(rng)}, true, true, look_at(eye, target, {0, -1, 0})});
        AttentionAccumulator attention;
        for (const GazeHit& hit : lookup.lookup(queries, draws)) attention.add(hit, 0.01);
        ASSERT_GT(attention.attributed(), 1.0);
        const std::string path = folder + "/" + name + ".glb";
        HeatmapStyle style;
        style.blur_texels = 2;
        baked.push_back(std::make_unique<SceneData>(bake_attention(*model, attention, 5, style)));
        write_glb(*baked.back(), path);
        const SceneData loaded = load_gltf(path);
        EXPECT_EQ(loaded.triangle_count, model->triangle_count) << path;
        files.push_back(path);
    };
    bake_and_write(std::make_shared<SceneData>(make_demo_room()), "room", {2.0, 1.6, 0.8}, {2.0, 1.2, 5.0});
    bake_and_write(std::make_shared<SceneData>(make_cube(0.5, false)), "cube", {1.5, 1.0, -2.0}, {0, 0, 0});
    const auto data = test::data_dir();
    const std::string helmet = data ? *data + "/models/FlightHelmet/FlightHelmet.gltf" : "";
    if (data && std::filesystem::exists(helmet)) {
        auto model = std::make_shared<SceneData>(load_gltf(helmet));
        const Eigen::Vector3d centre = model->bounds().center();
        bake_and_write(model, "helmet", centre + Eigen::Vector3d(0.1, 0.05, 0.8), centre);
    } else {
        std::printf("real data not found: ../shared/data/models/FlightHelmet (the procedural models were still checked)\n");
    }
    // All of them in one file, as a4d process's attention.glb: the room where it is, the cube
    // (and helmet) placed in it; every triangle there, where its transform puts it.
    std::vector<PlacedScene> placed{{baked[0].get(), Eigen::Isometry3d::Identity(), "room"}};
    Eigen::Isometry3d on_table = Eigen::Isometry3d::Identity();
    on_table.translation() = Eigen::Vector3d(1.8, 1.01, 2.9);
    on_table.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (std::size_t i = 1; i < baked.size(); ++i) placed.push_back({baked[i].get(), on_table, "object" + std::to_string(i)});
    const std::string merged_path = folder + "/attention.glb";
    write_glb(merge_scenes(placed), merged_path);
    const SceneData merged = load_gltf(merged_path);
    std::uint32_t triangles = 0;
    for (const auto& b : baked) triangles += b->triangle_count;
    EXPECT_EQ(merged.triangle_count, triangles);
    Eigen::AlignedBox3d expected = baked[1]->bounds().transformed(on_table);
    Eigen::AlignedBox3d cube;
    for (const Part& part : merged.parts) {
        const std::string& name = merged.nodes.at(static_cast<std::size_t>(part.node)).name;
        if (name.rfind("object1/", 0) == 0) cube.extend(part.bounds.transformed(Eigen::Affine3d(part.model_from_part)));
    }
    EXPECT_LT((cube.min() - expected.min()).norm(), 1e-5);
    EXPECT_LT((cube.max() - expected.max()).norm(), 1e-5);
    files.push_back(merged_path);
    EXPECT_EQ(test::validate_gltf(files), 0) << "the Khronos glTF-Validator found errors (its report is above)";
}

}  // namespace
}  // namespace a4d
