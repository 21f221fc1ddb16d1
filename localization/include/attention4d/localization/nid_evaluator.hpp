// Where the tracker's NID histograms are computed: a key frame's points stay with the evaluator,
// each live frame is handed over once, and every evaluation at a pose returns the histograms
// (nid.hpp). Implementations: the Vulkan kernels (nid_gpu.hpp) and the single-precision CPU
// kernel (nid_native.hpp).
//
// Which one a tracker uses (NidKernel):
//  - shared_atomics, private_chunks: the Vulkan kernels; shared_atomics is the default on a GPU.
//  - native_cpu: the default on a CPU device (lavapipe). There the shaders run on the same cores
//    as native code would, ~2× to 5× slower than it (`a4d bench nid`: ratio_to_native), so
//    the CPU kernel is what a laptop without a GPU should track with.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "attention4d/localization/nid.hpp"

namespace a4d {

class Context;

class NidEvaluator {
public:
    virtual ~NidEvaluator() = default;
    virtual void set_key_frame(const KeyFramePoints& key) = 0;
    virtual void set_live_image(const GreyImage& image) = 0;
    virtual NidHistograms histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key) = 0;
    // NID and its gradient (zero when with_gradient is false) at a pose: from the histograms, or
    // however else an implementation gets the same numbers faster.
    virtual NidValue evaluate(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key, bool with_gradient = true) {
        NidValue value = nid_from_histograms(histograms(intrinsics, live_from_key));
        if (!with_gradient) value.gradient.setZero();
        return value;
    }
    virtual std::size_t key_points() const = 0;
};

enum class NidKernel { shared_atomics, private_chunks, native_cpu };

// native_cpu on CPU devices, shared_atomics on GPUs.
NidKernel default_nid_kernel(const Context& context);

// "shared-atomics", "private-chunks", "native-cpu"; nullopt for any other name.
std::optional<NidKernel> nid_kernel_named(const std::string& name);
std::string nid_kernel_name(NidKernel kernel);

std::unique_ptr<NidEvaluator> make_nid_evaluator(Context& context, int bins, NidKernel kernel);

}  // namespace a4d
