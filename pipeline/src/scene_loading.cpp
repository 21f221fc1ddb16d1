#include "attention4d/pipeline/scene_loading.hpp"

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/pipeline/mesh_file_loader.hpp"

namespace a4d {

std::shared_ptr<const SceneData> load_map(const std::string& path) {
    if (path == "demo") return std::make_shared<SceneData>(make_demo_room());
    if (is_mesh_file(path)) return std::make_shared<SceneData>(load_mesh_file(path));
    return std::make_shared<SceneData>(load_gltf(path));
}

}  // namespace a4d
