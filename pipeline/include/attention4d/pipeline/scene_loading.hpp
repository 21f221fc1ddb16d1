// Loads the map a command was given: a glTF file, an OBJ, PLY or other mesh file Assimp reads
// (mesh_file_loader.hpp), or the bundled demo room when the path is "demo" (so every command can
// run without data).
#pragma once

#include <memory>
#include <string>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

std::shared_ptr<const SceneData> load_map(const std::string& path);

}  // namespace a4d
