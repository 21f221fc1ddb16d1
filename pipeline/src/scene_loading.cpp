#include "attention4d/pipeline/scene_loading.hpp"

#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/procedural_scenes.hpp"

namespace a4d {

std::shared_ptr<const SceneData> load_map(const std::string& path) {
    if (path == "demo") return std::make_shared<SceneData>(make_demo_room());
    return std::make_shared<SceneData>(load_gltf(path));
}

}  // namespace a4d
