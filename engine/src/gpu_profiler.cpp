#include "attention4d/engine/gpu_profiler.hpp"

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

GpuProfiler::GpuProfiler(Context& context, std::uint32_t max_stages) : context_(context), max_stages_(max_stages) {
    if (!context.timestamps_supported()) return;  // enabled() tells; stages become no-ops
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = max_stages * 2;
    vk_check(context.vk().vkCreateQueryPool(context.device(), &info, nullptr, &pool_), "vkCreateQueryPool");
}

GpuProfiler::~GpuProfiler() {
    if (pool_) context_.vk().vkDestroyQueryPool(context_.device(), pool_, nullptr);
}

void GpuProfiler::reset(VkCommandBuffer cmd) {
    names_.clear();
    ended_.clear();
    if (pool_) context_.vk().vkCmdResetQueryPool(cmd, pool_, 0, max_stages_ * 2);
}

std::uint32_t GpuProfiler::begin_stage(VkCommandBuffer cmd, const std::string& name) {
    const auto stage = static_cast<std::uint32_t>(names_.size());
    names_.push_back(name);
    ended_.push_back(false);
    if (pool_ && stage < max_stages_) {
        context_.vk().vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, stage * 2);
    }
    return stage;
}

void GpuProfiler::end_stage(VkCommandBuffer cmd, std::uint32_t stage) {
    if (stage >= ended_.size()) return;
    ended_[stage] = true;
    if (pool_ && stage < max_stages_) {
        context_.vk().vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, stage * 2 + 1);
    }
}

std::vector<GpuStageTime> GpuProfiler::resolve() {
    std::vector<GpuStageTime> out;
    if (!pool_ || names_.empty()) return out;
    const auto count = static_cast<std::uint32_t>(std::min<std::size_t>(names_.size(), max_stages_));
    std::vector<std::uint64_t> ticks(count * 2, 0);
    for (std::uint32_t i = 0; i < count; ++i) {
        if (!ended_[i]) throw Error("GpuProfiler: stage '" + names_[i] + "' was begun but never ended");
    }
    vk_check(context_.vk().vkGetQueryPoolResults(context_.device(), pool_, 0, count * 2, ticks.size() * 8, ticks.data(), 8,
                                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
             "vkGetQueryPoolResults");
    const double ms_per_tick = context_.timestamp_period_ns() * 1e-6;
    const std::uint64_t origin = ticks[0];
    for (std::uint32_t i = 0; i < count; ++i) {
        GpuStageTime t;
        t.name = names_[i];
        t.start_ms = double(ticks[i * 2] - origin) * ms_per_tick;
        t.duration_ms = double(ticks[i * 2 + 1] - ticks[i * 2]) * ms_per_tick;
        out.push_back(t);
    }
    return out;
}

GpuStage::GpuStage(GpuProfiler* profiler, VkCommandBuffer cmd, const std::string& name) : profiler_(profiler), cmd_(cmd) {
    if (profiler_) stage_ = profiler_->begin_stage(cmd, name);
}

GpuStage::~GpuStage() {
    if (profiler_) profiler_->end_stage(cmd_, stage_);
}

}  // namespace a4d
