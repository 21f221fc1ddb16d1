// NID histograms on the GPU: the key frame's points stay on the device; per evaluation the pose
// is pushed and only the 7 small histograms (7·bins² floats) are read back. Two kernels:
//  - shared_atomics (nid_histogram.comp): one invocation per key-frame pixel, float atomics into
//    a workgroup copy in shared memory, merged into the global one. What GPUs are built for;
//    needs VK_EXT_shader_atomic_float.
//  - private_chunks (nid_chunks.comp + nid_reduce.comp): the key frame is sorted by reference bin
//    once; each invocation accumulates a chunk of points that share their reference bins into a
//    private band, and a second pass sums the bands. No atomics: on a CPU driver (lavapipe) an
//    atomic costs ~3.6 ns and dominated the first kernel's time. Its kernels read the key frame,
//    the live image (each pixel's 2 × 2 neighbourhood) and the gradient's coefficients as texel
//    buffers, which lavapipe fetches as gathers (a storage buffer it reads a lane at a time).
// evaluate() with private_chunks needs no derivative histograms: the chunks sum the joint
// histogram alone, the host adds their bands and turns the sum into NID and the gradient's
// coefficients (nid_gradient_coefficients), and a third kernel (nid_gradient_chunks.comp) sums
// each point's coefficient-weighted derivative into six numbers a chunk. Two submissions of one
// dispatch each: on lavapipe a dispatch costs about as much as a submission's round trip.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <vector>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/compute_pipeline.hpp"
#include "attention4d/engine/gpu_profiler.hpp"
#include "attention4d/engine/texel_buffer_view.hpp"
#include "attention4d/localization/nid.hpp"
#include "attention4d/localization/nid_evaluator.hpp"

namespace a4d {

class Context;

struct NidGpuTiming {
    double gpu_ms = -1;  // between timestamps around the dispatch (-1: no timestamps)
    double wall_ms = 0;  // record, submit, wait, read back and convert
};

class NidGpu final : public NidEvaluator {
public:
    // Throws a4d::Error when the kernel cannot run on the device (float atomics, shared memory).
    // chunk_points: points per invocation of the chunk kernels. 256 measured best on lavapipe
    // (320×240 evaluate: 128 → 1.65 ms, 256 → 1.57, 512 → 1.59, 1024 → 1.64); the kernels'
    // loops over a chunk's points stay far under lavapipe's ~65k-iteration cut-off.
    // workgroup_size 0: 64 for shared_atomics (shared-memory clears and merges are per
    // workgroup), 8 for private_chunks (lavapipe's SIMD width; few invocations per chunk pass).
    NidGpu(Context& context, int bins = 16, NidKernel kernel = NidKernel::private_chunks, std::uint32_t workgroup_size = 0,
           std::uint32_t chunk_points = 256);

    void set_key_frame(const KeyFramePoints& key) override;
    // The live image stays in host-visible memory; call again for every new frame.
    void set_live_image(const GreyImage& image) override;
    // The histograms, with the kernel's GPU time and the wall time when `timing` is given.
    NidHistograms histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key, NidGpuTiming* timing);

    int bins() const { return bins_; }
    NidKernel kernel() const { return kernel_; }
    std::size_t key_points() const override { return key_count_; }
    NidHistograms histograms(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key) override {
        return histograms(intrinsics, live_from_key, nullptr);
    }
    // private_chunks: the joint histogram's chunk pass (its bands summed here), then (with_gradient)
    // the coefficient-weighted gradient pass; shared_atomics: from the histograms.
    NidValue evaluate(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key, bool with_gradient = true) override;

private:
    // What a kernel binding reads or writes: a storage buffer or a texel buffer.
    struct Binding {
        Binding(const Buffer& storage) : buffer(storage.handle()) {}
        Binding(const TexelBufferView& texels) : view(texels.handle()) {}
        VkBuffer buffer = VK_NULL_HANDLE;
        VkBufferView view = VK_NULL_HANDLE;
    };
    // A descriptor set of `bindings`, bound in order, for one of the kernels.
    VkDescriptorSet descriptor_set(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings);
    // A chunk pass: `chunks` writes each chunk's band into `bands` and its point count into counts_.
    void record_chunk_pass(VkCommandBuffer cmd, const void* push, const ComputePipeline& chunks, const Buffer& bands);
    // Ends the recording with the kernels' writes made visible to the host, submits it, waits,
    // and returns `buffer`'s floats.
    const float* submit_and_read(VkCommandBuffer cmd, Buffer& buffer);

    Context& context_;
    int bins_;
    NidKernel kernel_;
    std::uint32_t workgroup_size_;
    std::uint32_t chunk_points_;
    CommandRunner runner_;
    std::unique_ptr<ComputePipeline> pipeline_;  // shared_atomics, or the chunk pass
    std::unique_ptr<ComputePipeline> reduce_;    // private_chunks' second pass
    // evaluate()'s passes (private_chunks): the joint histogram's chunk pass, the gradient pass.
    std::unique_ptr<ComputePipeline> joint_, gradient_;
    DescriptorArena arena_;
    GpuProfiler profiler_;
    Buffer key_;
    Buffer live_;
    // The chunk kernels read the key frame, the live image and the coefficients as texel buffers.
    TexelBufferView key_texels_, live_texels_, coefficient_texels_;
    Buffer histograms_;
    Buffer chunks_, bands_, counts_, row_chunks_;
    Buffer joint_bands_, coefficients_, gradients_;
    std::vector<std::uint32_t> chunk_first_bins_;  // each chunk's first reference bin, for the host's sum
    std::size_t key_count_ = 0;
    std::uint32_t chunk_count_ = 0;
    std::uint32_t live_width_ = 0, live_height_ = 0;
};

}  // namespace a4d
