// The engine's own errors: a Vulkan call that failed (a4d::Error and SceneLoadError, which need
// no Vulkan, are in attention4d/core/error.hpp).
#pragma once

#include <string>

#include <vulkan/vulkan_core.h>

#include "attention4d/core/error.hpp"

namespace a4d {

// A Vulkan call returned a failure code.
class VulkanError : public Error {
public:
    VulkanError(VkResult result, const std::string& what_failed);
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

// The name of a VkResult, e.g. "VK_ERROR_DEVICE_LOST".
const char* vk_result_name(VkResult result);

// Throws VulkanError when result is not VK_SUCCESS; `what` names the call for the message.
inline void vk_check(VkResult result, const char* what) {
    if (result != VK_SUCCESS) throw VulkanError(result, what);
}

}  // namespace a4d
