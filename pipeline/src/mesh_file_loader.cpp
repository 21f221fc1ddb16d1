#include "attention4d/pipeline/mesh_file_loader.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <map>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "attention4d/core/error.hpp"
#include "attention4d/core/srgb.hpp"

namespace a4d {

namespace {

std::string lower_extension(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return extension;
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
    Eigen::Matrix4d out;
    out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
    return out;
}

TextureImage rgba_texture(const cv::Mat& decoded, const std::string& name) {
    cv::Mat rgba;
    cv::Mat eight = decoded;
    if (decoded.depth() == CV_16U) decoded.convertTo(eight, CV_8U, 1.0 / 257.0);
    switch (eight.channels()) {
    case 1: cv::cvtColor(eight, rgba, cv::COLOR_GRAY2RGBA); break;
    case 3: cv::cvtColor(eight, rgba, cv::COLOR_BGR2RGBA); break;
    case 4: cv::cvtColor(eight, rgba, cv::COLOR_BGRA2RGBA); break;
    default: rgba = cv::Mat();
    }
    TextureImage texture;
    texture.name = name;
    if (rgba.empty()) return texture;
    texture.width = static_cast<std::uint32_t>(rgba.cols);
    texture.height = static_cast<std::uint32_t>(rgba.rows);
    texture.rgba.assign(rgba.data, rgba.data + rgba.total() * 4);
    return texture;
}

// A material's diffuse (or base-colour) texture: embedded in the file ("*0", or by name) or a
// file beside the model, as the material names it (backslashes of Windows exporters allowed).
TextureImage read_texture(const aiScene& scene, const aiString& reference, const std::string& model_path,
                          const std::string& material_name) {
    const std::string named = reference.C_Str();
    if (const aiTexture* embedded = scene.GetEmbeddedTexture(reference.C_Str())) {
        cv::Mat decoded;
        if (embedded->mHeight == 0) {
            const cv::Mat bytes(1, static_cast<int>(embedded->mWidth), CV_8U, embedded->pcData);
            decoded = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
        } else {
            const cv::Mat bgra(static_cast<int>(embedded->mHeight), static_cast<int>(embedded->mWidth), CV_8UC4, embedded->pcData);
            decoded = bgra.clone();
        }
        TextureImage texture = rgba_texture(decoded, named);
        if (texture.rgba.empty()) throw SceneLoadError(model_path, "material '" + material_name + "': its embedded texture '" + named + "' could not be decoded");
        return texture;
    }
    std::string relative = named;
    std::replace(relative.begin(), relative.end(), '\\', '/');
    std::filesystem::path file(relative);
    if (file.is_relative()) file = std::filesystem::path(model_path).parent_path() / file;
    if (!std::filesystem::is_regular_file(file)) {
        throw SceneLoadError(model_path, "material '" + material_name + "' names the texture '" + named + "', which is not there (looked for " +
                                             file.string() + ")");
    }
    TextureImage texture = rgba_texture(cv::imread(file.string(), cv::IMREAD_UNCHANGED), file.filename().string());
    if (texture.rgba.empty()) {
        throw SceneLoadError(model_path, "material '" + material_name + "': its texture " + file.string() + " could not be decoded");
    }
    return texture;
}

}  // namespace

bool is_mesh_file(const std::string& path) {
    const std::string extension = lower_extension(path);
    if (extension == ".glb" || extension == ".gltf" || extension.empty()) return false;
    Assimp::Importer importer;
    return importer.IsExtensionSupported(extension);
}

SceneData load_mesh_file(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw SceneLoadError(path, "cannot be opened (no such file)");
    Assimp::Importer importer;
    // Points and lines come out as meshes of their own (then skipped); polygons as triangles;
    // UVs with their origin at the image's top, as glTF and the renderer have it.
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                                                       aiProcess_FlipUVs | aiProcess_ValidateDataStructure);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        const std::string problem = importer.GetErrorString();
        // Assimp's validation refuses a file of vertices alone: say what that means for a map.
        if (problem.find("contains no faces") != std::string::npos) {
            throw SceneLoadError(path, "has no triangles to render (only points: a point cloud is not a map; mesh it first)");
        }
        throw SceneLoadError(path, "could not be read as a mesh" + (problem.empty() ? std::string() : ": " + problem));
    }

    SceneData out;
    out.source = path;
    // Materials: the diffuse (or base-colour) texture and colour; with a texture the colour is
    // left out, as OBJ exporters write a grey Kd beside a scan's atlas that a glTF factor would
    // multiply it by.
    std::map<std::string, int> texture_of;
    for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
        const aiMaterial& source = *scene->mMaterials[m];
        Material material;
        material.name = source.GetName().C_Str();
        // OBJ and PLY say nothing of sides, and the tools that show them draw both: so do we,
        // unless the file says otherwise.
        int two_sided = 1;
        source.Get(AI_MATKEY_TWOSIDED, two_sided);
        material.double_sided = two_sided != 0;
        aiString reference;
        const bool textured = source.GetTexture(aiTextureType_DIFFUSE, 0, &reference) == AI_SUCCESS ||
                              source.GetTexture(aiTextureType_BASE_COLOR, 0, &reference) == AI_SUCCESS;
        if (textured) {
            auto found = texture_of.find(reference.C_Str());
            if (found == texture_of.end()) {
                out.textures.push_back(read_texture(*scene, reference, path, material.name));
                found = texture_of.emplace(reference.C_Str(), static_cast<int>(out.textures.size() - 1)).first;
            }
            material.base_color_texture = found->second;
        } else {
            aiColor4D colour(1, 1, 1, 1);
            if (source.Get(AI_MATKEY_BASE_COLOR, colour) == AI_SUCCESS || source.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS) {
                material.base_color_factor = Eigen::Vector4f(colour.r, colour.g, colour.b, 1.0f);
            }
        }
        out.materials.push_back(material);
    }

    for (unsigned m = 0; m < scene->mNumMeshes; ++m) out.mesh_names.push_back(scene->mMeshes[m]->mName.C_Str());
    std::map<unsigned, MeshSpan> copied;  // mesh → where its copy lies
    std::size_t skipped = 0;
    std::function<void(const aiNode&, int, const Eigen::Matrix4d&)> visit = [&](const aiNode& node, int parent, const Eigen::Matrix4d& parent_matrix) {
        const int index = static_cast<int>(out.nodes.size());
        Node n;
        n.name = node.mName.C_Str();
        n.parent = parent;
        n.has_matrix = true;
        n.local = to_eigen(node.mTransformation);
        n.model_from_node = parent_matrix * n.local;
        out.nodes.push_back(n);
        const Eigen::Matrix4d world = out.nodes.back().model_from_node;
        for (unsigned k = 0; k < node.mNumMeshes; ++k) {
            const unsigned mesh_index = node.mMeshes[k];
            const aiMesh& mesh = *scene->mMeshes[mesh_index];
            if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
                ++skipped;
                continue;
            }
            const bool has_uv = mesh.HasTextureCoords(0);
            const int material = static_cast<int>(mesh.mMaterialIndex) < static_cast<int>(out.materials.size()) ? static_cast<int>(mesh.mMaterialIndex) : -1;
            if (material >= 0 && out.materials[static_cast<std::size_t>(material)].base_color_texture >= 0 && !has_uv) {
                throw SceneLoadError(path, "mesh '" + std::string(mesh.mName.C_Str()) + "' has a texture (material '" +
                                               out.materials[static_cast<std::size_t>(material)].name + "') but no texture coordinates");
            }
            auto found = copied.find(mesh_index);
            if (found == copied.end()) {
                const auto vertex_offset = static_cast<std::uint32_t>(out.vertices.size());
                for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                    Vertex vertex{};
                    vertex.position[0] = mesh.mVertices[v].x;
                    vertex.position[1] = mesh.mVertices[v].y;
                    vertex.position[2] = mesh.mVertices[v].z;
                    if (has_uv) {
                        vertex.uv[0] = mesh.mTextureCoords[0][v].x;
                        vertex.uv[1] = mesh.mTextureCoords[0][v].y;
                    }
                    // Scanners' vertex colours are display colours: sRGB code values, as
                    // Vertex::color holds them.
                    vertex.color = 0xFFFFFFFFu;
                    if (mesh.HasVertexColors(0)) {
                        const aiColor4D& c = mesh.mColors[0][v];
                        vertex.color = code_value(c.r) | (code_value(c.g) << 8) | (code_value(c.b) << 16) | (code_value(c.a) << 24);
                    }
                    out.vertices.push_back(vertex);
                }
                const auto first_index = static_cast<std::uint32_t>(out.indices.size());
                for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
                    const aiFace& face = mesh.mFaces[f];
                    if (face.mNumIndices != 3) continue;  // points or lines mixed into a mesh
                    out.indices.insert(out.indices.end(), face.mIndices, face.mIndices + 3);
                }
                found = copied.emplace(mesh_index, MeshSpan{first_index, static_cast<std::uint32_t>(out.indices.size()) - first_index, vertex_offset,
                                                            mesh.mNumVertices})
                            .first;
            }
            if (found->second.index_count == 0) continue;
            out.parts.push_back(part_of_span(found->second, material, index, static_cast<int>(mesh_index), has_uv, world));
        }
        for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], index, world);
    };
    visit(*scene->mRootNode, -1, Eigen::Matrix4d::Identity());
    if (skipped > 0) out.warnings.push_back(std::to_string(skipped) + " meshes of points or lines skipped (no surface to hit)");
    if (out.parts.empty()) {
        throw SceneLoadError(path, "has no triangles to render" + std::string(skipped > 0 ? " (only points or lines: a point cloud is not a map; mesh it first)" : ""));
    }
    finalize_parts(out);
    assign_texel_pages(out);
    return out;
}

}  // namespace a4d
