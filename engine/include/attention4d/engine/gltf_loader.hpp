// glTF 2.0 (.gltf with its files, or .glb) → SceneData, through tinygltf.
//
// Every accessor is bounds-checked against its buffer view and buffer before it is read, and
// every index against its vertex count, so a damaged file ends in a SceneLoadError that names the
// file and the problem, never in a crash or a silently wrong mesh.
#pragma once

#include <cstdint>
#include <string>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct GltfLoadOptions {
    // ID-texture page size for materials without a base-colour texture.
    std::uint32_t default_page_size = 512;
    // Pages of textured materials take the texture's size, capped here.
    std::uint32_t max_page_size = 4096;
};

// Throws SceneLoadError.
SceneData load_gltf(const std::string& path, const GltfLoadOptions& options = {});

}  // namespace a4d
