#include "attention4d/localization/nid_gpu.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "attention4d/engine/barriers.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/engine/upload.hpp"
#include "nid.h"
#include "nid_chunks.h"
#include "nid_chunks_comp_spv.h"
#include "nid_gradient_chunks_comp_spv.h"
#include "nid_histogram_comp_spv.h"
#include "nid_reduce_comp_spv.h"

namespace a4d {

namespace {

// What the shared-atomics kernel needs of the device.
void check_atomic_kernel(const Context& context, int bins) {
    if (!context.features().shader_buffer_float32_atomic_add || !context.features().shader_shared_float32_atomic_add) {
        throw Error("the NID kernel needs float atomic add on buffers and shared memory (VK_EXT_shader_atomic_float); " +
                    std::string(context.properties().deviceName) + " does not offer it");
    }
    const std::size_t shared_bytes = (7 * std::size_t(bins) * bins + 1) * sizeof(float);
    if (shared_bytes > context.properties().limits.maxComputeSharedMemorySize) {
        throw Error("NID with " + std::to_string(bins) + " bins needs " + std::to_string(shared_bytes) +
                    " bytes of shared memory; the device has " + std::to_string(context.properties().limits.maxComputeSharedMemorySize));
    }
}

void check_bins(int bins) {
    if (bins < 8 || bins > 32) throw Error("NID bins must be in 8..32, got " + std::to_string(bins));
}

// The pose and camera of one evaluation, as the kernels take them.
gpu::NidPush push_of(const PinholeIntrinsics& k, const Eigen::Isometry3d& t, std::uint32_t width, std::uint32_t height, std::uint32_t count) {
    const Eigen::Matrix3d r = t.linear();
    const Eigen::Vector3d p = t.translation();
    gpu::NidPush push{};
    push.rotation_row0 = {float(r(0, 0)), float(r(0, 1)), float(r(0, 2)), float(p.x())};
    push.rotation_row1 = {float(r(1, 0)), float(r(1, 1)), float(r(1, 2)), float(p.y())};
    push.rotation_row2 = {float(r(2, 0)), float(r(2, 1)), float(r(2, 2)), float(p.z())};
    push.intrinsics = {float(k.fx), float(k.fy), float(k.cx), float(k.cy)};
    push.skew = float(k.skew);
    push.width = width;
    push.height = height;
    push.point_count = count;
    return push;
}

}  // namespace

static_assert(sizeof(gpu::NidPush) == 80);
static_assert(sizeof(gpu::NidChunk) == 16);

NidGpu::NidGpu(Context& context, int bins, NidKernel kernel, std::uint32_t workgroup_size, std::uint32_t chunk_points)
    : context_(context),
      bins_(bins),
      kernel_(kernel),
      workgroup_size_(workgroup_size ? workgroup_size : kernel == NidKernel::shared_atomics ? 64u : 8u),
      chunk_points_(std::max<std::uint32_t>(1, chunk_points)),
      runner_(context),
      arena_(context, 4),
      profiler_(context, 2),
      histograms_(context, (7 * std::size_t(bins) * bins + 1) * sizeof(float),
                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::readback) {
    check_bins(bins);
    if (kernel != NidKernel::shared_atomics && kernel != NidKernel::private_chunks)
        throw Error("NidGpu runs the Vulkan kernels only; " + nid_kernel_name(kernel) + " is not one of them");
    const std::vector<SpecializationConstant> constants = {{0, workgroup_size_}, {1, static_cast<std::uint32_t>(bins)}};
    // A kernel whose set 0 holds `types`, bound in order.
    const auto kernel_of = [&](std::span<const std::uint32_t> spirv, std::initializer_list<VkDescriptorType> types, std::uint32_t push_bytes,
                               const std::vector<SpecializationConstant>& specialization) {
        std::vector<DescriptorBinding> bindings;
        for (const VkDescriptorType type : types) bindings.push_back({static_cast<std::uint32_t>(bindings.size()), type});
        return std::make_unique<ComputePipeline>(context, ComputePipelineDesc{spirv, bindings, push_bytes, specialization});
    };
    constexpr VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    constexpr VkDescriptorType texels = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
    if (kernel == NidKernel::shared_atomics) {
        check_atomic_kernel(context, bins);
        pipeline_ = kernel_of(nid_histogram_comp_spv, {storage, storage, storage}, sizeof(gpu::NidPush), constants);
    } else {
        const auto chunk_bindings = {texels, texels, storage, storage, storage};
        const auto reduce_bindings = {storage, storage, storage, storage};
        pipeline_ = kernel_of(nid_chunks_comp_spv, chunk_bindings, sizeof(gpu::NidPush), constants);
        reduce_ = kernel_of(nid_reduce_comp_spv, reduce_bindings, sizeof(gpu::NidReducePush), constants);
        std::vector<SpecializationConstant> joint_only = constants;
        joint_only.push_back({2, 1u});
        joint_ = kernel_of(nid_chunks_comp_spv, chunk_bindings, sizeof(gpu::NidPush), joint_only);
        gradient_ = kernel_of(nid_gradient_chunks_comp_spv, {texels, texels, storage, texels, storage}, sizeof(gpu::NidPush), constants);
        const std::size_t blocks = std::size_t(bins - 3) * (bins - 3);
        coefficients_ = Buffer(context, blocks * 16 * sizeof(float), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, MemoryUsage::upload);
        coefficient_texels_ = TexelBufferView(context, coefficients_, VK_FORMAT_R32G32B32A32_SFLOAT, 4 * sizeof(float));
    }
}

void NidGpu::set_key_frame(const KeyFramePoints& key) {
    if (key.points.size() != key.intensities.size()) throw Error("NidGpu: key frame points and intensities differ in count");
    // Sorted by the first reference bin (stable: the order within a bin stays the key frame's),
    // which the chunk kernel needs and the atomic kernel does not mind.
    std::vector<std::uint32_t> order(key.points.size());
    std::vector<int> first_bin(key.points.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        order[i] = static_cast<std::uint32_t>(i);
        first_bin[i] = spline_weights(key.intensities[i], bins_).first_bin;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return first_bin[a] < first_bin[b]; });
    std::vector<gpu::NidKeyPoint> packed(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        const std::uint32_t j = order[i];
        packed[i].point_and_intensity = {key.points[j].x(), key.points[j].y(), key.points[j].z(), key.intensities[j]};
    }
    key_count_ = packed.size();
    const bool texels = kernel_ == NidKernel::private_chunks;  // the chunk kernels read texels
    key_ = create_device_buffer(runner_, packed.data(), packed.size() * sizeof(gpu::NidKeyPoint),
                                texels ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    if (!texels) return;
    key_texels_ = TexelBufferView(context_, key_, VK_FORMAT_R32G32B32A32_SFLOAT, sizeof(gpu::NidKeyPoint));

    std::vector<gpu::NidChunk> chunks;
    std::vector<std::uint32_t> row_chunks(static_cast<std::size_t>(bins_) + 1, 0);
    std::size_t i = 0;
    for (int bin = 0; bin < bins_; ++bin) {
        row_chunks[static_cast<std::size_t>(bin)] = static_cast<std::uint32_t>(chunks.size());
        while (i < order.size() && first_bin[order[i]] == bin) {
            std::size_t end = i;
            while (end < order.size() && first_bin[order[end]] == bin && end - i < chunk_points_) ++end;
            chunks.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(end - i), static_cast<std::uint32_t>(bin), 0});
            i = end;
        }
    }
    row_chunks[static_cast<std::size_t>(bins_)] = static_cast<std::uint32_t>(chunks.size());
    chunk_count_ = static_cast<std::uint32_t>(chunks.size());
    chunks_ = create_device_buffer(runner_, chunks.data(), chunks.size() * sizeof(gpu::NidChunk), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    row_chunks_ = create_device_buffer(runner_, row_chunks.data(), row_chunks.size() * sizeof(std::uint32_t),
                                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    const std::size_t band = 7 * 4 * std::size_t(bins_);
    bands_ = Buffer(context_, std::max<std::size_t>(1, chunks.size()) * band * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                    MemoryUsage::device_local);
    // evaluate() sums the joint histogram's bands and the chunks' counts on the host: 4 × bins
    // floats and one count a chunk, less than a dispatch costs on lavapipe.
    counts_ = Buffer(context_, std::max<std::size_t>(1, chunks.size()) * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                     MemoryUsage::readback);
    joint_bands_ = Buffer(context_, std::max<std::size_t>(1, chunks.size()) * 4 * std::size_t(bins_) * sizeof(float),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::readback);
    chunk_first_bins_.clear();
    for (const gpu::NidChunk& chunk : chunks) chunk_first_bins_.push_back(chunk.first_reference_bin);
    gradients_ = Buffer(context_, std::max<std::size_t>(1, chunks.size()) * 6 * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        MemoryUsage::readback);
}

void NidGpu::set_live_image(const GreyImage& image) {
    if (image.pixels.size() != std::size_t(image.width) * image.height || image.pixels.empty()) throw Error("NidGpu: the live image is empty or malformed");
    live_width_ = image.width;
    live_height_ = image.height;
    if (kernel_ != NidKernel::private_chunks) {
        const std::size_t bytes = image.pixels.size() * sizeof(float);
        if (!live_.valid() || live_.size() < bytes) live_ = Buffer(context_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::upload);
        std::memcpy(live_.mapped(), image.pixels.data(), bytes);
        live_.flush();
        return;
    }
    // Each pixel's 2 × 2 neighbourhood as one texel (the last row and column repeat their
    // neighbours; the kernels sample only where all four pixels exist).
    const std::size_t bytes = image.pixels.size() * 4 * sizeof(float);
    if (!live_.valid() || live_.size() < bytes) {
        live_ = Buffer(context_, bytes, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, MemoryUsage::upload);
        live_texels_ = TexelBufferView(context_, live_, VK_FORMAT_R32G32B32A32_SFLOAT, 4 * sizeof(float));
    }
    auto* quads = static_cast<float*>(live_.mapped());
    const std::uint32_t w = image.width, h = image.height;
    for (std::uint32_t y = 0; y < h; ++y) {
        const float* row = image.pixels.data() + std::size_t(y) * w;
        const float* below = image.pixels.data() + std::size_t(std::min(y + 1, h - 1)) * w;
        float* out = quads + std::size_t(y) * w * 4;
        for (std::uint32_t x = 0; x < w; ++x) {
            const std::uint32_t right = std::min(x + 1, w - 1);
            out[4 * x + 0] = row[x];
            out[4 * x + 1] = row[right];
            out[4 * x + 2] = below[x];
            out[4 * x + 3] = below[right];
        }
    }
    live_.flush();
}

NidHistograms NidGpu::histograms(const PinholeIntrinsics& k, const Eigen::Isometry3d& t, NidGpuTiming* timing) {
    if (!key_.valid() || !live_.valid()) throw Error("NidGpu::histograms needs a key frame and a live image first");
    const auto start = std::chrono::steady_clock::now();
    const gpu::NidPush push = push_of(k, t, live_width_, live_height_, static_cast<std::uint32_t>(key_count_));

    arena_.reset();
    VkCommandBuffer cmd = runner_.begin();
    profiler_.reset(cmd);
    if (kernel_ == NidKernel::private_chunks) {
        GpuStage stage(&profiler_, cmd, "nid_histograms");
        record_chunk_pass(cmd, &push, *pipeline_, bands_);
        const VkDescriptorSet reduce_set = descriptor_set(*reduce_, {bands_, counts_, row_chunks_, histograms_});
        memory_barrier(context_, cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        const gpu::NidReducePush reduce_push{chunk_count_, 0, 0, 0};
        reduce_->dispatch(cmd, reduce_set, &reduce_push, group_count(7 * std::uint32_t(bins_) * bins_ + 1, workgroup_size_));
    } else {
        const VkDescriptorSet set = descriptor_set(*pipeline_, {key_, live_, histograms_});
        context_.vk().vkCmdFillBuffer(cmd, histograms_.handle(), 0, VK_WHOLE_SIZE, 0);
        memory_barrier(context_, cmd, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        GpuStage stage(&profiler_, cmd, "nid_histograms");
        pipeline_->dispatch(cmd, set, &push, group_count(static_cast<std::uint32_t>(key_count_), workgroup_size_));
    }
    const float* values = submit_and_read(cmd, histograms_);
    NidHistograms h(bins_);
    const std::size_t b2 = std::size_t(bins_) * bins_;
    for (std::size_t i = 0; i < b2; ++i) h.joint[i] = values[i];
    for (std::size_t i = 0; i < 6 * b2; ++i) h.derivative[i] = values[b2 + i];
    h.count = values[7 * b2];
    if (timing) {
        const auto stages = profiler_.resolve();
        timing->gpu_ms = stages.empty() ? -1 : stages.front().duration_ms;
        timing->wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    return h;
}

const float* NidGpu::submit_and_read(VkCommandBuffer cmd, Buffer& buffer) {
    memory_barrier(context_, cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    runner_.submit_and_wait();
    buffer.invalidate();
    return static_cast<const float*>(buffer.mapped());
}

VkDescriptorSet NidGpu::descriptor_set(const ComputePipeline& pipeline, std::initializer_list<Binding> bindings) {
    const VkDescriptorSet set = arena_.allocate(pipeline.set_layout());
    DescriptorWriter writer(set);
    std::uint32_t index = 0;
    for (const Binding& b : bindings) {
        if (b.view != VK_NULL_HANDLE) writer.texel_buffer(index++, b.view);
        else writer.buffer(index++, b.buffer);
    }
    writer.update(context_);
    return set;
}

void NidGpu::record_chunk_pass(VkCommandBuffer cmd, const void* push_data, const ComputePipeline& chunks, const Buffer& bands) {
    gpu::NidPush push = *static_cast<const gpu::NidPush*>(push_data);
    push.point_count = chunk_count_;  // the chunk pass runs one invocation per chunk
    const VkDescriptorSet chunk_set = descriptor_set(chunks, {key_texels_, live_texels_, chunks_, bands, counts_});
    chunks.dispatch(cmd, chunk_set, &push, group_count(chunk_count_, workgroup_size_));
}

NidValue NidGpu::evaluate(const PinholeIntrinsics& k, const Eigen::Isometry3d& t, bool with_gradient) {
    if (kernel_ != NidKernel::private_chunks) return NidEvaluator::evaluate(k, t, with_gradient);
    if (!key_.valid() || !live_.valid()) throw Error("NidGpu::evaluate needs a key frame and a live image first");
    const gpu::NidPush push = push_of(k, t, live_width_, live_height_, chunk_count_);  // an invocation a chunk
    arena_.reset();
    VkCommandBuffer cmd = runner_.begin();
    record_chunk_pass(cmd, &push, *joint_, joint_bands_);
    const float* bands = submit_and_read(cmd, joint_bands_);
    counts_.invalidate();
    const auto* counts = static_cast<const float*>(counts_.mapped());
    NidHistograms joint(bins_);
    const std::size_t band = 4 * std::size_t(bins_);
    for (std::uint32_t c = 0; c < chunk_count_; ++c) {
        // Band row a of a chunk whose points start at reference bin f is joint row f + a.
        double* rows = joint.joint.data() + std::size_t(chunk_first_bins_[c]) * bins_;
        const float* chunk_band = bands + std::size_t(c) * band;
        for (std::size_t i = 0; i < band; ++i) rows[i] += chunk_band[i];
        joint.count += counts[c];
    }
    NidValue value = nid_from_histograms(joint);  // its derivative histograms are zero: so is its gradient
    if (!with_gradient || value.joint_entropy <= 0) return value;

    const std::vector<double> coefficients = nid_gradient_coefficients(joint, value);
    // The table nid_gradient_chunks.comp reads: a point whose supports start at (r, l) needs
    // C[r + a][l + c] for a, c in 0..3, four texels of four.
    auto* table = static_cast<float*>(coefficients_.mapped());
    const std::size_t firsts = std::size_t(bins_) - 3;
    for (std::size_t r = 0; r < firsts; ++r)
        for (std::size_t l = 0; l < firsts; ++l)
            for (std::size_t c = 0; c < 4; ++c)
                for (std::size_t a = 0; a < 4; ++a)
                    *table++ = static_cast<float>(coefficients[(r + a) * std::size_t(bins_) + l + c]);
    coefficients_.flush();  // a submission makes host writes before it visible to the device
    const VkDescriptorSet gradient_set =
        descriptor_set(*gradient_, {key_texels_, live_texels_, chunks_, coefficient_texels_, gradients_});
    cmd = runner_.begin();
    gradient_->dispatch(cmd, gradient_set, &push, group_count(chunk_count_, workgroup_size_));
    const float* parts = submit_and_read(cmd, gradients_);
    for (std::uint32_t c = 0; c < chunk_count_; ++c)
        for (int i = 0; i < 6; ++i) value.gradient[i] += parts[std::size_t(c) * 6 + std::size_t(i)];
    return value;
}

}  // namespace a4d
