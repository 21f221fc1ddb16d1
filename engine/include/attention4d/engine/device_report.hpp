// What `a4d info` shows: the device the engine runs on and the limits and features the later
// stages care about (float atomics and shared memory for the NID histograms, subgroup size,
// timestamp period for profiling).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace a4d {

class Context;

struct DeviceReport {
    std::string device_name, driver_name, driver_info, device_type, api_version;
    std::uint32_t vendor_id = 0, device_id = 0;
    std::uint32_t subgroup_size = 0;
    std::uint32_t max_compute_shared_memory = 0;
    std::uint32_t max_compute_workgroup_invocations = 0;
    std::uint32_t max_image_dimension_2d = 0;
    std::uint32_t max_color_attachments = 0;
    double timestamp_period_ns = 0;
    bool timestamps = false;
    bool shader_buffer_float32_atomic_add = false;
    bool shader_shared_float32_atomic_add = false;
    bool sampler_anisotropy = false;
    std::uint64_t device_local_memory_bytes = 0;
    bool validation = false;
    bool adopted_device = false;
};

DeviceReport make_device_report(const Context& context);
// JSON object; keys deviceName, driverName, apiVersion, deviceType and the rest in camelCase.
std::string to_json(const DeviceReport& report);
// Lines for a person: "name: value".
std::string to_text(const DeviceReport& report);

}  // namespace a4d
