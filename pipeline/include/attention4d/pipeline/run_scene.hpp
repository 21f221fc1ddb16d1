// The world a run maps gaze onto, set up once and shared by the stages: the Vulkan device, the
// renderer holding the map and every model of the objects file, the objects with their pose
// sources, and the names the outputs give them.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "attention4d/core/chrome_trace.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/objects/object_scene.hpp"

namespace a4d {

class RunScene {
public:
    // `map`: a glTF file or "demo" (scene_loading.hpp); `objects`: an objects.json, or "" for
    // none; `wearers`: a second one, of a joint recording's other wearers ("": none). Throws
    // a4d::Error naming the file that cannot be read. Spans go to `trace`.
    RunScene(const std::string& map, const std::string& objects, ChromeTrace* trace, const std::string& wearers = "");
    RunScene(const RunScene&) = delete;
    RunScene& operator=(const RunScene&) = delete;

    Context& context() { return *context_; }
    OffscreenRenderer& renderer() { return *renderer_; }
    const SceneData& map() const { return *map_; }
    ModelHandle map_model() const { return map_model_; }
    ObjectScene& objects() { return *objects_; }
    const ObjectScene& objects() const { return *objects_; }
    // The static map alone, as the localizers render their key frames.
    DrawList map_only() const;
    // Whether the map's simplified nodes came from the cache (lod_cache.hpp) rather than being built.
    bool map_lods_from_cache() const { return map_lods_from_cache_; }
    // "map" for 0, an object's name from the objects file, else the number.
    std::string object_name(std::uint32_t object_id) const;

private:
    std::shared_ptr<const SceneData> map_;
    std::unique_ptr<Context> context_;
    std::unique_ptr<OffscreenRenderer> renderer_;
    ModelHandle map_model_ = 0;
    bool map_lods_from_cache_ = false;
    std::unique_ptr<ObjectScene> objects_;
    std::map<std::uint32_t, std::string> names_{{0, "map"}};
};

}  // namespace a4d
