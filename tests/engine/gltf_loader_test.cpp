// glTF loading: the real sample models load and render, a written .glb round-trips, and damaged
// or foreign files end in a SceneLoadError that names the file and the problem.
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/core/srgb.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/skinning.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/embree_scene.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Expects load_gltf to throw a SceneLoadError whose message names the file and contains `problem`.
void expect_load_error(const std::string& path, const std::string& problem) {
    test::expect_scene_load_error([&] { (void)load_gltf(path); }, path, problem);
}

// A one-triangle .gltf with its buffer in a .bin beside it; `edit` may damage the JSON.
std::string write_triangle_gltf(const std::string& folder, const std::string& name,
                                const std::function<void(nlohmann::json&)>& edit) {
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::uint16_t indices[3] = {0, 1, 2};
    std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
    bin.append(reinterpret_cast<const char*>(indices), sizeof indices);
    write_file(folder + "/" + name + ".bin", bin);
    nlohmann::json gltf = {
        {"asset", {{"version", "2.0"}}},
        {"buffers", {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}}},
        {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}}, {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}}}},
        {"accessors",
         {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
          {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
        {"meshes", {{{"name", "triangle"}, {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
        {"nodes", {{{"name", "the_triangle"}, {"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0}};
    edit(gltf);
    const std::string path = folder + "/" + name + ".gltf";
    write_file(path, gltf.dump(1));
    return path;
}

TEST(GltfLoader, ValidTriangleLoadsWithNodeNames) {
    const std::string folder = test::temporary_folder("gltf_valid");
    const SceneData scene = load_gltf(write_triangle_gltf(folder, "ok", [](nlohmann::json&) {}));
    EXPECT_EQ(scene.triangle_count, 1u);
    ASSERT_EQ(scene.nodes.size(), 1u);
    EXPECT_EQ(scene.nodes[0].name, "the_triangle");
    ASSERT_EQ(scene.parts.size(), 1u);
    EXPECT_FALSE(scene.parts[0].has_uv);
    EXPECT_TRUE(scene.texel_pages[0].per_triangle);
}

TEST(GltfLoader, TruncatedGlbIsRefused) {
    const std::string folder = test::temporary_folder("gltf_truncated");
    const std::string whole = folder + "/room.glb";
    write_glb(make_demo_room(), whole);
    const std::string bytes = read_file(whole);
    const std::string cut = folder + "/truncated.glb";
    write_file(cut, bytes.substr(0, bytes.size() / 2));
    expect_load_error(cut, "glTF binary");  // tinygltf's words for a .glb whose chunks do not add up
}

TEST(GltfLoader, MissingTextureFileIsNamed) {
    const std::string folder = test::temporary_folder("gltf_missing_texture");
    const std::string path = write_triangle_gltf(folder, "textured", [](nlohmann::json& g) {
        g["images"] = {{{"uri", "does_not_exist.png"}}};
        g["textures"] = {{{"source", 0}}};
        g["materials"] = {{{"name", "m"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
        g["meshes"][0]["primitives"][0]["material"] = 0;
    });
    expect_load_error(path, "does_not_exist.png");
}

TEST(GltfLoader, AccessorOutOfRangeIsRefused) {
    const std::string folder = test::temporary_folder("gltf_accessor");
    const std::string path = write_triangle_gltf(folder, "overrun", [](nlohmann::json& g) { g["accessors"][0]["count"] = 100; });
    expect_load_error(path, "out of range");
}

TEST(GltfLoader, IndexBeyondTheVerticesIsRefused) {
    const std::string folder = test::temporary_folder("gltf_index");
    const std::string path = write_triangle_gltf(folder, "bad_index", [&](nlohmann::json&) {});
    // Rewrite the index data in the .bin so one index points past the three vertices.
    std::string bin = read_file(folder + "/bad_index.bin");
    const std::uint16_t bad = 7;
    std::memcpy(&bin[38], &bad, 2);
    write_file(folder + "/bad_index.bin", bin);
    expect_load_error(path, "index 7");
}

TEST(GltfLoader, BufferViewPastItsBufferIsRefused) {
    const std::string folder = test::temporary_folder("gltf_view");
    const std::string path = write_triangle_gltf(folder, "view", [](nlohmann::json& g) { g["bufferViews"][1]["byteOffset"] = 40; });
    expect_load_error(path, "runs past the end of its buffer");
}

// A .glb whose texture lies in a buffer view running past its buffer: tinygltf would hand the
// decoder the bytes beyond it (a heap overflow tests/fuzz/fuzz_gltf_loader found); refused with
// the image and the sizes instead.
TEST(GltfLoader, AnImageBeyondItsBufferIsRefused) {
    const std::string folder = test::temporary_folder("gltf_image_view");
    const std::string path = folder + "/quad.glb";
    write_glb(make_textured_quad(0.5, 16), path);
    std::string glb = read_file(path);
    // GLB: a 12-byte header, then the JSON chunk (length, type, text padded with spaces to 4 bytes).
    std::uint32_t json_length = 0;
    std::memcpy(&json_length, &glb[12], 4);
    nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, json_length));
    ASSERT_FALSE(gltf["images"].empty());
    const int view = gltf["images"][0]["bufferView"].get<int>();
    gltf["buffers"][0]["byteLength"] = gltf["bufferViews"][view].value("byteOffset", 0) + 16;  // the image's first 16 bytes only
    std::string text = gltf.dump();
    text.append((4 - text.size() % 4) % 4, ' ');
    const std::string binary = glb.substr(20 + json_length);
    const auto text_length = static_cast<std::uint32_t>(text.size());
    const auto total = static_cast<std::uint32_t>(20 + text.size() + binary.size());
    std::string edited = glb.substr(0, 8);
    edited.append(reinterpret_cast<const char*>(&total), 4);
    edited.append(reinterpret_cast<const char*>(&text_length), 4);
    edited.append(glb, 16, 4);  // the chunk type "JSON"
    edited += text + binary;
    write_file(path, edited);
    expect_load_error(path, "runs past its buffer");
}

TEST(GltfLoader, NonGltfFilesAreRefused) {
    const std::string folder = test::temporary_folder("gltf_foreign");
    const std::string text = folder + "/notes.glb";
    write_file(text, "these are not the triangles you are looking for\n");
    expect_load_error(text, "is not a glTF file");
    const std::string json = folder + "/other.gltf";
    write_file(json, "{\"hello\": 1}");
    expect_load_error(json, "asset");
    expect_load_error(folder + "/absent.glb", "cannot be opened");
}

TEST(GltfLoader, WrittenGlbRoundTrips) {
    const SceneData room = make_demo_room();
    const std::string path = test::temporary_folder("gltf_roundtrip") + "/room.glb";
    write_glb(room, path);
    const SceneData loaded = load_gltf(path);
    EXPECT_EQ(loaded.triangle_count, room.triangle_count);
    EXPECT_EQ(loaded.textures.size(), room.textures.size());
    EXPECT_EQ(loaded.texel_count, room.texel_count);
    ASSERT_EQ(loaded.parts.size(), room.parts.size());
    std::set<std::string> names;
    for (const auto& node : loaded.nodes) names.insert(node.name);
    EXPECT_TRUE(names.count("table") && names.count("poster") && names.count("floor"));
    EXPECT_EQ(loaded.textures[0].rgba, room.textures[0].rgba);
    for (std::size_t i = 0; i < room.vertices.size(); ++i) {
        ASSERT_EQ(std::memcmp(loaded.vertices[i].position, room.vertices[i].position, 12), 0) << "vertex " << i;
    }
}

// Vertex colours in every form glTF allows for COLOR_0 — float, normalized unsigned byte and
// short; VEC3 and VEC4 — render as the colour the file holds, to within one sRGB code value,
// shadows included (Blender writes normalized unsigned-short VEC4 in light; eight bits of light
// would have drawn a dark scan as a patchwork).
class VertexColourForms : public test::ValidatedTest {};

TEST_F(VertexColourForms, EveryFormRendersTheColourItHolds) {
    // One flat-coloured quad per colour (sRGB code values), side by side.
    const std::uint8_t codes[8][3] = {{10, 20, 30}, {25, 18, 12}, {50, 60, 40}, {128, 64, 200},
                                      {240, 250, 230}, {3, 5, 8}, {90, 90, 90}, {200, 30, 10}};
    std::vector<float> positions;
    std::vector<std::array<double, 4>> light;  // per vertex, linear
    std::vector<std::uint32_t> indices;
    for (int q = 0; q < 8; ++q) {
        const float x0 = -2.0f + 0.5f * q, x1 = x0 + 0.45f;
        const auto base = static_cast<std::uint32_t>(positions.size() / 3);
        for (const auto& [x, y] : {std::pair{x0, -0.3f}, {x1, -0.3f}, {x1, 0.3f}, {x0, 0.3f}}) {
            positions.insert(positions.end(), {x, y, 0.0f});
            light.push_back({srgb_to_linear(codes[q][0] / 255.0), srgb_to_linear(codes[q][1] / 255.0), srgb_to_linear(codes[q][2] / 255.0), 1.0});
        }
        indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    const std::string folder = test::temporary_folder("vertex_colour_forms");
    struct Form {
        const char* name;
        int component_type;
        int components;
    };
    const Form forms[] = {{"float_vec3", 5126, 3}, {"float_vec4", 5126, 4}, {"ubyte_vec3", 5121, 3},
                          {"ubyte_vec4", 5121, 4}, {"ushort_vec3", 5123, 3}, {"ushort_vec4", 5123, 4}};
    const PinholeIntrinsics k{200, 200, 159.5, 59.5, 0, 320, 120};
    const Pose camera = look_at({0, 0, -4.5}, {0, 0, 0}, {0, -1, 0});
    std::vector<std::vector<std::uint32_t>> images;
    for (const Form& form : forms) {
        // COLOR_0 as the form stores it, each element padded to 4 bytes as glTF requires; what the
        // file then holds (quantized) is what must come out.
        const int component_size = form.component_type == 5126 ? 4 : form.component_type == 5123 ? 2 : 1;
        const int element = component_size * form.components, stride = (element + 3) / 4 * 4;
        std::string colours(std::size_t(stride) * light.size(), '\0');
        std::vector<std::array<double, 3>> held;
        for (std::size_t v = 0; v < light.size(); ++v) {
            std::array<double, 3> h{};
            for (int c = 0; c < form.components; ++c) {
                char* at = colours.data() + v * stride + c * component_size;
                const double value = light[v][static_cast<std::size_t>(c)];
                if (form.component_type == 5126) {
                    const float f = static_cast<float>(value);
                    std::memcpy(at, &f, 4);
                    if (c < 3) h[static_cast<std::size_t>(c)] = f;
                } else if (form.component_type == 5123) {
                    const auto u = static_cast<std::uint16_t>(std::lround(value * 65535));
                    std::memcpy(at, &u, 2);
                    if (c < 3) h[static_cast<std::size_t>(c)] = u / 65535.0;
                } else {
                    const auto u = static_cast<std::uint8_t>(std::lround(value * 255));
                    std::memcpy(at, &u, 1);
                    if (c < 3) h[static_cast<std::size_t>(c)] = u / 255.0;
                }
            }
            held.push_back(h);
        }
        std::string bin(reinterpret_cast<const char*>(positions.data()), positions.size() * 4);
        const std::size_t colour_offset = bin.size();
        bin += colours;
        const std::size_t index_offset = bin.size();
        bin.append(reinterpret_cast<const char*>(indices.data()), indices.size() * 4);
        write_file(folder + "/" + form.name + ".bin", bin);
        nlohmann::json colour_view = {{"buffer", 0}, {"byteOffset", colour_offset}, {"byteLength", colours.size()}, {"target", 34962}};
        if (stride != element) colour_view["byteStride"] = stride;
        nlohmann::json colour_accessor = {{"bufferView", 1}, {"componentType", form.component_type}, {"count", light.size()},
                                          {"type", form.components == 3 ? "VEC3" : "VEC4"}};
        if (form.component_type != 5126) colour_accessor["normalized"] = true;
        const nlohmann::json gltf = {
            {"asset", {{"version", "2.0"}}},
            {"buffers", {{{"uri", std::string(form.name) + ".bin"}, {"byteLength", bin.size()}}}},
            {"bufferViews",
             {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", colour_offset}, {"target", 34962}},
              colour_view,
              {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", indices.size() * 4}, {"target", 34963}}}},
            {"accessors",
             {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size() / 3}, {"type", "VEC3"},
               {"min", {-2.0, -0.3, 0.0}}, {"max", {1.95, 0.3, 0.0}}},
              colour_accessor,
              {{"bufferView", 2}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}}}},
            {"meshes", {{{"name", "swatches"}, {"primitives", {{{"attributes", {{"POSITION", 0}, {"COLOR_0", 1}}}, {"indices", 2}}}}}}},
            {"nodes", {{{"name", "swatches"}, {"mesh", 0}}}},
            {"scenes", {{{"nodes", {0}}}}},
            {"scene", 0}};
        const std::string path = folder + "/" + form.name + ".gltf";
        write_file(path, gltf.dump());
        ASSERT_EQ(test::validate_gltf({path}), 0) << path;

        OffscreenRenderer renderer(context());
        DrawInstance instance;
        instance.model = renderer.add_model(std::make_shared<SceneData>(load_gltf(path)));
        RenderView view;
        view.intrinsics = k;
        view.world_from_camera = camera;
        view.colour = true;
        const IdPatch image = renderer.render_full(view, {instance});
        for (int q = 0; q < 8; ++q) {
            // The swatch's centre pixel.
            const Eigen::Vector3d centre(-2.0 + 0.5 * q + 0.225, 0, 0);
            const Eigen::Vector2d pixel = project(k, camera.inverse() * centre);
            const std::uint32_t rgba = image.colour[image.index(std::uint32_t(std::lround(pixel.x())), std::uint32_t(std::lround(pixel.y())))];
            for (int c = 0; c < 3; ++c) {
                const double expected = 255.0 * linear_to_srgb(held[std::size_t(q) * 4][static_cast<std::size_t>(c)]);
                EXPECT_NEAR(double((rgba >> (8 * c)) & 0xFF), expected, 1.0)
                    << form.name << ": swatch " << q << " channel " << c << " (sRGB code " << int(codes[q][c]) << ")";
            }
        }
        images.push_back(image.colour);
    }
    // The forms that hold the colours to better than eight bits of light give one image.
    for (std::size_t f : {1u, 4u, 5u}) {
        std::size_t differing = 0;
        for (std::size_t i = 0; i < images[0].size(); ++i) {
            for (int c = 0; c < 3; ++c) differing += std::abs(int((images[0][i] >> (8 * c)) & 0xFF) - int((images[f][i] >> (8 * c)) & 0xFF)) > 1;
        }
        EXPECT_EQ(differing, 0u) << forms[f].name << " against " << forms[0].name;
    }
}

// Real sample models: they load, render non-empty ID and colour images, and the primitive ids
// agree with Embree rays through the same pixel centres (except at silhouettes).
class RealModels : public test::ValidatedTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(RealModels, LoadAndRenderLikeEmbreeSeesThem) {
    A4D_REQUIRE_DATA(std::string("models/") + GetParam(), path);
    auto model = std::make_shared<SceneData>(load_gltf(path));
    ASSERT_GT(model->triangle_count, 0u);
    // Skinned models (CesiumMan, Fox) are drawn in their rest pose when the instance has none:
    // the camera frames, and the oracle casts on, the same posed triangles.
    const SceneData shown = model->skins.empty() ? *model : posed_copy(*model, *pose_model(*model, rest_locals(*model)));
    const Eigen::AlignedBox3d box = shown.bounds();
    const Eigen::Vector3d centre = box.center();
    const double radius = 0.5 * box.diagonal().norm();
    const PinholeIntrinsics k{300, 300, 159.5, 119.5, 0, 320, 240};
    // Far enough that the bounding sphere fits the vertical field of view.
    const Pose camera = look_at(centre + Eigen::Vector3d(0.35, 0.25, 1.0).normalized() * radius * 2.6, centre, {0, -1, 0});

    OffscreenRenderer renderer(context());
    DrawInstance instance;
    instance.model = renderer.add_model(model);
    instance.object_id = 3;
    RenderView view;
    view.intrinsics = k;
    view.world_from_camera = camera;
    view.near = radius * 0.01;
    view.colour = true;
    const IdPatch image = renderer.render_full(view, {instance});

    EmbreeScene embree;
    embree.add(shown, Eigen::Isometry3d::Identity());
    embree.commit();
    std::size_t covered = 0, agree = 0, both = 0;
    std::set<std::uint32_t> colours;
    for (std::uint32_t row = 0; row < k.height; ++row) {
        for (std::uint32_t column = 0; column < k.width; ++column) {
            const std::size_t i = image.index(column, row);
            if (image.object[i] == gpu::kNoId) continue;
            ++covered;
            EXPECT_LT(image.primitive[i], model->triangle_count);
            EXPECT_LT(image.texel[i], model->texel_count);
            colours.insert(image.colour[i] & 0xF0F0F0u);
            const auto ray = embree.cast_pixel(k, camera, column, row);
            if (!ray.hit) continue;
            ++both;
            agree += ray.primitive == image.primitive[i];
        }
    }
    const double coverage = double(covered) / (k.width * k.height);
    std::printf("%s: %u triangles, coverage %.1f%%, primitive ids agree with Embree on %.2f%% of %zu pixels, %zu colours\n",
                GetParam(), model->triangle_count, 100 * coverage, 100.0 * agree / std::max<std::size_t>(both, 1), both,
                colours.size());
    EXPECT_GT(coverage, 0.05) << "the model covers almost nothing of the image";
    EXPECT_GT(colours.size(), 8u) << "the colour image is flat";
    EXPECT_GT(double(agree), 0.97 * double(both)) << "primitive ids disagree with Embree";
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealModels,
                         ::testing::Values("FlightHelmet/FlightHelmet.gltf", "CesiumMan.glb", "Fox.glb",
                                           "DepthOfFieldExample.glb"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             std::string name = std::filesystem::path(info.param).stem().string();
                             return name;
                         });

}  // namespace
}  // namespace a4d
