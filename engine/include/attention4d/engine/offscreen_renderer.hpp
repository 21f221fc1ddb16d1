// The engine in one object, for applications that just want ID images: models in, a view and a
// draw list per call, the pixels you ask for out, with GPU and wall timings. It owns a command
// runner, the GPU scene, the ID renderer, the targets (resized on demand) and the readback.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "attention4d/core/chrome_trace.hpp"
#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/gpu_profiler.hpp"
#include "attention4d/engine/gpu_scene.hpp"
#include "attention4d/engine/id_readback.hpp"
#include "attention4d/engine/id_renderer.hpp"
#include "attention4d/engine/id_targets.hpp"

namespace a4d {

struct RenderResult {
    std::vector<IdPatch> patches;  // one per requested rectangle
    RenderStats stats;
    double gpu_ms = -1;   // the ID pass on the GPU (timestamps); -1 when the device has none
    double wall_ms = 0;   // record + submit + wait + decode, on the CPU clock
};

class OffscreenRenderer {
public:
    explicit OffscreenRenderer(Context& context);

    ModelHandle add_model(std::shared_ptr<const SceneData> model) { return scene_.add_model(std::move(model)); }
    ModelHandle add_model(std::shared_ptr<const SceneData> model, PartLods lods) {
        return scene_.add_model(std::move(model), std::move(lods));
    }
    GpuScene& scene() { return scene_; }

    // Renders the draw list from the view and reads back the rectangles (none: only render);
    // with view.colour, the colour image too.
    RenderResult render(const RenderView& view, const DrawList& draws, std::span<const PixelRect> rects = {});
    // Renders many small views side by side into targets of width × height in one submission
    // and reads back the whole of them (gaze lookups: one 1×1 view per sample); with the first
    // view's colour, the colour image too (every view of a batch draws colour or none does).
    RenderResult render_batch(std::span<const PlacedView> views, std::uint32_t width, std::uint32_t height, const DrawList& draws);

    // Renders and reads back the whole image (for pictures and tests); colour with view.colour.
    IdPatch render_full(const RenderView& view, const DrawList& draws);

    // Each render adds its CPU span and its GPU stages to the trace (null: no tracing).
    void set_trace(ChromeTrace* trace) { trace_ = trace; }

    // The targets of the last render (for further GPU work such as DepthToZ).
    IdTargets* targets() { return targets_.get(); }
    CommandRunner& runner() { return runner_; }

private:
    // Frame start, record (what `record` puts in the command buffer), submit, wait, timings.
    RenderResult submit(const std::function<RenderStats(VkCommandBuffer)>& record);

    Context& context_;
    CommandRunner runner_;
    GpuScene scene_;
    IdRenderer renderer_;
    IdReadback readback_;
    GpuProfiler profiler_;
    std::unique_ptr<IdTargets> targets_;
    std::unique_ptr<IdTargets> batch_targets_;  // kept apart so batches and full views don't resize each other
    ChromeTrace* trace_ = nullptr;
};

}  // namespace a4d
