// Maps as OBJ + MTL + texture and as PLY with vertex colours (mesh_file_loader.hpp): an OBJ
// renders as the same model written as .glb does, a PLY's vertex colours are its colour, named
// groups keep their names, and a missing texture, a point cloud or a textured mesh without UVs
// is refused with the file and the problem named.
#include <cstdio>
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "attention4d/core/camera.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/png_encoder.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/pipeline/mesh_file_loader.hpp"
#include "attention4d/pipeline/scene_loading.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

class MeshFiles : public test::ValidatedTest {
protected:
    IdPatch render(const SceneData& model, const Pose& camera) {
        OffscreenRenderer renderer(context());
        DrawInstance instance;
        instance.model = renderer.add_model(std::make_shared<SceneData>(model));
        RenderView view;
        view.intrinsics = {250, 250, 159.5, 119.5, 0, 320, 240};
        view.world_from_camera = camera;
        view.colour = true;
        return renderer.render_full(view, {instance});
    }
};

// The model's first part as OBJ: v, vt (OBJ's v axis points up the image), f, and its texture
// beside it through an MTL.
void write_obj(const SceneData& model, const std::string& folder, bool with_texture_file, bool with_uv) {
    const Part& part = model.parts.at(0);
    const TextureImage& texture = model.textures.at(0);
    if (with_texture_file) write_png_rgba(folder + "/atlas page 0.png", texture.rgba.data(), texture.width, texture.height);
    std::ofstream mtl(folder + "/scan.mtl");
    mtl << "newmtl atlas\nKd 0.8 0.8 0.8\nmap_Kd atlas page 0.png\n";
    std::ofstream obj(folder + "/scan.obj");
    obj << "# written by a test\nmtllib scan.mtl\no north_wall\nusemtl atlas\n";
    for (std::uint32_t v = 0; v < part.vertex_count; ++v) {
        const Vertex& vertex = model.vertices[static_cast<std::size_t>(part.vertex_offset) + v];
        const Eigen::Vector3d p = (part.model_from_part * Eigen::Vector4d(vertex.position[0], vertex.position[1], vertex.position[2], 1)).head<3>();
        obj << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
        if (with_uv) obj << "vt " << vertex.uv[0] << " " << 1.0 - vertex.uv[1] << "\n";
    }
    for (std::uint32_t i = 0; i + 2 < part.index_count; i += 3) {
        obj << "f";
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t index = model.indices[part.first_index + i + k] + 1;
            obj << " " << index;
            if (with_uv) obj << "/" << index;
        }
        obj << "\n";
    }
}

void expect_load_error(const std::string& path, const std::string& problem) {
    test::expect_scene_load_error([&] { (void)load_map(path); }, path, problem);
}

TEST_F(MeshFiles, AnObjWithItsAtlasRendersAsTheSameModelWrittenAsGlb) {
    const std::string folder = test::temporary_folder("mesh_files_obj");
    const SceneData quad = make_textured_quad(1.0, 64);
    write_glb(quad, folder + "/quad.glb");
    write_obj(quad, folder, true, true);
    ASSERT_TRUE(is_mesh_file(folder + "/scan.obj"));
    ASSERT_FALSE(is_mesh_file(folder + "/quad.glb"));
    const std::shared_ptr<const SceneData> obj = load_map(folder + "/scan.obj");
    EXPECT_EQ(obj->triangle_count, quad.triangle_count);
    ASSERT_EQ(obj->textures.size(), 1u);
    bool named = false;
    for (const Node& node : obj->nodes) named |= node.name == "north_wall";
    EXPECT_TRUE(named) << "the OBJ object's name is lost";

    const Pose camera = look_at({0.3, -0.2, -2.2}, {0, 0, 0}, {0, -1, 0});
    const IdPatch a = render(load_gltf(folder + "/quad.glb"), camera);
    const IdPatch b = render(*obj, camera);
    std::size_t covered = 0, differing = 0;
    for (std::size_t i = 0; i < a.colour.size(); ++i) {
        if (a.object[i] == gpu::kNoId || b.object[i] == gpu::kNoId) {
            differing += (a.object[i] == gpu::kNoId) != (b.object[i] == gpu::kNoId);
            continue;
        }
        ++covered;
        for (int c = 0; c < 3; ++c) differing += std::abs(int((a.colour[i] >> (8 * c)) & 0xFF) - int((b.colour[i] >> (8 * c)) & 0xFF)) > 2;
    }
    ASSERT_GT(covered, a.colour.size() / 4);
    EXPECT_LT(differing, covered / 200) << "the OBJ's texture is not where the glTF's is (" << differing << " of " << covered << ")";
}

TEST_F(MeshFiles, APlysVertexColoursAreItsColour) {
    const std::string folder = test::temporary_folder("mesh_files_ply");
    const std::string path = folder + "/reconstruction.ply";
    std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                           "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n"
                           "property list uchar int vertex_indices\nend_header\n"
                           "-1 -1 0 200 60 40\n1 -1 0 200 60 40\n1 1 0 200 60 40\n-1 1 0 200 60 40\n3 0 1 2\n3 0 2 3\n";
    const std::shared_ptr<const SceneData> ply = load_map(path);
    EXPECT_EQ(ply->triangle_count, 2u);
    const IdPatch image = render(*ply, look_at({0, 0, -2.5}, {0, 0, 0}, {0, -1, 0}));
    const std::uint32_t centre = image.colour[image.index(160, 120)];
    EXPECT_NEAR(double(centre & 0xFF), 200, 1.0);
    EXPECT_NEAR(double((centre >> 8) & 0xFF), 60, 1.0);
    EXPECT_NEAR(double((centre >> 16) & 0xFF), 40, 1.0);
}

TEST_F(MeshFiles, AMissingTextureAPointCloudOrATexturedMeshWithoutUvsIsRefused) {
    const SceneData quad = make_textured_quad(1.0, 16);
    const std::string missing = test::temporary_folder("mesh_files_missing_texture");
    write_obj(quad, missing, false, true);
    expect_load_error(missing + "/scan.obj", "atlas page 0.png', which is not there");

    const std::string without_uv = test::temporary_folder("mesh_files_without_uv");
    write_obj(quad, without_uv, true, false);
    expect_load_error(without_uv + "/scan.obj", "but no texture coordinates");

    const std::string cloud = test::temporary_folder("mesh_files_cloud") + "/cloud.ply";
    std::ofstream(cloud) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n";
    expect_load_error(cloud, "no triangles");

    expect_load_error(test::temporary_folder("mesh_files_absent") + "/absent.obj", "cannot be opened");
}

}  // namespace
}  // namespace a4d
