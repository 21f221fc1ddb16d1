#include "attention4d/pipeline/run_scene.hpp"

#include <future>

#include "attention4d/pipeline/scene_loading.hpp"

namespace a4d {

RunScene::RunScene(const std::string& map, const std::string& objects, ChromeTrace* trace) {
    // The map is read and its images decoded while the device starts and its pipelines compile.
    std::future<std::shared_ptr<const SceneData>> loading = std::async(std::launch::async, [&] {
        TraceScope span(trace, "load map", "load");
        return load_map(map);
    });
    TraceScope span(trace, "device and pipelines");
    context_ = Context::create();
    renderer_ = std::make_unique<OffscreenRenderer>(*context_);
    renderer_->set_trace(trace);
    map_ = loading.get();
    map_model_ = renderer_->add_model(map_);
    objects_ = std::make_unique<ObjectScene>(*renderer_, map_model_);
    if (!objects.empty()) {
        for (const ObjectSpec& spec : read_objects_file(objects)) names_[objects_->add(spec)] = spec.name;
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
