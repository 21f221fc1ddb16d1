// A VkShaderModule made from SPIR-V embedded at build time; destroys itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <vulkan/vulkan_core.h>

namespace a4d {

class Context;

class ShaderModule {
public:
    ShaderModule(Context& context, std::span<const std::uint32_t> spirv);
    ~ShaderModule();
    ShaderModule(const ShaderModule&) = delete;
    ShaderModule& operator=(const ShaderModule&) = delete;
    VkShaderModule handle() const { return module_; }

private:
    Context& context_;
    VkShaderModule module_ = VK_NULL_HANDLE;
};

}  // namespace a4d
