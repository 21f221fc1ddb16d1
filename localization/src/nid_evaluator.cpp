#include "attention4d/localization/nid_evaluator.hpp"

#include "attention4d/engine/context.hpp"
#include "attention4d/localization/nid_gpu.hpp"
#include "attention4d/localization/nid_native.hpp"

namespace a4d {

NidKernel default_nid_kernel(const Context& context) {
    return context.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? NidKernel::native_cpu : NidKernel::shared_atomics;
}

std::optional<NidKernel> nid_kernel_named(const std::string& name) {
    if (name == "shared-atomics") return NidKernel::shared_atomics;
    if (name == "private-chunks") return NidKernel::private_chunks;
    if (name == "native-cpu") return NidKernel::native_cpu;
    return std::nullopt;
}

std::string nid_kernel_name(NidKernel kernel) {
    switch (kernel) {
    case NidKernel::shared_atomics: return "shared-atomics";
    case NidKernel::private_chunks: return "private-chunks";
    case NidKernel::native_cpu: return "native-cpu";
    }
    return "unknown";
}

std::unique_ptr<NidEvaluator> make_nid_evaluator(Context& context, int bins, NidKernel kernel) {
    if (kernel == NidKernel::native_cpu) return std::make_unique<NidNative>(bins);
    return std::make_unique<NidGpu>(context, bins, kernel);
}

}  // namespace a4d
