#include "attention4d/engine/offscreen_renderer.hpp"

#include <chrono>
#include <functional>

#include "attention4d/engine/context.hpp"

namespace a4d {

OffscreenRenderer::OffscreenRenderer(Context& context)
    : context_(context), runner_(context), scene_(context, runner_), renderer_(context, scene_), readback_(context),
      profiler_(context, 8) {}

RenderResult OffscreenRenderer::submit(const std::function<RenderStats(VkCommandBuffer)>& record) {
    const auto start = std::chrono::steady_clock::now();
    const double submit_us = trace_ ? trace_->now_us() : 0.0;
    RenderResult result;
    renderer_.begin_frame();
    VkCommandBuffer cmd = runner_.begin();
    profiler_.reset(cmd);
    result.stats = record(cmd);
    runner_.submit_and_wait();
    const auto times = profiler_.resolve();
    if (trace_) trace_->add_gpu(times, submit_us);
    if (!times.empty()) result.gpu_ms = times.front().duration_ms;
    result.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

RenderResult OffscreenRenderer::render(const RenderView& view, const DrawList& draws, std::span<const PixelRect> rects) {
    TraceScope span(trace_, "render " + std::to_string(view.intrinsics.width) + "x" + std::to_string(view.intrinsics.height));
    if (!targets_ || targets_->width() != view.intrinsics.width || targets_->height() != view.intrinsics.height ||
        (view.colour && !targets_->has_colour())) {
        targets_ = std::make_unique<IdTargets>(context_, view.intrinsics.width, view.intrinsics.height, view.colour);
    }
    RenderResult result = submit([&](VkCommandBuffer cmd) {
        const RenderStats stats = renderer_.record(cmd, *targets_, view, draws, &profiler_);
        if (!rects.empty()) readback_.record(cmd, *targets_, rects, view.colour);
        return stats;
    });
    if (!rects.empty()) result.patches = readback_.results(view.near);
    return result;
}

RenderResult OffscreenRenderer::render_batch(std::span<const PlacedView> views, std::uint32_t width, std::uint32_t height,
                                            const DrawList& draws) {
    TraceScope span(trace_, "render batch of " + std::to_string(views.size()));
    const bool colour = !views.empty() && views.front().view.colour;
    if (!batch_targets_ || batch_targets_->width() != width || batch_targets_->height() != height ||
        (colour && !batch_targets_->has_colour())) {
        batch_targets_ = std::make_unique<IdTargets>(context_, width, height, colour);
    }
    const PixelRect all{0, 0, width, height};
    RenderResult result = submit([&](VkCommandBuffer cmd) {
        const RenderStats stats = renderer_.record_batch(cmd, *batch_targets_, views, draws, &profiler_);
        readback_.record(cmd, *batch_targets_, {&all, 1}, colour);
        return stats;
    });
    // Depth is converted with each view's own near plane by the caller; the first one's here.
    result.patches = readback_.results(views.empty() ? 0.05 : views.front().view.near);
    return result;
}

IdPatch OffscreenRenderer::render_full(const RenderView& view, const DrawList& draws) {
    const PixelRect all{0, 0, view.intrinsics.width, view.intrinsics.height};
    return std::move(render(view, draws, {&all, 1}).patches.front());
}

}  // namespace a4d
