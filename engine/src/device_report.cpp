#include "attention4d/engine/device_report.hpp"

#include <sstream>

#include <nlohmann/json.hpp>

#include "attention4d/engine/context.hpp"

namespace a4d {

namespace {
std::string type_name(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete_gpu";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated_gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual_gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
    }
}

nlohmann::json as_json(const DeviceReport& r) {
    return {{"deviceName", r.device_name},
            {"driverName", r.driver_name},
            {"driverInfo", r.driver_info},
            {"apiVersion", r.api_version},
            {"deviceType", r.device_type},
            {"vendorId", r.vendor_id},
            {"deviceId", r.device_id},
            {"subgroupSize", r.subgroup_size},
            {"maxComputeSharedMemorySize", r.max_compute_shared_memory},
            {"maxComputeWorkGroupInvocations", r.max_compute_workgroup_invocations},
            {"maxImageDimension2D", r.max_image_dimension_2d},
            {"maxColorAttachments", r.max_color_attachments},
            {"timestampPeriodNs", r.timestamp_period_ns},
            {"timestamps", r.timestamps},
            {"shaderBufferFloat32AtomicAdd", r.shader_buffer_float32_atomic_add},
            {"shaderSharedFloat32AtomicAdd", r.shader_shared_float32_atomic_add},
            {"samplerAnisotropy", r.sampler_anisotropy},
            {"deviceLocalMemoryBytes", r.device_local_memory_bytes},
            {"validation", r.validation},
            {"adoptedDevice", r.adopted_device}};
}
}  // namespace

DeviceReport make_device_report(const Context& context) {
    const auto& vk = context.vk();
    VkPhysicalDeviceVulkan11Properties v11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    VkPhysicalDeviceVulkan12Properties v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    v11.pNext = &v12;
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &v11;
    vk.vkGetPhysicalDeviceProperties2(context.physical_device(), &props2);
    const auto& p = props2.properties;

    DeviceReport r;
    r.device_name = p.deviceName;
    r.driver_name = v12.driverName;
    r.driver_info = v12.driverInfo;
    r.device_type = type_name(p.deviceType);
    r.api_version = std::to_string(VK_API_VERSION_MAJOR(p.apiVersion)) + "." + std::to_string(VK_API_VERSION_MINOR(p.apiVersion)) +
                    "." + std::to_string(VK_API_VERSION_PATCH(p.apiVersion));
    r.vendor_id = p.vendorID;
    r.device_id = p.deviceID;
    r.subgroup_size = v11.subgroupSize;
    r.max_compute_shared_memory = p.limits.maxComputeSharedMemorySize;
    r.max_compute_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
    r.max_image_dimension_2d = p.limits.maxImageDimension2D;
    r.max_color_attachments = p.limits.maxColorAttachments;
    r.timestamp_period_ns = p.limits.timestampPeriod;
    r.timestamps = context.timestamps_supported();
    r.shader_buffer_float32_atomic_add = context.features().shader_buffer_float32_atomic_add;
    r.shader_shared_float32_atomic_add = context.features().shader_shared_float32_atomic_add;
    r.sampler_anisotropy = context.features().sampler_anisotropy;
    const auto& memory = context.memory_properties();
    for (std::uint32_t i = 0; i < memory.memoryHeapCount; ++i) {
        if (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) r.device_local_memory_bytes += memory.memoryHeaps[i].size;
    }
    r.validation = context.validation_log() != nullptr;
    r.adopted_device = !context.owns_device();
    return r;
}

std::string to_json(const DeviceReport& report) { return as_json(report).dump(2); }

std::string to_text(const DeviceReport& report) {
    std::ostringstream out;
    const nlohmann::json fields = as_json(report);
    for (const auto& [key, value] : fields.items()) {
        out << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
    }
    return out.str();
}

}  // namespace a4d
