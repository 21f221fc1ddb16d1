// Errors of the engine. Everything that can fail because of the outside world (a file, a
// driver, a missing feature) throws one of these with a message a user can act on.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan_core.h>

namespace a4d {

// Base of every attention4d error.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A Vulkan call returned a failure code.
class VulkanError : public Error {
public:
    VulkanError(VkResult result, const std::string& what_failed);
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

// A scene file could not be read; the message names the file and what is wrong with it.
class SceneLoadError : public Error {
public:
    SceneLoadError(const std::string& path, const std::string& problem);
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// The name of a VkResult, e.g. "VK_ERROR_DEVICE_LOST".
const char* vk_result_name(VkResult result);

// Throws VulkanError when result is not VK_SUCCESS; `what` names the call for the message.
inline void vk_check(VkResult result, const char* what) {
    if (result != VK_SUCCESS) throw VulkanError(result, what);
}

}  // namespace a4d
