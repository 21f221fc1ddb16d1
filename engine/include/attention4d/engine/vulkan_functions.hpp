// The Vulkan entry points the engine calls, loaded per context through the
// vkGetInstanceProcAddr it was given. The engine never calls the loader's exported symbols, so
// it works unchanged on a host application's device, whatever loader (or layer stack) the host
// uses, and two contexts on two devices never share function pointers.
#pragma once

#include <vulkan/vulkan_core.h>

namespace a4d {

#define A4D_GLOBAL_FUNCTIONS(X)               \
    X(vkCreateInstance)                       \
    X(vkEnumerateInstanceExtensionProperties) \
    X(vkEnumerateInstanceLayerProperties)     \
    X(vkEnumerateInstanceVersion)

#define A4D_INSTANCE_FUNCTIONS(X)                 \
    X(vkDestroyInstance)                          \
    X(vkEnumeratePhysicalDevices)                 \
    X(vkGetPhysicalDeviceProperties)              \
    X(vkGetPhysicalDeviceProperties2)             \
    X(vkGetPhysicalDeviceFeatures2)               \
    X(vkGetPhysicalDeviceMemoryProperties)        \
    X(vkGetPhysicalDeviceQueueFamilyProperties)   \
    X(vkGetPhysicalDeviceFormatProperties)        \
    X(vkEnumerateDeviceExtensionProperties)       \
    X(vkCreateDevice)                             \
    X(vkGetDeviceProcAddr)

// Optional instance functions: VK_EXT_debug_utils is present only when asked for.
#define A4D_DEBUG_UTILS_FUNCTIONS(X)  \
    X(vkCreateDebugUtilsMessengerEXT) \
    X(vkDestroyDebugUtilsMessengerEXT)

#define A4D_DEVICE_FUNCTIONS(X)              \
    X(vkDestroyDevice)                       \
    X(vkGetDeviceQueue)                      \
    X(vkDeviceWaitIdle)                      \
    X(vkQueueSubmit2)                        \
    X(vkQueueWaitIdle)                       \
    X(vkAllocateMemory)                      \
    X(vkFreeMemory)                          \
    X(vkMapMemory)                           \
    X(vkUnmapMemory)                         \
    X(vkFlushMappedMemoryRanges)             \
    X(vkInvalidateMappedMemoryRanges)        \
    X(vkCreateBuffer)                        \
    X(vkDestroyBuffer)                       \
    X(vkGetBufferMemoryRequirements)         \
    X(vkBindBufferMemory)                    \
    X(vkCreateBufferView)                    \
    X(vkDestroyBufferView)                   \
    X(vkCreateImage)                         \
    X(vkDestroyImage)                        \
    X(vkGetImageMemoryRequirements)          \
    X(vkBindImageMemory)                     \
    X(vkCreateImageView)                     \
    X(vkDestroyImageView)                    \
    X(vkCreateSampler)                       \
    X(vkDestroySampler)                      \
    X(vkCreateFence)                         \
    X(vkDestroyFence)                        \
    X(vkResetFences)                         \
    X(vkWaitForFences)                       \
    X(vkCreateCommandPool)                   \
    X(vkDestroyCommandPool)                  \
    X(vkResetCommandPool)                    \
    X(vkAllocateCommandBuffers)              \
    X(vkFreeCommandBuffers)                  \
    X(vkBeginCommandBuffer)                  \
    X(vkEndCommandBuffer)                    \
    X(vkCreateShaderModule)                  \
    X(vkDestroyShaderModule)                 \
    X(vkCreateDescriptorSetLayout)           \
    X(vkDestroyDescriptorSetLayout)          \
    X(vkCreateDescriptorPool)                \
    X(vkDestroyDescriptorPool)               \
    X(vkResetDescriptorPool)                 \
    X(vkAllocateDescriptorSets)              \
    X(vkUpdateDescriptorSets)                \
    X(vkCreatePipelineLayout)                \
    X(vkDestroyPipelineLayout)               \
    X(vkCreateGraphicsPipelines)             \
    X(vkCreateComputePipelines)              \
    X(vkDestroyPipeline)                     \
    X(vkCreateQueryPool)                     \
    X(vkDestroyQueryPool)                    \
    X(vkResetQueryPool)                      \
    X(vkGetQueryPoolResults)                 \
    X(vkCmdResetQueryPool)                   \
    X(vkCmdWriteTimestamp2)                  \
    X(vkCmdPipelineBarrier2)                 \
    X(vkCmdBeginRendering)                   \
    X(vkCmdEndRendering)                     \
    X(vkCmdBindPipeline)                     \
    X(vkCmdBindDescriptorSets)               \
    X(vkCmdBindVertexBuffers)                \
    X(vkCmdBindIndexBuffer)                  \
    X(vkCmdPushConstants)                    \
    X(vkCmdSetViewport)                      \
    X(vkCmdSetScissor)                       \
    X(vkCmdDrawIndexed)                      \
    X(vkCmdDispatch)                         \
    X(vkCmdCopyBuffer)                       \
    X(vkCmdCopyBufferToImage)                \
    X(vkCmdCopyImageToBuffer)                \
    X(vkCmdBlitImage)                        \
    X(vkCmdFillBuffer)

struct VulkanFunctions {
#define A4D_DECLARE_POINTER(name) PFN_##name name = nullptr;
    PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
    A4D_GLOBAL_FUNCTIONS(A4D_DECLARE_POINTER)
    A4D_INSTANCE_FUNCTIONS(A4D_DECLARE_POINTER)
    A4D_DEBUG_UTILS_FUNCTIONS(A4D_DECLARE_POINTER)
    A4D_DEVICE_FUNCTIONS(A4D_DECLARE_POINTER)
#undef A4D_DECLARE_POINTER

    // Each step throws a4d::Error naming the first entry point it could not resolve.
    void load_global(PFN_vkGetInstanceProcAddr get_instance_proc_addr);
    void load_instance(VkInstance instance);
    void load_device(VkDevice device);
};

}  // namespace a4d
