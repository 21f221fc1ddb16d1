// Records a command buffer, submits it and waits for its fence. The engine's GPU work is
// synchronous at this level (record → submit → wait), which keeps resource lifetimes trivial;
// batching many samples into one submission is how later stages amortize the wait.
#pragma once

#include <functional>

#include <vulkan/vulkan_core.h>

namespace a4d {

class Context;

class CommandRunner {
public:
    explicit CommandRunner(Context& context);
    ~CommandRunner();
    CommandRunner(const CommandRunner&) = delete;
    CommandRunner& operator=(const CommandRunner&) = delete;

    // Starts recording; returns the command buffer.
    VkCommandBuffer begin();
    // Ends recording, submits, and blocks until the GPU has finished.
    void submit_and_wait();
    // begin(); record(cmd); submit_and_wait().
    void run(const std::function<void(VkCommandBuffer)>& record);

    Context& context() { return context_; }

private:
    Context& context_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    bool recording_ = false;
};

}  // namespace a4d
