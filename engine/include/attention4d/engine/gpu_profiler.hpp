// GPU timestamps around each stage of a submission, resolved after its fence. Stages nest; the
// results say how long each took on the GPU (in ms) and can go into a Chrome trace.
//
// On lavapipe, compute timestamps have been seen to read far too low once graphics work ran on
// the device (docs/lavapipe.md); benchmarks therefore report wall time next to them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/core/chrome_trace.hpp"  // GpuStageTime

namespace a4d {

class Context;

class GpuProfiler {
public:
    explicit GpuProfiler(Context& context, std::uint32_t max_stages = 256);
    ~GpuProfiler();
    GpuProfiler(const GpuProfiler&) = delete;
    GpuProfiler& operator=(const GpuProfiler&) = delete;

    // Resets the queries; call at the start of the command buffer, before any begin_stage.
    void reset(VkCommandBuffer cmd);
    // Returns a stage index for end_stage. Past max_stages, stages are silently not timed.
    std::uint32_t begin_stage(VkCommandBuffer cmd, const std::string& name);
    void end_stage(VkCommandBuffer cmd, std::uint32_t stage);

    // After the submission's fence: the time of every stage recorded since reset().
    std::vector<GpuStageTime> resolve();
    bool enabled() const { return pool_ != VK_NULL_HANDLE; }

private:
    Context& context_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    std::uint32_t max_stages_;
    std::vector<std::string> names_;
    std::vector<bool> ended_;
};

// RAII stage: begin in the constructor, end in the destructor. A null profiler does nothing.
class GpuStage {
public:
    GpuStage(GpuProfiler* profiler, VkCommandBuffer cmd, const std::string& name);
    ~GpuStage();
    GpuStage(const GpuStage&) = delete;
    GpuStage& operator=(const GpuStage&) = delete;

private:
    GpuProfiler* profiler_;
    VkCommandBuffer cmd_;
    std::uint32_t stage_ = 0;
};

}  // namespace a4d
