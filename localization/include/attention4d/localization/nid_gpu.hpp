// NID histograms on the GPU (shaders/nid_histogram.comp): the key frame's points stay on the
// device; per evaluation the pose is pushed, one invocation per key-frame pixel accumulates
// into shared memory, and only the 7 small histograms (7·bins² floats) are read back.
// Needs VK_EXT_shader_atomic_float (buffer and shared float add), which lavapipe and most GPUs have.
#pragma once

#include <cstdint>
#include <memory>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/engine/command_runner.hpp"
#include "attention4d/engine/compute_pipeline.hpp"
#include "attention4d/engine/gpu_profiler.hpp"
#include "attention4d/localization/nid.hpp"

namespace a4d {

class Context;

struct NidGpuTiming {
    double gpu_ms = -1;  // between timestamps around the dispatch (-1: no timestamps)
    double wall_ms = 0;  // record, submit, wait, read back and convert
};

class NidGpu {
public:
    // Throws a4d::Error when the device lacks float atomics or the bin count does not fit shared memory.
    NidGpu(Context& context, int bins = 16, std::uint32_t workgroup_size = 64);

    void set_key_frame(const KeyFramePoints& key);
    // The live image stays in host-visible memory; call again for every new frame.
    void set_live_image(const GreyImage& image);
    NidHistograms evaluate(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& live_from_key,
                           NidGpuTiming* timing = nullptr);

    int bins() const { return bins_; }
    std::size_t key_points() const { return key_count_; }

private:
    Context& context_;
    int bins_;
    std::uint32_t workgroup_size_;
    CommandRunner runner_;
    ComputePipeline pipeline_;
    DescriptorArena arena_;
    GpuProfiler profiler_;
    Buffer key_;
    Buffer live_;
    Buffer histograms_;
    std::size_t key_count_ = 0;
    std::uint32_t live_width_ = 0, live_height_ = 0;
};

}  // namespace a4d
