// SceneData → a self-contained .glb (textures embedded as PNG). Used for the bundled demo map,
// for synthetic maps and for skinned people (skins, joint hierarchies and animation clips are
// written too, so load_gltf gives back the same poses); readable by any glTF tool and checked
// with the Khronos glTF-Validator.
#pragma once

#include <string>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

// Throws a4d::Error naming the file when it cannot be written.
void write_glb(const SceneData& scene, const std::string& path);

}  // namespace a4d
