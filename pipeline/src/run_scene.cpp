#include "attention4d/pipeline/run_scene.hpp"

#include <future>

#include "attention4d/core/error.hpp"

#include "attention4d/engine/lod_cache.hpp"
#include "attention4d/pipeline/scene_loading.hpp"

namespace a4d {

RunScene::RunScene(const std::string& map, const std::string& objects, ChromeTrace* trace, const std::string& wearers) {
    // The map is read, its images decoded and its large parts simplified (or their simplified
    // nodes read from the cache) while the device starts and its pipelines compile.
    std::future<std::pair<std::shared_ptr<const SceneData>, CachedLods>> loading = std::async(std::launch::async, [&] {
        std::shared_ptr<const SceneData> scene;
        {
            TraceScope span(trace, "load map", "load");
            scene = load_map(map);
        }
        TraceScope span(trace, "simplified map", "load");
        return std::pair{scene, cached_part_lods(*scene, default_cache_folder())};
    });
    TraceScope span(trace, "device and pipelines");
    context_ = Context::create();
    renderer_ = std::make_unique<OffscreenRenderer>(*context_);
    renderer_->set_trace(trace);
    auto [scene, lods] = loading.get();
    map_ = std::move(scene);
    map_lods_from_cache_ = lods.from_cache;
    map_model_ = renderer_->add_model(map_, std::move(lods.lods));
    objects_ = std::make_unique<ObjectScene>(*renderer_, map_model_);
    for (const std::string& file : {objects, wearers}) {
        if (file.empty()) continue;
        for (const ObjectSpec& spec : read_objects_file(file)) {
            for (const auto& [id, name] : names_)
                if (name == spec.name) throw Error(file + ": object '" + spec.name + "' is named twice in the scene (" + objects + ")");
            names_[objects_->add(spec)] = spec.name;
        }
    }
}

DrawList RunScene::map_only() const {
    DrawInstance map_instance;
    map_instance.model = map_model_;
    return {map_instance};
}

std::string RunScene::object_name(std::uint32_t id) const {
    const auto found = names_.find(id);
    return found == names_.end() ? std::to_string(id) : found->second;
}

}  // namespace a4d
