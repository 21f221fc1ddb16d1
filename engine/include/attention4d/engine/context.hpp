// The Vulkan context: instance, physical device, device and one graphics+compute queue.
//
// Either the engine creates everything itself (headless, any device type, lavapipe included), or
// it adopts the objects of a host application that already has a device. In the second case the
// engine never destroys what it did not create: tearing the context down releases the engine's
// own resources and leaves the host's instance, device and queue alive.
//
// Every engine object (buffers, images, renderers, pipelines) refers to its Context: destroy them
// all before the Context.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/validation_log.hpp"
#include "attention4d/engine/vulkan_functions.hpp"

namespace a4d {

class MemoryAllocator;

struct ContextOptions {
    // Enable VK_LAYER_KHRONOS_validation and a debug messenger that records into validation_log.
    bool validation = false;
    // Also enable the layer's synchronization validation (hazards between commands).
    bool synchronization_validation = false;
    // Receives what the layer reports; created by the context when validation is on and none given.
    std::shared_ptr<ValidationLog> validation_log;
    // Device choice: a device index or a case-insensitive substring of its name. Empty: the
    // A4D_DEVICE environment variable, else the best device (discrete > integrated > virtual > CPU).
    std::string device_selector;
    std::string application_name = "attention4d";
};

// The device features the engine relies on, and the optional ones it can use. For an adopted
// device these are the features the host enabled; for our own device, those we enabled.
struct DeviceFeatures {
    // Required.
    bool dynamic_rendering = false;
    bool synchronization2 = false;
    bool maintenance4 = false;  // SPIR-V from glslang for Vulkan 1.3 uses LocalSizeId
    bool geometry_shader = false;  // gl_PrimitiveID in the fragment shader needs it
    // Optional.
    bool host_query_reset = false;
    bool sampler_anisotropy = false;
    bool shader_buffer_float32_atomic_add = false;  // VK_EXT_shader_atomic_float
    bool shader_shared_float32_atomic_add = false;

    // Names of the required features that are false; empty when the device is usable.
    std::vector<std::string> missing_required() const;
};

// What a host application hands over when the engine should run on its device. The host keeps
// ownership of every handle; it must keep them alive until the Context is destroyed and must not
// use `queue` from another thread while the engine submits to it (Vulkan's external
// synchronization rule for queues).
struct ExternalDevice {
    VkInstance instance = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t queue_family_index = 0;
    PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
    // The features the host passed to vkCreateDevice (a VkPhysicalDeviceFeatures2 whose pNext
    // chain holds the Vulkan 1.1/1.2/1.3 feature structs and any extension feature structs).
    const VkPhysicalDeviceFeatures2* enabled_features = nullptr;
    // Whether the host enabled VK_EXT_debug_utils on its instance (then validation can hook in).
    bool instance_has_debug_utils = false;
};

class Context {
public:
    // Creates an instance and a device of our own. A4D_VALIDATION=1 in the environment turns on
    // validation (with synchronization validation) whatever the options say. Throws a4d::Error when no usable device exists
    // (the message lists every device seen and why it was passed over).
    static std::unique_ptr<Context> create(const ContextOptions& options = {});
    // Runs on a device the host application created; throws a4d::Error naming the missing
    // features when the host did not enable what the engine needs.
    static std::unique_ptr<Context> adopt(const ExternalDevice& external, const ContextOptions& options = {});

    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    const VulkanFunctions& vk() const { return vk_; }
    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_device_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queue_family_index() const { return queue_family_index_; }
    bool owns_device() const { return owns_device_; }

    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_properties_; }
    const DeviceFeatures& features() const { return features_; }
    // Nanoseconds per timestamp tick (fractional on some GPUs: never truncate it).
    double timestamp_period_ns() const { return properties_.limits.timestampPeriod; }
    bool timestamps_supported() const { return timestamps_supported_; }

    MemoryAllocator& allocator() { return *allocator_; }

    // Submits to the queue under a mutex, so engine objects used from several threads share it safely.
    void submit(const VkSubmitInfo2& submit, VkFence fence);

    // The validation log (null when validation is off).
    const std::shared_ptr<ValidationLog>& validation_log() const { return validation_log_; }

private:
    Context() = default;
    void finish_setup(const ContextOptions& options);

    VulkanFunctions vk_{};
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::uint32_t queue_family_index_ = 0;
    bool owns_instance_ = false;
    bool owns_device_ = false;
    bool timestamps_supported_ = false;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_properties_{};
    DeviceFeatures features_{};
    std::shared_ptr<ValidationLog> validation_log_;
    std::unique_ptr<MemoryAllocator> allocator_;
    std::mutex queue_mutex_;
};

// Reads which of the engine's features a physical device supports.
DeviceFeatures query_supported_features(const VulkanFunctions& vk, VkPhysicalDevice physical_device);

}  // namespace a4d
