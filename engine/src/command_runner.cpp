#include "attention4d/engine/command_runner.hpp"

#include <cstdint>

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

CommandRunner::CommandRunner(Context& context) : context_(context) {
    const auto& vk = context.vk();
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = context.queue_family_index();
    vk_check(vk.vkCreateCommandPool(context.device(), &pool_info, nullptr, &pool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkResult result = vk.vkAllocateCommandBuffers(context.device(), &alloc, &cmd_);
    if (result == VK_SUCCESS) result = vk.vkCreateFence(context.device(), &fence_info, nullptr, &fence_);
    if (result != VK_SUCCESS) {
        vk.vkDestroyCommandPool(context.device(), pool_, nullptr);
        throw VulkanError(result, "CommandRunner setup");
    }
}

CommandRunner::~CommandRunner() {
    const auto& vk = context_.vk();
    vk.vkDestroyFence(context_.device(), fence_, nullptr);
    vk.vkDestroyCommandPool(context_.device(), pool_, nullptr);  // frees cmd_ too
}

VkCommandBuffer CommandRunner::begin() {
    if (recording_) throw Error("CommandRunner::begin called twice without submit_and_wait");
    vk_check(context_.vk().vkResetCommandPool(context_.device(), pool_, 0), "vkResetCommandPool");
    VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(context_.vk().vkBeginCommandBuffer(cmd_, &info), "vkBeginCommandBuffer");
    recording_ = true;
    return cmd_;
}

void CommandRunner::submit_and_wait() {
    if (!recording_) throw Error("CommandRunner::submit_and_wait without begin");
    recording_ = false;
    const auto& vk = context_.vk();
    vk_check(vk.vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = cmd_;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    vk_check(vk.vkResetFences(context_.device(), 1, &fence_), "vkResetFences");
    context_.submit(submit, fence_);
    vk_check(vk.vkWaitForFences(context_.device(), 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void CommandRunner::run(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBuffer cmd = begin();
    try {
        record(cmd);
    } catch (...) {
        vk_check(context_.vk().vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
        recording_ = false;
        throw;
    }
    submit_and_wait();
}

}  // namespace a4d
