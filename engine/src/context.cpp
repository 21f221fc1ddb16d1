#include "attention4d/engine/context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <sstream>

#include <vulkan/vulkan.h>

#include "attention4d/engine/error.hpp"
#include "attention4d/core/fault_injection.hpp"
#include "attention4d/engine/memory_allocator.hpp"

namespace a4d {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
    auto* log = static_cast<ValidationLog*>(user);
    const std::string message = data->pMessage ? data->pMessage : "(no message)";
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        log->record(ValidationLog::Severity::error, message);
    } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        log->record(ValidationLog::Severity::warning, message);
    }
    return VK_FALSE;  // never abort the call: the test decides what a message means
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(ValidationLog* log) {
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    info.pfnUserCallback = debug_callback;
    info.pUserData = log;
    return info;
}

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
    return text;
}

int device_type_rank(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
    }
}

// The first queue family that does graphics and compute (the spec guarantees one on any device
// with graphics); -1 when there is none.
int find_queue_family(const VulkanFunctions& vk, VkPhysicalDevice physical_device) {
    std::uint32_t count = 0;
    vk.vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vk.vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &count, families.data());
    for (std::uint32_t i = 0; i < count; ++i) {
        const auto flags = families[i].queueFlags;
        if ((flags & VK_QUEUE_GRAPHICS_BIT) && (flags & VK_QUEUE_COMPUTE_BIT)) return static_cast<int>(i);
    }
    return -1;
}

bool has_device_extension(const VulkanFunctions& vk, VkPhysicalDevice physical_device, const char* name) {
    std::uint32_t count = 0;
    vk.vkEnumerateDeviceExtensionProperties(physical_device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vk.vkEnumerateDeviceExtensionProperties(physical_device, nullptr, &count, extensions.data());
    return std::any_of(extensions.begin(), extensions.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

// Reads the feature flags the engine cares about out of a VkPhysicalDeviceFeatures2 chain, which
// may hold the core Vulkan 1.2/1.3 structs or the individual (promoted) extension structs.
DeviceFeatures features_from_chain(const VkPhysicalDeviceFeatures2& features2) {
    DeviceFeatures f;
    f.geometry_shader = features2.features.geometryShader;
    f.sampler_anisotropy = features2.features.samplerAnisotropy;
    for (auto* node = static_cast<const VkBaseInStructure*>(features2.pNext); node; node = node->pNext) {
        switch (node->sType) {
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES: {
            auto* v12 = reinterpret_cast<const VkPhysicalDeviceVulkan12Features*>(node);
            f.host_query_reset |= v12->hostQueryReset;
            break;
        }
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES: {
            auto* v13 = reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(node);
            f.dynamic_rendering |= v13->dynamicRendering;
            f.synchronization2 |= v13->synchronization2;
            f.maintenance4 |= v13->maintenance4;
            break;
        }
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES:
            f.dynamic_rendering |= reinterpret_cast<const VkPhysicalDeviceDynamicRenderingFeatures*>(node)->dynamicRendering;
            break;
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SYNCHRONIZATION_2_FEATURES:
            f.synchronization2 |= reinterpret_cast<const VkPhysicalDeviceSynchronization2Features*>(node)->synchronization2;
            break;
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_FEATURES:
            f.maintenance4 |= reinterpret_cast<const VkPhysicalDeviceMaintenance4Features*>(node)->maintenance4;
            break;
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_HOST_QUERY_RESET_FEATURES:
            f.host_query_reset |= reinterpret_cast<const VkPhysicalDeviceHostQueryResetFeatures*>(node)->hostQueryReset;
            break;
        case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT: {
            auto* af = reinterpret_cast<const VkPhysicalDeviceShaderAtomicFloatFeaturesEXT*>(node);
            f.shader_buffer_float32_atomic_add |= af->shaderBufferFloat32AtomicAdd;
            f.shader_shared_float32_atomic_add |= af->shaderSharedFloat32AtomicAdd;
            break;
        }
        default: break;
        }
    }
    return f;
}

// Feature structs for querying or enabling, chained in a fixed order.
struct FeatureChain {
    VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};

    explicit FeatureChain(bool with_atomic_float) {
        features2.pNext = &v12;
        v12.pNext = &v13;
        v13.pNext = with_atomic_float ? &atomic_float : nullptr;
    }
    FeatureChain(const FeatureChain&) = delete;
};

std::string device_type_name(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
    }
}

std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
    return out;
}

}  // namespace

std::vector<std::string> DeviceFeatures::missing_required() const {
    std::vector<std::string> missing;
    if (!dynamic_rendering) missing.emplace_back("dynamicRendering");
    if (!synchronization2) missing.emplace_back("synchronization2");
    if (!maintenance4) missing.emplace_back("maintenance4");
    if (!geometry_shader) missing.emplace_back("geometryShader");
    return missing;
}

DeviceFeatures query_supported_features(const VulkanFunctions& vk, VkPhysicalDevice physical_device) {
    const bool atomic_float = has_device_extension(vk, physical_device, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    FeatureChain chain(atomic_float);
    vk.vkGetPhysicalDeviceFeatures2(physical_device, &chain.features2);
    return features_from_chain(chain.features2);
}

std::unique_ptr<Context> Context::create(const ContextOptions& requested) {
    // A4D_VALIDATION=1 turns validation on for any program (the CLI's tests use it).
    ContextOptions options = requested;
    if (const char* env = std::getenv("A4D_VALIDATION"); env && std::string(env) == "1") {
        options.validation = true;
        options.synchronization_validation = true;
    }
    std::unique_ptr<Context> context(new Context());
    Context& c = *context;
    c.vk_.load_global(::vkGetInstanceProcAddr);

    std::uint32_t loader_version = VK_API_VERSION_1_0;
    c.vk_.vkEnumerateInstanceVersion(&loader_version);
    if (loader_version < VK_API_VERSION_1_3) {
        throw Error("the Vulkan loader supports only API " + std::to_string(VK_API_VERSION_MAJOR(loader_version)) + "." +
                    std::to_string(VK_API_VERSION_MINOR(loader_version)) + "; attention4d needs Vulkan 1.3");
    }

    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    if (options.validation) {
        std::uint32_t count = 0;
        c.vk_.vkEnumerateInstanceLayerProperties(&count, nullptr);
        std::vector<VkLayerProperties> available(count);
        c.vk_.vkEnumerateInstanceLayerProperties(&count, available.data());
        const bool found = std::any_of(available.begin(), available.end(), [](const VkLayerProperties& l) {
            return std::strcmp(l.layerName, kValidationLayer) == 0;
        });
        if (!found) {
            throw Error(std::string("validation was requested but ") + kValidationLayer +
                        " is not installed (Debian package vulkan-validationlayers)");
        }
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        c.validation_log_ = options.validation_log ? options.validation_log : std::make_shared<ValidationLog>();
    }

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = options.application_name.c_str();
    app.pEngineName = "attention4d";
    app.apiVersion = VK_API_VERSION_1_3;

    VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    instance_info.pApplicationInfo = &app;
    instance_info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    instance_info.ppEnabledLayerNames = layers.data();
    instance_info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    instance_info.ppEnabledExtensionNames = extensions.data();

    // The messenger in pNext also catches what happens inside vkCreateInstance/vkDestroyInstance.
    VkDebugUtilsMessengerCreateInfoEXT instance_messenger{};
    VkValidationFeaturesEXT validation_features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    const VkValidationFeatureEnableEXT sync_validation = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    if (options.validation) {
        instance_messenger = messenger_info(c.validation_log_.get());
        if (options.synchronization_validation) {
            validation_features.enabledValidationFeatureCount = 1;
            validation_features.pEnabledValidationFeatures = &sync_validation;
            instance_messenger.pNext = &validation_features;
        }
        instance_info.pNext = &instance_messenger;
    }
    vk_check(c.vk_.vkCreateInstance(&instance_info, nullptr, &c.instance_), "vkCreateInstance");
    c.owns_instance_ = true;
    c.vk_.load_instance(c.instance_);

    if (options.validation) {
        const auto info = messenger_info(c.validation_log_.get());
        vk_check(c.vk_.vkCreateDebugUtilsMessengerEXT(c.instance_, &info, nullptr, &c.messenger_),
                 "vkCreateDebugUtilsMessengerEXT");
    }

    // Pick a device.
    std::uint32_t device_count = 0;
    c.vk_.vkEnumeratePhysicalDevices(c.instance_, &device_count, nullptr);
    std::vector<VkPhysicalDevice> devices(device_count);
    c.vk_.vkEnumeratePhysicalDevices(c.instance_, &device_count, devices.data());
    if (devices.empty()) {
        throw Error("no Vulkan device found (on a machine without a GPU install mesa-vulkan-drivers for lavapipe)");
    }

    std::string selector = options.device_selector;
    if (selector.empty()) {
        if (const char* env = std::getenv("A4D_DEVICE")) selector = env;
    }

    std::vector<std::string> rejected;
    int best = -1;
    int best_rank = -1;
    for (std::size_t i = 0; i < devices.size(); ++i) {
        VkPhysicalDeviceProperties props{};
        c.vk_.vkGetPhysicalDeviceProperties(devices[i], &props);
        const std::string label = "#" + std::to_string(i) + " " + props.deviceName + " (" +
                                  device_type_name(props.deviceType) + ")";
        if (!selector.empty()) {
            const bool is_index = std::all_of(selector.begin(), selector.end(), ::isdigit);
            const bool chosen = is_index ? std::stoul(selector) == i
                                         : lower(props.deviceName).find(lower(selector)) != std::string::npos;
            if (!chosen) {
                rejected.push_back(label + ": not selected by '" + selector + "'");
                continue;
            }
        }
        if (props.apiVersion < VK_API_VERSION_1_3) {
            rejected.push_back(label + ": supports Vulkan " + std::to_string(VK_API_VERSION_MAJOR(props.apiVersion)) +
                               "." + std::to_string(VK_API_VERSION_MINOR(props.apiVersion)) + " only");
            continue;
        }
        if (find_queue_family(c.vk_, devices[i]) < 0) {
            rejected.push_back(label + ": no graphics+compute queue");
            continue;
        }
        const auto missing = query_supported_features(c.vk_, devices[i]).missing_required();
        if (!missing.empty()) {
            rejected.push_back(label + ": lacks " + join(missing));
            continue;
        }
        const int rank = device_type_rank(props.deviceType);
        if (rank > best_rank) {
            best_rank = rank;
            best = static_cast<int>(i);
        }
    }
    if (best < 0) throw Error("no usable Vulkan device: " + join(rejected));
    c.physical_device_ = devices[static_cast<std::size_t>(best)];
    c.queue_family_index_ = static_cast<std::uint32_t>(find_queue_family(c.vk_, c.physical_device_));

    // Enable what we need and the optional features the device has.
    const DeviceFeatures supported = query_supported_features(c.vk_, c.physical_device_);
    const bool atomic_float = supported.shader_buffer_float32_atomic_add || supported.shader_shared_float32_atomic_add;
    FeatureChain enable(atomic_float);
    enable.features2.features.geometryShader = VK_TRUE;
    enable.features2.features.samplerAnisotropy = supported.sampler_anisotropy;
    enable.v12.hostQueryReset = supported.host_query_reset;
    enable.v13.dynamicRendering = VK_TRUE;
    enable.v13.synchronization2 = VK_TRUE;
    enable.v13.maintenance4 = VK_TRUE;
    enable.atomic_float.shaderBufferFloat32AtomicAdd = supported.shader_buffer_float32_atomic_add;
    enable.atomic_float.shaderSharedFloat32AtomicAdd = supported.shader_shared_float32_atomic_add;

    std::vector<const char*> device_extensions;
    if (atomic_float) device_extensions.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = c.queue_family_index_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.pNext = &enable.features2;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = static_cast<std::uint32_t>(device_extensions.size());
    device_info.ppEnabledExtensionNames = device_extensions.data();
    vk_check(c.vk_.vkCreateDevice(c.physical_device_, &device_info, nullptr, &c.device_), "vkCreateDevice");
    c.owns_device_ = true;
    c.vk_.load_device(c.device_);
    c.vk_.vkGetDeviceQueue(c.device_, c.queue_family_index_, 0, &c.queue_);
    c.features_ = features_from_chain(enable.features2);
    c.finish_setup(options);
    return context;
}

std::unique_ptr<Context> Context::adopt(const ExternalDevice& external, const ContextOptions& options) {
    if (!external.instance || !external.physical_device || !external.device || !external.queue ||
        !external.get_instance_proc_addr) {
        throw Error("Context::adopt: instance, physical device, device, queue and vkGetInstanceProcAddr are all required");
    }
    if (!external.enabled_features) {
        throw Error("Context::adopt: the host must say which features it enabled (ExternalDevice::enabled_features)");
    }
    std::unique_ptr<Context> context(new Context());
    Context& c = *context;
    c.vk_.load_global(external.get_instance_proc_addr);
    c.instance_ = external.instance;
    c.vk_.load_instance(c.instance_);
    c.physical_device_ = external.physical_device;
    c.device_ = external.device;
    c.queue_ = external.queue;
    c.queue_family_index_ = external.queue_family_index;

    VkPhysicalDeviceProperties props{};
    c.vk_.vkGetPhysicalDeviceProperties(c.physical_device_, &props);
    if (props.apiVersion < VK_API_VERSION_1_3) throw Error(std::string(props.deviceName) + " does not support Vulkan 1.3");
    c.features_ = features_from_chain(*external.enabled_features);
    const auto missing = c.features_.missing_required();
    if (!missing.empty()) {
        throw Error("the host application's device was created without features attention4d needs: " + join(missing));
    }
    c.vk_.load_device(c.device_);

    if (options.validation && external.instance_has_debug_utils && c.vk_.vkCreateDebugUtilsMessengerEXT) {
        c.validation_log_ = options.validation_log ? options.validation_log : std::make_shared<ValidationLog>();
        const auto info = messenger_info(c.validation_log_.get());
        vk_check(c.vk_.vkCreateDebugUtilsMessengerEXT(c.instance_, &info, nullptr, &c.messenger_),
                 "vkCreateDebugUtilsMessengerEXT");
    }
    c.finish_setup(options);
    return context;
}

void Context::finish_setup(const ContextOptions& /*options*/) {
    vk_.vkGetPhysicalDeviceProperties(physical_device_, &properties_);
    vk_.vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);
    std::uint32_t count = 0;
    vk_.vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vk_.vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &count, families.data());
    timestamps_supported_ = queue_family_index_ < count && families[queue_family_index_].timestampValidBits > 0 &&
                            properties_.limits.timestampPeriod > 0.0f;
    allocator_ = std::make_unique<MemoryAllocator>(*this);
}

void Context::submit(const VkSubmitInfo2& submit, VkFence fence) {
    std::lock_guard lock(queue_mutex_);
    // Injected: nothing is submitted, so the caller's fence is never signalled — callers throw
    // before waiting on it, as they must after a real device loss.
    if (fault_injection::fail_now(fault_injection::Site::queue_submit)) {
        throw VulkanError(VK_ERROR_DEVICE_LOST, std::string("vkQueueSubmit2") + fault_injection::kInjectedNote);
    }
    vk_check(vk_.vkQueueSubmit2(queue_, 1, &submit, fence), "vkQueueSubmit2");
}

Context::~Context() {
    // On an adopted device the host may be submitting from other threads; our own work is always
    // waited for by fences, so only a device of our own is drained here.
    if (owns_device_ && device_) vk_.vkDeviceWaitIdle(device_);
    allocator_.reset();
    if (owns_device_ && device_) vk_.vkDestroyDevice(device_, nullptr);
    if (messenger_) vk_.vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
    if (owns_instance_ && instance_) vk_.vkDestroyInstance(instance_, nullptr);
    if (validation_log_ && owns_instance_) {
        std::fprintf(stderr, "[validation] %u errors, %u warnings\n", validation_log_->error_count(),
                     validation_log_->warning_count());
    }
}

}  // namespace a4d
