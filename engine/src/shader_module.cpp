#include "attention4d/engine/shader_module.hpp"

#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"

namespace a4d {

ShaderModule::ShaderModule(Context& context, std::span<const std::uint32_t> spirv) : context_(context) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size_bytes();
    info.pCode = spirv.data();
    vk_check(context.vk().vkCreateShaderModule(context.device(), &info, nullptr, &module_), "vkCreateShaderModule");
}

ShaderModule::~ShaderModule() { context_.vk().vkDestroyShaderModule(context_.device(), module_, nullptr); }

}  // namespace a4d
