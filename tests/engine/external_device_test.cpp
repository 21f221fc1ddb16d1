// The engine on a host application's device: the test creates its instance (with the
// validation layer and its own messenger) and device the way a host would, hands them over,
// renders, tears the engine down, and destroys its device. The layer must report no errors and
// no leaked objects (it reports leaks as errors while the device and instance are destroyed).
#include <cstring>
#include <vector>

#include <gtest/gtest.h>
#include <vulkan/vulkan.h>

#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL host_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* log = static_cast<ValidationLog*>(user);
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) log->record(ValidationLog::Severity::error, data->pMessage);
    else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) log->record(ValidationLog::Severity::warning, data->pMessage);
    return VK_FALSE;
}

// What a host application owns.
struct HostApplication {
    ValidationLog log;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    std::uint32_t family = 0;
    VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};

    explicit HostApplication(bool enable_engine_features) {
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
        app.pApplicationName = "host application";
        app.apiVersion = VK_API_VERSION_1_3;
        VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        messenger_info.messageSeverity =
            VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
        messenger_info.pfnUserCallback = host_callback;
        messenger_info.pUserData = &log;
        VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
        info.pNext = &messenger_info;
        info.pApplicationInfo = &app;
        info.enabledLayerCount = 1;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = 1;
        info.ppEnabledExtensionNames = &extension;
        if (vkCreateInstance(&info, nullptr, &instance) != VK_SUCCESS) throw Error("host: vkCreateInstance failed");
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
        create_messenger(instance, &messenger_info, nullptr, &messenger);

        std::uint32_t count = 1;
        std::vector<VkPhysicalDevice> devices(8);
        count = 8;
        vkEnumeratePhysicalDevices(instance, &count, devices.data());
        if (count == 0) throw Error("host: no device");
        physical_device = devices[0];
        std::uint32_t families = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &families, nullptr);
        std::vector<VkQueueFamilyProperties> props(families);
        vkGetPhysicalDeviceQueueFamilyProperties(physical_device, &families, props.data());
        for (std::uint32_t i = 0; i < families; ++i) {
            if (props[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
                family = i;
                break;
            }
        }
        // A host enables what it wants; here, what the engine documents it needs (or not).
        features2.pNext = &v12;
        v12.pNext = &v13;
        features2.features.geometryShader = enable_engine_features;
        v13.dynamicRendering = enable_engine_features;
        v13.synchronization2 = enable_engine_features;
        v13.maintenance4 = enable_engine_features;
        v12.hostQueryReset = VK_TRUE;
        const float priority = 1.0f;
        VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
        queue_info.queueFamilyIndex = family;
        queue_info.queueCount = 1;
        queue_info.pQueuePriorities = &priority;
        VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
        device_info.pNext = &features2;
        device_info.queueCreateInfoCount = 1;
        device_info.pQueueCreateInfos = &queue_info;
        if (vkCreateDevice(physical_device, &device_info, nullptr, &device) != VK_SUCCESS) throw Error("host: vkCreateDevice failed");
        vkGetDeviceQueue(device, family, 0, &queue);
    }

    ExternalDevice handover() const {
        ExternalDevice external;
        external.instance = instance;
        external.physical_device = physical_device;
        external.device = device;
        external.queue = queue;
        external.queue_family_index = family;
        external.get_instance_proc_addr = vkGetInstanceProcAddr;
        external.enabled_features = &features2;
        external.instance_has_debug_utils = true;
        return external;
    }

    ~HostApplication() {
        if (device) vkDestroyDevice(device, nullptr);  // the layer reports leaked child objects here
        auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (messenger) destroy_messenger(instance, messenger, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
    }
};

TEST(ExternalDevice, EngineRendersOnTheHostDeviceAndLeavesItIntact) {
    auto host = std::make_unique<HostApplication>(true);
    {
        auto engine_log = std::make_shared<ValidationLog>();
        ContextOptions options;
        options.validation = true;
        options.validation_log = engine_log;
        auto context = Context::adopt(host->handover(), options);
        EXPECT_FALSE(context->owns_device());
        EXPECT_EQ(context->device(), host->device);
        {
            OffscreenRenderer renderer(*context);
            DrawInstance cube;
            cube.model = renderer.add_model(std::make_shared<SceneData>(make_cube(0.5, true)));
            cube.object_id = 99;
            cube.world_from_model.translation() = Eigen::Vector3d(0, 0, 3);
            RenderView view;
            view.intrinsics = {200, 200, 99.5, 99.5, 0, 200, 200};
            const IdPatch image = renderer.render_full(view, {cube});
            EXPECT_EQ(image.object[image.index(100, 100)], 99u);
            EXPECT_EQ(image.object[image.index(0, 0)], gpu::kNoId);
        }
        context.reset();
        test::expect_no_validation_errors(*engine_log);
    }
    // The host's device and queue still work after the engine is gone.
    EXPECT_EQ(vkDeviceWaitIdle(host->device), VK_SUCCESS);
    EXPECT_EQ(vkQueueWaitIdle(host->queue), VK_SUCCESS);
    test::expect_no_validation_errors(host->log);
}

TEST(ExternalDevice, NoLeaksReportedWhenTheHostDestroysItsDevice) {
    ValidationLog* log = nullptr;
    std::uint32_t errors = 0, warnings = 0;
    std::vector<std::string> messages;
    {
        HostApplication host(true);
        log = &host.log;
        {
            auto context = Context::adopt(host.handover());
            OffscreenRenderer renderer(*context);
            DrawInstance quad;
            quad.model = renderer.add_model(std::make_shared<SceneData>(make_textured_quad(1.0, 32)));
            quad.world_from_model.translation() = Eigen::Vector3d(0, 0, 2);
            RenderView view;
            view.intrinsics = {100, 100, 49.5, 49.5, 0, 100, 100};
            const PixelRect centre{45, 45, 10, 10};
            const RenderResult result = renderer.render(view, {quad}, {&centre, 1});
            EXPECT_EQ(result.patches.at(0).object[0], 0u);
        }
        vkDestroyDevice(host.device, nullptr);
        host.device = VK_NULL_HANDLE;
        errors = log->error_count();
        warnings = log->warning_count();
        messages = log->messages();
    }
    std::printf("[validation] host messenger: %u errors, %u warnings\n", errors, warnings);
    for (const auto& m : messages) std::printf("[validation] %s\n", m.c_str());
    EXPECT_EQ(errors, 0u) << "objects leaked or misused on the host's device";
    EXPECT_EQ(warnings, 0u);
}

TEST(ExternalDevice, MissingFeaturesAreNamed) {
    HostApplication host(false);
    try {
        auto context = Context::adopt(host.handover());
        FAIL() << "adopt should have refused a device without the engine's features";
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("dynamicRendering"), std::string::npos) << message;
        EXPECT_NE(message.find("geometryShader"), std::string::npos) << message;
    }
    EXPECT_EQ(host.log.error_count(), 0u);
}

}  // namespace
}  // namespace a4d
