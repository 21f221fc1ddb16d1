// SceneData → a self-contained .glb (textures embedded as PNG). Used for the bundled demo map,
// for synthetic maps and for skinned people (skins, joint hierarchies and animation clips are
// written too, so load_gltf gives back the same poses); readable by any glTF tool and checked
// with the Khronos glTF-Validator.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

// Each texture's PNG as write_glb embeds it, the textures spread over the cores (zlib is most of
// the time a textured model takes to write).
std::vector<std::vector<std::uint8_t>> encode_textures(const std::vector<TextureImage>& textures);

// Throws a4d::Error naming the file when it cannot be written. `encoded`: the scene's textures
// already encoded (encode_textures, one PNG a texture in order), for pictures that go into
// several files.
void write_glb(const SceneData& scene, const std::string& path, const std::vector<std::vector<std::uint8_t>>* encoded = nullptr);

}  // namespace a4d
