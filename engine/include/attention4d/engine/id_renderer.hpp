// The ID render pass: one dynamic-rendering pass with multiple render targets that draws every
// instance of a draw list (map, rigid objects, people) with per-instance transforms, ids and
// categories. Parts, and clusters of large parts, whose bounds are outside the view are culled on
// the CPU first: on a CPU driver the cost is per triangle submitted and per pixel filled, so
// culling (and small views, see crop()) is the lever (docs/lavapipe.md).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/core/camera.hpp"
#include "attention4d/engine/descriptors.hpp"
#include "attention4d/engine/draw_list.hpp"
#include "attention4d/engine/id_targets.hpp"

namespace a4d::gpu {
struct DrawData;  // shaders/include/id_pass.h
struct mat4;      // shaders/include/shared_types.h
}

namespace a4d {

class Context;
class GpuProfiler;
class GpuScene;

struct RenderView {
    PinholeIntrinsics intrinsics;
    Pose world_from_camera = Pose::Identity();
    double near = 0.05;  // metres; nothing closer is drawn
    // Also render the colour image (and read it back with the IDs): key frames, pictures. The one
    // way to ask for colour; ID-only passes (gaze lookups, overlays) leave it off.
    bool colour = false;
    bool cull = true;    // CPU frustum culling of parts
    // How far, in pixels of this view, a surface may be drawn from where the full mesh has it:
    // above 0, large parts are drawn from their simplified nodes (mesh_lod.hpp) wherever a
    // node's error is below this at its distance. For images (colour, depth, object, category)
    // only: where a simplified node is drawn the primitive id is kNoId (and so is the texel id of
    // parts without UVs). 0: the mesh as given, what gaze lookups need.
    double max_pixel_error = 0;
    // Leave out the back faces of single-sided materials (glTF's default), as glTF shows them
    // and a camera sees them: key frames. Off for gaze lookups and ID images, where a ray that
    // meets the back of a surface still hits it. Clusters facing away are dropped before their
    // vertices are shaded (normal_cones.hpp).
    bool cull_back_faces = false;
};

// A view rendered into a window of the targets whose top-left pixel is (x, y) (batches of small
// views, such as one window per gaze sample, share one set of targets and one submission).
struct PlacedView {
    RenderView view;
    std::uint32_t x = 0, y = 0;
    // The scene as it is at this view's time (objects move between gaze samples); null: the
    // draw list the batch is recorded with.
    const DrawList* draws = nullptr;
};

struct RenderStats {
    std::uint32_t draw_calls = 0;
    std::uint32_t parts_drawn = 0;
    std::uint32_t parts_culled = 0;     // (instance, part) pairs outside the view
    std::uint32_t clusters_culled = 0;  // clusters of drawn parts outside the view
    std::uint32_t cluster_tests = 0;    // bounding boxes tested while culling clusters
    std::uint64_t triangles_drawn = 0;
    std::uint32_t lod_nodes_drawn = 0;  // simplified nodes drawn in place of their clusters
    std::uint32_t back_facing_culled = 0;  // clusters and nodes left out as facing away
};

class IdRenderer {
public:
    IdRenderer(Context& context, GpuScene& scene);
    ~IdRenderer();
    IdRenderer(const IdRenderer&) = delete;
    IdRenderer& operator=(const IdRenderer&) = delete;

    // Starts a new frame: per-frame draw data and descriptor sets are recycled. Call only when
    // the previous frame's submission has completed.
    void begin_frame();

    // Records one pass into `cmd`. Several passes (views, targets) may be recorded per frame.
    // The targets end in VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, their writes visible to copies and
    // shader reads.
    RenderStats record(VkCommandBuffer cmd, IdTargets& targets, const RenderView& view, const DrawList& draws,
                       GpuProfiler* profiler = nullptr);
    // Records many views, each into its own window of the targets, in one rendering pass (each
    // view sets its viewport, scissor and projection; the bounding rectangle of the windows is
    // cleared). The windows must not overlap.
    RenderStats record_batch(VkCommandBuffer cmd, IdTargets& targets, std::span<const PlacedView> views, const DrawList& draws,
                             GpuProfiler* profiler = nullptr);

private:
    static std::array<Image*, 5> attachment_images(IdTargets& targets, bool colour);
    void begin_targets(VkCommandBuffer cmd, IdTargets& targets, bool colour);
    void end_targets(VkCommandBuffer cmd, IdTargets& targets, bool colour);
    RenderStats record_batch(VkCommandBuffer cmd, IdTargets& targets, std::span<const PlacedView> views, const DrawList& draws,
                             GpuProfiler* profiler, const char* stage_name);
    void check_view(const IdTargets& targets, const RenderView& view, std::uint32_t x, std::uint32_t y) const;
    // Copies this frame's draw data and joint matrices to the GPU and returns the descriptor set
    // that reads them.
    VkDescriptorSet upload_draw_data(const std::vector<gpu::DrawData>& draw_data, const std::vector<gpu::mat4>& joints);
    // The frame's upload buffer: room for `bytes` more (plus alignment), then aligned appends
    // (null data: leave the bytes as they are); append returns the offset.
    void reserve_frame_data(VkDeviceSize bytes);
    VkDeviceSize append_frame_data(const void* data, VkDeviceSize bytes);
    VkDeviceSize frame_alignment() const;
    void begin_rendering(VkCommandBuffer cmd, IdTargets& targets, bool colour, const VkRect2D& area);
    VkPipeline create_pipeline(bool skinned, bool cull_back_faces);

    Context& context_;
    GpuScene& scene_;
    VkDescriptorSetLayout draw_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
    VkPipeline one_sided_pipeline_ = VK_NULL_HANDLE;  // back faces culled
    VkPipeline skinned_pipeline_ = VK_NULL_HANDLE;
    DescriptorArena frame_sets_;  // draw-data sets of the current frame
    Buffer draw_data_;
    std::vector<Buffer> retired_draw_data_;  // outgrown this frame, still used by recorded passes
    VkDeviceSize draw_data_used_ = 0;
};

}  // namespace a4d
