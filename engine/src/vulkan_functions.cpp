#include "attention4d/engine/vulkan_functions.hpp"

#include "attention4d/core/error.hpp"

namespace a4d {

namespace {
template <typename Pointer>
void require(Pointer pointer, const char* name) {
    if (pointer == nullptr) throw Error(std::string("Vulkan entry point ") + name + " is not available");
}
}  // namespace

void VulkanFunctions::load_global(PFN_vkGetInstanceProcAddr get_instance_proc_addr) {
    require(get_instance_proc_addr, "vkGetInstanceProcAddr");
    vkGetInstanceProcAddr = get_instance_proc_addr;
#define A4D_LOAD(name)                                                                      \
    name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(VK_NULL_HANDLE, #name));     \
    require(name, #name);
    A4D_GLOBAL_FUNCTIONS(A4D_LOAD)
#undef A4D_LOAD
}

void VulkanFunctions::load_instance(VkInstance instance) {
#define A4D_LOAD(name)                                                               \
    name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(instance, #name));    \
    require(name, #name);
    A4D_INSTANCE_FUNCTIONS(A4D_LOAD)
#undef A4D_LOAD
    // Present only when VK_EXT_debug_utils was enabled; null otherwise, and checked at use.
#define A4D_LOAD_OPTIONAL(name) \
    name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(instance, #name));
    A4D_DEBUG_UTILS_FUNCTIONS(A4D_LOAD_OPTIONAL)
#undef A4D_LOAD_OPTIONAL
}

void VulkanFunctions::load_device(VkDevice device) {
#define A4D_LOAD(name)                                                           \
    name = reinterpret_cast<PFN_##name>(vkGetDeviceProcAddr(device, #name));    \
    require(name, #name);
    A4D_DEVICE_FUNCTIONS(A4D_LOAD)
#undef A4D_LOAD
}

}  // namespace a4d
