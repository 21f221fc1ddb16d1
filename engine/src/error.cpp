#include "attention4d/engine/error.hpp"

namespace a4d {

VulkanError::VulkanError(VkResult result, const std::string& what_failed)
    : Error(what_failed + " failed: " + vk_result_name(result)), result_(result) {}

SceneLoadError::SceneLoadError(const std::string& path, const std::string& problem)
    : Error(path + ": " + problem), path_(path) {}

const char* vk_result_name(VkResult result) {
    switch (result) {
#define A4D_RESULT_CASE(name) \
    case name: return #name;
        A4D_RESULT_CASE(VK_SUCCESS)
        A4D_RESULT_CASE(VK_NOT_READY)
        A4D_RESULT_CASE(VK_TIMEOUT)
        A4D_RESULT_CASE(VK_EVENT_SET)
        A4D_RESULT_CASE(VK_EVENT_RESET)
        A4D_RESULT_CASE(VK_INCOMPLETE)
        A4D_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        A4D_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        A4D_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
        A4D_RESULT_CASE(VK_ERROR_DEVICE_LOST)
        A4D_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        A4D_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        A4D_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        A4D_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        A4D_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        A4D_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        A4D_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        A4D_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
        A4D_RESULT_CASE(VK_ERROR_UNKNOWN)
        A4D_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
        A4D_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        A4D_RESULT_CASE(VK_ERROR_FRAGMENTATION)
        A4D_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        A4D_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
#undef A4D_RESULT_CASE
    default: return "VK_RESULT_UNKNOWN";
    }
}

}  // namespace a4d
