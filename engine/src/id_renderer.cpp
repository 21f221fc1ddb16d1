#include "attention4d/engine/id_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include "attention4d/engine/barriers.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/error.hpp"
#include "attention4d/engine/gpu_profiler.hpp"
#include "attention4d/engine/gpu_scene.hpp"
#include "attention4d/engine/normal_cones.hpp"
#include "attention4d/engine/shader_module.hpp"
#include "attention4d/engine/skinning.hpp"
#include "id_pass.h"
#include "id_pass_frag_spv.h"
#include "id_pass_skinned_vert_spv.h"
#include "id_pass_vert_spv.h"

namespace a4d {

static_assert(sizeof(gpu::DrawData) == 144, "DrawData must match its std430 layout in id_pass.h");
static_assert(sizeof(gpu::IdPassPush) == 80);

namespace {

constexpr std::uint32_t kFrameDescriptorSets = 1024;

gpu::mat4 to_gpu(const Eigen::Matrix4d& m) {
    gpu::mat4 out{};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) out.m[c * 4 + r] = static_cast<float>(m(r, c));
    return out;
}

// The view's clip planes (left, right, top, bottom, near; the far plane is at infinity) in a
// part's own coordinates, from the rows of clip_from_part: inside means w ± x ≥ 0, w ± y ≥ 0,
// w − z ≥ 0. Plane tests on homogeneous coordinates stay right for points behind the camera.
struct PartPlanes {
    std::array<Eigen::Vector4d, 5> planes;
    std::array<Eigen::Vector3d, 5> magnitude;  // |normal|, for the box's extent along it

    explicit PartPlanes(const Eigen::Matrix4d& clip_from_part) {
        const Eigen::Vector4d x = clip_from_part.row(0), y = clip_from_part.row(1), z = clip_from_part.row(2),
                              w = clip_from_part.row(3);
        planes = {w + x, w - x, w + y, w - y, w - z};
        for (std::size_t i = 0; i < planes.size(); ++i) magnitude[i] = planes[i].head<3>().cwiseAbs();
    }
};

enum class BoxInView { outside, partly, inside };

BoxInView classify(const PartPlanes& view, const Eigen::AlignedBox3d& box) {
    const Eigen::Vector3d centre = box.center(), half = 0.5 * box.sizes();
    BoxInView result = BoxInView::inside;
    for (std::size_t i = 0; i < view.planes.size(); ++i) {
        const double distance = view.planes[i].head<3>().dot(centre) + view.planes[i].w();
        const double reach = view.magnitude[i].dot(half);
        if (distance + reach < 0) return BoxInView::outside;  // every corner beyond this plane
        if (distance - reach < 0) result = BoxInView::partly;
    }
    return result;
}

// A half-open run [first, end) of consecutive clusters of a part.
struct ClusterRun {
    std::uint32_t first, end;
};

// What one instance's view culls a part's clusters by: the view's planes in part coordinates,
// and where back faces are left out, the part's normal cones and the eye in part coordinates.
struct ClusterView {
    const PartPlanes& planes;
    const PartCones* cones = nullptr;  // null: back faces are drawn
    Eigen::Vector3d eye = Eigen::Vector3d::Zero();
};

// Appends the runs of clusters under node `index` of `level` (−1: the clusters themselves) that
// the view may see, descending only into nodes partly in view or, where back faces are left out,
// partly facing away (`toward`: everything below faces the eye). Depth first in index order, so
// runs come out sorted and touching runs are merged as they come.
void collect_visible_clusters(const Part& part, const ClusterView& view, int level, std::size_t index,
                              std::vector<ClusterRun>& runs, RenderStats& stats, bool toward = false) {
    const Eigen::AlignedBox3d& box =
        level < 0 ? part.clusters[index].bounds : part.cluster_levels[static_cast<std::size_t>(level)][index];
    ++stats.cluster_tests;
    const BoxInView in_view = classify(view.planes, box);
    if (in_view == BoxInView::outside) return;
    if (view.cones && !toward) {
        const NormalCone& cone = level < 0 ? view.cones->clusters[index] : view.cones->levels[static_cast<std::size_t>(level)][index];
        const Facing side = facing(cone, box, view.eye);
        if (side == Facing::away) {
            ++stats.back_facing_culled;
            return;
        }
        toward = side == Facing::toward;
    }
    if (level < 0 || (in_view == BoxInView::inside && (!view.cones || toward))) {
        // The clusters a node covers: a contiguous range, fanout^(level + 1) wide.
        std::size_t span = 1;
        for (int l = 0; l <= level; ++l) span *= kClusterFanout;
        const auto first = static_cast<std::uint32_t>(index * span);
        const auto end = static_cast<std::uint32_t>(std::min(part.clusters.size(), index * span + span));
        if (!runs.empty() && runs.back().end == first) {
            runs.back().end = end;
        } else {
            runs.push_back({first, end});
        }
        return;
    }
    const std::size_t below = level == 0 ? part.clusters.size() : part.cluster_levels[static_cast<std::size_t>(level - 1)].size();
    for (std::size_t child = index * kClusterFanout; child < std::min(below, (index + 1) * kClusterFanout); ++child) {
        collect_visible_clusters(part, view, level - 1, child, runs, stats, toward);
    }
}

// A run of a part's simplified triangles (PartLods::indices), drawn in place of clusters.
struct IndexRun {
    std::uint32_t first_index, index_count;
};

// What one instance of a large part draws in a view that allows `max_error` pixels: the
// simplified nodes whose error is below it at their distance, and the full clusters elsewhere.
struct LodSelector {
    const Part& part;
    const PartLod& lod;
    const PartPlanes& view;
    const PartCones* cones;  // null: back faces are drawn
    Eigen::Vector3d eye;  // the camera's centre in part coordinates
    double focal;         // pixels per unit of part coordinates at distance 1
    double max_error;
    double near;
    std::vector<ClusterRun>& full;
    std::vector<IndexRun>& simplified;
    RenderStats& stats;

    void visit(std::size_t level, std::size_t index) {
        const Eigen::AlignedBox3d& box = part.cluster_levels[level][index];
        ++stats.cluster_tests;
        if (classify(view, box) == BoxInView::outside) return;
        const LodNode& node = lod.levels[level - lod.first_level][index];
        // The node's error seen from the nearest point of its bounds, in pixels.
        const double distance = std::max(near, box.exteriorDistance(eye));
        if (double(node.error) * focal <= max_error * distance) {
            // Tested by the simplified node's own triangles, which are not the full mesh's.
            if (cones && facing(cones->lod_levels[level - lod.first_level][index], box, eye) == Facing::away) {
                ++stats.back_facing_culled;
                return;
            }
            ++stats.lod_nodes_drawn;
            stats.triangles_drawn += node.index_count / 3;
            if (!simplified.empty() && simplified.back().first_index + simplified.back().index_count == node.first_index) {
                simplified.back().index_count += node.index_count;
            } else if (node.index_count > 0) {
                simplified.push_back({node.first_index, node.index_count});
            }
            return;
        }
        const std::size_t below = level == 0 ? part.clusters.size() : part.cluster_levels[level - 1].size();
        for (std::size_t child = index * kClusterFanout; child < std::min(below, (index + 1) * kClusterFanout); ++child) {
            if (level - 1 >= lod.first_level) {
                visit(level - 1, child);
            } else {
                collect_visible_clusters(part, ClusterView{view, cones, eye}, static_cast<int>(level) - 1, child, full, stats);
            }
        }
    }
};

// Sorted, disjoint, non-touching runs covering the union of `runs`.
void merge_runs(std::vector<ClusterRun>& runs) {
    std::sort(runs.begin(), runs.end(), [](const ClusterRun& a, const ClusterRun& b) { return a.first < b.first; });
    std::size_t out = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        if (out > 0 && runs[i].first <= runs[out - 1].end) {
            runs[out - 1].end = std::max(runs[out - 1].end, runs[i].end);
        } else {
            runs[out++] = runs[i];
        }
    }
    runs.resize(out);
}

// One draw: a run of consecutive clusters of a part, instanced over its visible instances, or
// a run of its simplified nodes' triangles.
struct Batch {
    ModelHandle model;
    bool skinned;  // drawn with the skinning pipeline
    std::uint32_t part;
    std::uint32_t first_cluster;
    std::uint32_t cluster_count;
    std::uint32_t first_draw;
    std::uint32_t instance_count;
    std::uint32_t texture_index;
    bool one_sided = false;   // drawn without back faces
    bool simplified = false;  // then first_cluster/cluster_count are unused and this run is drawn
    IndexRun simplified_run{0, 0};
};

// The joint matrices of every posed instance a submission draws, each pose's skin once.
struct JointTable {
    std::map<std::pair<const SkinPose*, int>, std::uint32_t> base;
    std::vector<gpu::mat4> matrices;

    std::uint32_t base_of(const SkinPose& pose, int skin) {
        const auto key = std::make_pair(&pose, skin);
        const auto found = base.find(key);
        if (found != base.end()) return found->second;
        const auto first = static_cast<std::uint32_t>(matrices.size());
        for (const Eigen::Matrix4f& m : pose.joint_matrices[static_cast<std::size_t>(skin)]) matrices.push_back(to_gpu(m.cast<double>()));
        base.emplace(key, first);
        return first;
    }
};

struct FrameDraws {
    std::vector<gpu::DrawData> draw_data;
    std::vector<Batch> batches;
    RenderStats stats;
};

FrameDraws collect_draws(const GpuScene& scene, const RenderView& view, const Eigen::Matrix4d& clip_from_world,
                         const DrawList& draws, JointTable& joints) {
    // One draw per run of visible clusters of each part, instanced over the part's visible
    // instances: a cluster is drawn when it is in view for any of them (conservative for instancing).
    FrameDraws frame;
    std::vector<gpu::DrawData>& draw_data = frame.draw_data;
    RenderStats& stats = frame.stats;
    std::vector<PartPlanes> visible_instances;  // the view's planes in each visible instance's part frame
    std::vector<Eigen::Matrix4d> visible_world_from_part;
    std::vector<Eigen::Vector3d> visible_eyes;  // the camera's centre in each visible instance's part frame
    std::vector<ClusterRun> runs;               // visible clusters of the current part
    for (ModelHandle handle = 0; handle < scene.model_count(); ++handle) {
        const GpuModel& model = scene.model(handle);
        const SceneData& data = *model.data;
        for (std::uint32_t p = 0; p < data.parts.size(); ++p) {
            const Part& part = data.parts[p];
            const Material* material = part.material >= 0 ? &data.materials[static_cast<std::size_t>(part.material)] : nullptr;
            const std::uint32_t texture_index = material && material->base_color_texture >= 0 && part.has_uv
                                                    ? model.first_texture + static_cast<std::uint32_t>(material->base_color_texture)
                                                    : gpu::kNoTexture;
            const auto first_draw = static_cast<std::uint32_t>(draw_data.size());
            visible_instances.clear();
            visible_world_from_part.clear();
            visible_eyes.clear();
            // A skinned part is drawn with its instances' poses; its rest-pose clusters say nothing
            // about where a pose puts them, so it is culled as a whole, by its posed bounds.
            const bool skinned = part.skin >= 0 && model.vertex_skins.valid();
            // Without back faces where the view asks and the material is single-sided; not for a
            // mirrored instance, whose triangles wind the other way on screen.
            bool one_sided = view.cull_back_faces && !skinned && single_sided(data, part);
            for (const DrawInstance& instance : draws) {
                if (instance.model != handle) continue;
                const Eigen::Matrix4d world_from_part = instance.world_from_model.matrix() * part.model_from_part;
                PartPlanes planes(clip_from_world * world_from_part);
                const SkinPose* pose = instance.pose ? instance.pose.get() : model.rest_pose.get();
                const Eigen::AlignedBox3d& bounds = skinned ? pose->part_bounds[p] : part.bounds;
                if (view.cull && classify(planes, bounds) == BoxInView::outside) {
                    ++stats.parts_culled;
                    continue;
                }
                const TexelPage& page = data.texel_pages[part.texel_page];
                gpu::DrawData d{};
                d.world_from_model = to_gpu(world_from_part);
                const Eigen::Vector4f factor = material ? material->base_color_factor : Eigen::Vector4f::Ones();
                d.base_color_factor = {factor[0], factor[1], factor[2], factor[3]};
                d.object_id = instance.object_id;
                d.category = instance.category;
                d.triangle_offset = part.triangle_offset;
                d.part_index = p;
                d.texel_base = page.base;
                d.texel_width = page.width;
                d.texel_height = page.height;
                d.texel_uv_origin = {page.uv_origin.x(), page.uv_origin.y()};
                d.texel_uv_extent = {page.uv_extent.x(), page.uv_extent.y()};
                d.flags = (page.per_triangle ? gpu::kDrawPerTriangleTexels : 0u) | (part.has_uv ? gpu::kDrawHasUv : 0u);
                if (skinned) d.joint_base = joints.base_of(*pose, part.skin);
                draw_data.push_back(d);
                visible_instances.push_back(planes);
                visible_world_from_part.push_back(world_from_part);
                visible_eyes.push_back((world_from_part.inverse() * view.world_from_camera.translation().homogeneous()).head<3>());
                one_sided = one_sided && world_from_part.topLeftCorner<3, 3>().determinant() > 0;
                ++stats.parts_drawn;
            }
            if (visible_instances.empty()) continue;
            const auto instance_count = static_cast<std::uint32_t>(visible_instances.size());
            const auto clusters = static_cast<std::uint32_t>(part.clusters.size());
            const PartLod* lod = model.lods.parts.empty() ? nullptr : &model.lods.parts[p];
            const PartCones* cones = one_sided && p < model.cones.size() && !model.cones[p].empty() ? &model.cones[p] : nullptr;
            if (view.max_pixel_error > 0 && view.cull && !skinned && lod && !lod->empty()) {
                // Each instance its own selection (instances at other distances want other nodes).
                const double focal = std::max(view.intrinsics.fx, view.intrinsics.fy);
                std::uint32_t drawn = 0;
                for (std::uint32_t i = 0; i < instance_count; ++i) {
                    runs.clear();
                    std::vector<IndexRun> simplified;
                    LodSelector{part, *lod, visible_instances[i], cones, visible_eyes[i], focal, view.max_pixel_error, view.near, runs, simplified,
                                stats}
                        .visit(part.cluster_levels.size() - 1, 0);
                    for (const ClusterRun& run : runs) {
                        const Cluster& last = part.clusters[run.end - 1];
                        stats.triangles_drawn += last.first_triangle + last.triangle_count - part.clusters[run.first].first_triangle;
                        frame.batches.push_back({handle, false, p, run.first, run.end - run.first, first_draw + i, 1, texture_index, one_sided});
                        drawn += run.end - run.first;
                    }
                    for (const IndexRun& run : simplified) {
                        // With both faces: a simplified node may fold a sliver over (its cone
                        // then says so, and it is culled only where all of it faces away).
                        frame.batches.push_back({handle, false, p, 0, 0, first_draw + i, 1, texture_index, false, true, run});
                    }
                }
                stats.clusters_culled += clusters * instance_count - std::min(drawn, clusters * instance_count);
                continue;
            }
            // A part of one cluster was already tested through the part's bounds.
            runs.clear();
            if (view.cull && clusters > 1 && !skinned) {
                const int top = static_cast<int>(part.cluster_levels.size()) - 1;
                for (std::size_t i = 0; i < visible_instances.size(); ++i) {
                    collect_visible_clusters(part, ClusterView{visible_instances[i], cones, visible_eyes[i]}, top, 0, runs, stats);
                }
                if (visible_instances.size() > 1) merge_runs(runs);
            } else {
                runs.push_back({0, clusters});
            }
            std::uint32_t drawn = 0;
            for (const ClusterRun& run : runs) {
                const Cluster& last = part.clusters[run.end - 1];
                const std::uint64_t triangles = last.first_triangle + last.triangle_count - part.clusters[run.first].first_triangle;
                frame.batches.push_back({handle, skinned, p, run.first, run.end - run.first, first_draw, instance_count, texture_index, one_sided});
                stats.triangles_drawn += triangles * instance_count;
                drawn += run.end - run.first;
            }
            stats.clusters_culled += clusters - drawn;
        }
    }

    return frame;
}

// What the command buffer has bound inside the pass, so views after the first re-bind nothing
// they share: on a CPU driver each state change is work at execution time, per view.
struct BoundState {
    VkPipeline pipeline = VK_NULL_HANDLE;
    ModelHandle model = ~0u;
    std::uint32_t texture_index = gpu::kNoTexture;
    std::uint32_t first_triangle = 0;
    bool simplified_indices = false;  // the model's simplified-node index buffer is bound
};

// The pass's pipelines: rigid parts with and without their back faces, skinned parts (all three
// of one layout, so bound sets and push constants stay valid across them).
struct PassPipelines {
    VkPipeline rigid, one_sided, skinned;
    VkPipelineLayout layout;

    VkPipeline of(const Batch& batch) const { return batch.skinned ? skinned : batch.one_sided ? one_sided : rigid; }
};

constexpr VkShaderStageFlags kPushStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;

// Binds the pipeline, the draw data and the "no texture" set, and zeroes the push constants.
void begin_pass_state(const VulkanFunctions& vk, VkCommandBuffer cmd, VkPipeline pipeline, VkPipelineLayout layout,
                      const GpuScene& scene, VkDescriptorSet draw_set, BoundState& bound) {
    vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    const VkDescriptorSet sets[2] = {draw_set, scene.texture_set(gpu::kNoTexture)};
    vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 2, sets, 0, nullptr);
    const gpu::IdPassPush push{{}, gpu::kNoTexture, 0, 0, 0};
    vk.vkCmdPushConstants(cmd, layout, kPushStages, 0, sizeof(push), &push);
    bound = BoundState{};
    bound.pipeline = pipeline;
}

// One view's draws inside an open rendering pass, into its window at (x, y).
void record_view_draws(const VulkanFunctions& vk, VkCommandBuffer cmd, const PassPipelines& pipelines, const GpuScene& scene,
                       const RenderView& view, const Eigen::Matrix4d& clip_from_world, const FrameDraws& frame,
                       std::uint32_t first_draw_base, std::uint32_t x, std::uint32_t y, BoundState& bound, RenderStats& stats) {
    if (frame.batches.empty()) return;  // the window keeps its clear values
    const VkPipelineLayout layout = pipelines.layout;
    VkViewport viewport{float(x), float(y), float(view.intrinsics.width), float(view.intrinsics.height), 0.0f, 1.0f};
    const VkRect2D scissor{{std::int32_t(x), std::int32_t(y)}, {view.intrinsics.width, view.intrinsics.height}};
    vk.vkCmdSetViewport(cmd, 0, 1, &viewport);
    vk.vkCmdSetScissor(cmd, 0, 1, &scissor);
    const gpu::mat4 clip = to_gpu(clip_from_world);
    vk.vkCmdPushConstants(cmd, layout, kPushStages, offsetof(gpu::IdPassPush, clip_from_world), sizeof(clip), &clip);

    for (const Batch& batch : frame.batches) {
        const GpuModel& model = scene.model(batch.model);
        const VkPipeline pipeline = pipelines.of(batch);
        if (pipeline != bound.pipeline) {
            if (batch.skinned || bound.pipeline == pipelines.skinned) bound.model = ~0u;  // the skinned pipeline reads a second vertex buffer
            vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
            bound.pipeline = pipeline;
        }
        if (batch.model != bound.model) {
            const VkDeviceSize zero[2] = {0, 0};
            const VkBuffer buffers[2] = {model.vertices.handle(), model.vertex_skins.valid() ? model.vertex_skins.handle() : VK_NULL_HANDLE};
            vk.vkCmdBindVertexBuffers(cmd, 0, batch.skinned ? 2 : 1, buffers, zero);
            bound.model = batch.model;
            bound.simplified_indices = !batch.simplified;  // forces the index buffer's bind below
        }
        if (batch.simplified != bound.simplified_indices) {
            vk.vkCmdBindIndexBuffer(cmd, batch.simplified ? model.lod_indices.handle() : model.indices.handle(), 0, VK_INDEX_TYPE_UINT32);
            bound.simplified_indices = batch.simplified;
        }
        if (batch.texture_index != bound.texture_index) {
            bound.texture_index = batch.texture_index;
            vk.vkCmdPushConstants(cmd, layout, kPushStages, offsetof(gpu::IdPassPush, texture_index), sizeof(std::uint32_t),
                                  &bound.texture_index);
            const VkDescriptorSet texture = scene.texture_set(batch.texture_index);
            vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 1, 1, &texture, 0, nullptr);
        }
        const Part& part = model.data->parts[batch.part];
        if (batch.simplified) {
            if (bound.first_triangle != gpu::kSimplifiedTriangles) {
                bound.first_triangle = gpu::kSimplifiedTriangles;
                vk.vkCmdPushConstants(cmd, layout, kPushStages, offsetof(gpu::IdPassPush, first_triangle), sizeof(std::uint32_t),
                                      &bound.first_triangle);
            }
            vk.vkCmdDrawIndexed(cmd, batch.simplified_run.index_count, 1, batch.simplified_run.first_index, part.vertex_offset,
                                first_draw_base + batch.first_draw);
            ++stats.draw_calls;
            continue;
        }
        const Cluster& first = part.clusters[batch.first_cluster];
        const Cluster& last = part.clusters[batch.first_cluster + batch.cluster_count - 1];
        const std::uint32_t triangles = last.first_triangle + last.triangle_count - first.first_triangle;
        if (first.first_triangle != bound.first_triangle) {
            bound.first_triangle = first.first_triangle;
            vk.vkCmdPushConstants(cmd, layout, kPushStages, offsetof(gpu::IdPassPush, first_triangle), sizeof(std::uint32_t),
                                  &bound.first_triangle);
        }
        vk.vkCmdDrawIndexed(cmd, triangles * 3, batch.instance_count, part.first_index + first.first_triangle * 3,
                            part.vertex_offset, first_draw_base + batch.first_draw);
        ++stats.draw_calls;
    }
}

}  // namespace

IdRenderer::IdRenderer(Context& context, GpuScene& scene)
    : context_(context), scene_(scene), frame_sets_(context, kFrameDescriptorSets) {
    const auto& vk = context.vk();
    // Binding 0: the draws; binding 1: the joint matrices of posed skinned instances.
    const DescriptorBinding bindings[2] = {{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}, {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}};
    draw_layout_ = create_descriptor_set_layout(context, {bindings, 2}, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                                                "draws");

    const VkDescriptorSetLayout sets[2] = {draw_layout_, scene.texture_set_layout()};
    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(gpu::IdPassPush)};
    VkPipelineLayoutCreateInfo pipeline_layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pipeline_layout_info.setLayoutCount = 2;
    pipeline_layout_info.pSetLayouts = sets;
    pipeline_layout_info.pushConstantRangeCount = 1;
    pipeline_layout_info.pPushConstantRanges = &push;
    vk_check(vk.vkCreatePipelineLayout(context.device(), &pipeline_layout_info, nullptr, &pipeline_layout_),
             "vkCreatePipelineLayout (ID pass)");
    pipeline_ = create_pipeline(false, false);
    one_sided_pipeline_ = create_pipeline(false, true);
    skinned_pipeline_ = create_pipeline(true, false);
}

IdRenderer::~IdRenderer() {
    const auto& vk = context_.vk();
    vk.vkDestroyPipeline(context_.device(), pipeline_, nullptr);
    vk.vkDestroyPipeline(context_.device(), one_sided_pipeline_, nullptr);
    vk.vkDestroyPipeline(context_.device(), skinned_pipeline_, nullptr);
    vk.vkDestroyPipelineLayout(context_.device(), pipeline_layout_, nullptr);
    vk.vkDestroyDescriptorSetLayout(context_.device(), draw_layout_, nullptr);
}

VkPipeline IdRenderer::create_pipeline(bool skinned, bool cull_back_faces) {
    ShaderModule vertex(context_, skinned ? std::span<const std::uint32_t>(id_pass_skinned_vert_spv) : std::span<const std::uint32_t>(id_pass_vert_spv));
    ShaderModule fragment(context_, id_pass_frag_spv);
    VkPipelineShaderStageCreateInfo stages[2]{};
    stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vertex.handle(), "main", nullptr};
    stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fragment.handle(), "main", nullptr};

    const VkVertexInputBindingDescription bindings[2] = {{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX},
                                                         {1, sizeof(VertexSkin), VK_VERTEX_INPUT_RATE_VERTEX}};
    const VkVertexInputAttributeDescription attributes[5] = {
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
        {1, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)},
        {2, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(Vertex, color)},
        {3, 1, VK_FORMAT_R16G16B16A16_UINT, offsetof(VertexSkin, joints)},
        {4, 1, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(VertexSkin, weights)},
    };
    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertex_input.vertexBindingDescriptionCount = skinned ? 2 : 1;
    vertex_input.pVertexBindingDescriptions = bindings;
    vertex_input.vertexAttributeDescriptionCount = skinned ? 5 : 3;
    vertex_input.pVertexAttributeDescriptions = attributes;

    VkPipelineInputAssemblyStateCreateInfo input_assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    input_assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    // Culling only for views that ask for it (RenderView::cull_back_faces): a gaze ray that meets
    // the back of a single-sided surface still hits it. Counter-clockwise in framebuffer
    // coordinates (y down) is glTF's counter-clockwise seen from the front: the camera's y axis
    // points down too (camera.hpp).
    raster.cullMode = cull_back_faces ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = VK_TRUE;
    depth.depthWriteEnable = VK_TRUE;
    depth.depthCompareOp = VK_COMPARE_OP_GREATER;  // reversed depth: larger is closer

    std::array<VkPipelineColorBlendAttachmentState, 5> blend{};
    for (auto& attachment : blend) {
        attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                                    VK_COLOR_COMPONENT_A_BIT;
    }
    VkPipelineColorBlendStateCreateInfo blend_state{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend_state.attachmentCount = static_cast<std::uint32_t>(blend.size());
    blend_state.pAttachments = blend.data();

    const VkDynamicState dynamic_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;

    const VkFormat formats[5] = {IdTargets::kIdFormat, IdTargets::kIdFormat, IdTargets::kIdFormat,
                                 IdTargets::kCategoryFormat, IdTargets::kColourFormat};
    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 5;
    rendering.pColorAttachmentFormats = formats;
    rendering.depthAttachmentFormat = IdTargets::kDepthFormat;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.pNext = &rendering;
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &input_assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend_state;
    info.pDynamicState = &dynamic;
    info.layout = pipeline_layout_;
    VkPipeline pipeline = VK_NULL_HANDLE;
    vk_check(context_.vk().vkCreateGraphicsPipelines(context_.device(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
             skinned ? "vkCreateGraphicsPipelines (ID pass, skinned)" : "vkCreateGraphicsPipelines (ID pass)");
    return pipeline;
}

void IdRenderer::begin_frame() {
    frame_sets_.reset();
    retired_draw_data_.clear();
    draw_data_used_ = 0;
}

std::array<Image*, 5> IdRenderer::attachment_images(IdTargets& targets, bool colour) {
    return {&targets.texel, &targets.object, &targets.primitive, &targets.category,
            targets.has_colour() && colour ? &targets.colour : nullptr};
}

void IdRenderer::begin_targets(VkCommandBuffer cmd, IdTargets& targets, bool colour) {
    // Targets: discard old contents (UNDEFINED), wait for earlier reads of them to finish.
    const VkPipelineStageFlags2 earlier_reads = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT |
                                                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    const auto colour_targets = attachment_images(targets, colour);
    std::vector<VkImageMemoryBarrier2> to_attachment;
    for (Image* image : colour_targets) {
        if (!image) continue;
        to_attachment.push_back(image_barrier({image->handle(), VK_IMAGE_ASPECT_COLOR_BIT, earlier_reads, VK_ACCESS_2_NONE,
                                               VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                               VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL}));
    }
    to_attachment.push_back(image_barrier(
        {targets.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT, earlier_reads, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED,
         VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
         VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
         VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL}));
    pipeline_barrier(context_, cmd, to_attachment.data(), static_cast<std::uint32_t>(to_attachment.size()));

}

void IdRenderer::end_targets(VkCommandBuffer cmd, IdTargets& targets, bool colour) {
    const auto colour_targets = attachment_images(targets, colour);
    // Everything to TRANSFER_SRC_OPTIMAL, the layout readback wants; GPU stages that sample a
    // target (DepthToZ) move it to a read-only layout and back.
    const VkPipelineStageFlags2 later_reads = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT |
                                              VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    const VkAccessFlags2 later_access = VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
    std::vector<VkImageMemoryBarrier2> to_transfer_source;
    for (Image* image : colour_targets) {
        if (!image) continue;
        to_transfer_source.push_back(image_barrier({image->handle(), VK_IMAGE_ASPECT_COLOR_BIT,
                                            VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                            VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                            later_reads, later_access, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL}));
    }
    to_transfer_source.push_back(image_barrier({targets.depth.handle(), VK_IMAGE_ASPECT_DEPTH_BIT,
                                        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                                        VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                        later_reads, later_access, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL}));
    pipeline_barrier(context_, cmd, to_transfer_source.data(), static_cast<std::uint32_t>(to_transfer_source.size()));
    targets.colour_written = colour_targets[4] != nullptr;
}

void IdRenderer::check_view(const IdTargets& targets, const RenderView& view, std::uint32_t x, std::uint32_t y) const {
    if (x + view.intrinsics.width > targets.width() || y + view.intrinsics.height > targets.height()) {
        throw Error("IdRenderer: a " + std::to_string(view.intrinsics.width) + "x" + std::to_string(view.intrinsics.height) +
                    " view at (" + std::to_string(x) + ", " + std::to_string(y) + ") does not fit the " +
                    std::to_string(targets.width()) + "x" + std::to_string(targets.height()) + " targets");
    }
    if (!(view.near > 0.0) || !std::isfinite(view.near)) {
        throw Error("IdRenderer: the near plane must be a positive distance, got " + std::to_string(view.near));
    }
    if (!(view.intrinsics.fx > 0.0) || !(view.intrinsics.fy > 0.0)) {
        throw Error("IdRenderer: focal lengths must be positive");
    }
}

VkDeviceSize IdRenderer::frame_alignment() const {
    return std::max<VkDeviceSize>(16, context_.properties().limits.minStorageBufferOffsetAlignment);
}

void IdRenderer::reserve_frame_data(VkDeviceSize bytes) {
    // The frame's upload buffer grows when full; buffers it outgrows stay alive until the frame
    // ends (recorded passes still read them).
    if (draw_data_.valid() && draw_data_used_ + bytes <= draw_data_.size()) return;
    if (draw_data_.valid()) retired_draw_data_.push_back(std::move(draw_data_));
    draw_data_ = Buffer(context_, std::max<VkDeviceSize>(64 * 1024, bytes * 2), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::upload);
    draw_data_used_ = 0;
}

VkDeviceSize IdRenderer::append_frame_data(const void* data, VkDeviceSize bytes) {
    const VkDeviceSize alignment = frame_alignment();
    const VkDeviceSize offset = (draw_data_used_ + alignment - 1) / alignment * alignment;
    if (data) std::memcpy(static_cast<char*>(draw_data_.mapped()) + offset, data, bytes);
    draw_data_used_ = offset + bytes;
    return offset;
}

VkDescriptorSet IdRenderer::upload_draw_data(const std::vector<gpu::DrawData>& draw_data, const std::vector<gpu::mat4>& joints) {
    const VkDeviceSize draw_bytes = std::max<VkDeviceSize>(sizeof(gpu::DrawData), draw_data.size() * sizeof(gpu::DrawData));
    const VkDeviceSize joint_bytes = std::max<VkDeviceSize>(sizeof(gpu::mat4), joints.size() * sizeof(gpu::mat4));
    reserve_frame_data(draw_bytes + joint_bytes + 2 * frame_alignment());
    const VkDeviceSize draw_offset = append_frame_data(draw_data.empty() ? nullptr : draw_data.data(), draw_bytes);
    const VkDeviceSize joint_offset = append_frame_data(joints.empty() ? nullptr : joints.data(), joint_bytes);
    draw_data_.flush();
    const VkDescriptorSet set = frame_sets_.allocate(draw_layout_);
    DescriptorWriter(set)
        .buffer(0, draw_data_.handle(), draw_offset, draw_bytes)
        .buffer(1, draw_data_.handle(), joint_offset, joint_bytes)
        .update(context_);
    return set;
}

void IdRenderer::begin_rendering(VkCommandBuffer cmd, IdTargets& targets, bool colour, const VkRect2D& area) {
    const auto colour_targets = attachment_images(targets, colour);
    std::array<VkRenderingAttachmentInfo, 5> attachments{};
    for (std::size_t i = 0; i < attachments.size(); ++i) {
        attachments[i].sType = VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO;
        attachments[i].imageView = colour_targets[i] ? colour_targets[i]->view() : VK_NULL_HANDLE;
        attachments[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        attachments[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;  // clears only the render area
        attachments[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        if (i < 3) attachments[i].clearValue.color.uint32[0] = gpu::kNoId;
    }
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = targets.depth.view();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil.depth = 0.0f;  // reversed depth: 0 is infinitely far

    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = area;
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = static_cast<std::uint32_t>(attachments.size());
    rendering.pColorAttachments = attachments.data();
    rendering.pDepthAttachment = &depth;
    context_.vk().vkCmdBeginRendering(cmd, &rendering);
}

RenderStats IdRenderer::record(VkCommandBuffer cmd, IdTargets& targets, const RenderView& view, const DrawList& draws,
                               GpuProfiler* profiler) {
    if (view.intrinsics.width != targets.width() || view.intrinsics.height != targets.height()) {
        throw Error("IdRenderer: the view is " + std::to_string(view.intrinsics.width) + "x" +
                    std::to_string(view.intrinsics.height) + " but the targets are " + std::to_string(targets.width()) +
                    "x" + std::to_string(targets.height()));
    }
    const PlacedView placed{view, 0, 0};
    return record_batch(cmd, targets, {&placed, 1}, draws, profiler, "id_pass");
}

RenderStats IdRenderer::record_batch(VkCommandBuffer cmd, IdTargets& targets, std::span<const PlacedView> views,
                                     const DrawList& draws, GpuProfiler* profiler) {
    return record_batch(cmd, targets, views, draws, profiler, "id_pass_batch");
}

RenderStats IdRenderer::record_batch(VkCommandBuffer cmd, IdTargets& targets, std::span<const PlacedView> views,
                                     const DrawList& draws, GpuProfiler* profiler, const char* stage_name) {
    // All views in one rendering pass: on a CPU driver each pass costs a scene set-up and a
    // flush, far more than the few draws a small gaze window needs. Each view sets its own
    // viewport, scissor and projection; all share one block of draw data.
    const bool colour = !views.empty() && views.front().view.colour;
    std::vector<FrameDraws> frames;
    std::vector<Eigen::Matrix4d> clip_from_world;
    frames.reserve(views.size());
    clip_from_world.reserve(views.size());
    std::vector<gpu::DrawData> draw_data;
    std::vector<std::uint32_t> first_draw_base;
    std::uint32_t x0 = ~0u, y0 = ~0u, x1 = 0, y1 = 0;
    JointTable joints;
    for (const PlacedView& placed : views) {
        check_view(targets, placed.view, placed.x, placed.y);
        clip_from_world.push_back(clip_from_camera(placed.view.intrinsics, placed.view.near) *
                                  placed.view.world_from_camera.inverse().matrix());
        frames.push_back(collect_draws(scene_, placed.view, clip_from_world.back(), placed.draws ? *placed.draws : draws, joints));
        first_draw_base.push_back(static_cast<std::uint32_t>(draw_data.size()));
        draw_data.insert(draw_data.end(), frames.back().draw_data.begin(), frames.back().draw_data.end());
        x0 = std::min(x0, placed.x);
        y0 = std::min(y0, placed.y);
        x1 = std::max(x1, placed.x + placed.view.intrinsics.width);
        y1 = std::max(y1, placed.y + placed.view.intrinsics.height);
    }
    GpuStage stage(profiler, cmd, stage_name);
    begin_targets(cmd, targets, colour);
    RenderStats total;
    if (!views.empty()) {
        const VkDescriptorSet draw_set = upload_draw_data(draw_data, joints.matrices);
        begin_rendering(cmd, targets, colour, {{std::int32_t(x0), std::int32_t(y0)}, {x1 - x0, y1 - y0}});
        BoundState bound;
        begin_pass_state(context_.vk(), cmd, pipeline_, pipeline_layout_, scene_, draw_set, bound);
        const PassPipelines pipelines{pipeline_, one_sided_pipeline_, skinned_pipeline_, pipeline_layout_};
        for (std::size_t v = 0; v < views.size(); ++v) {
            RenderStats stats = frames[v].stats;
            record_view_draws(context_.vk(), cmd, pipelines, scene_, views[v].view,
                              clip_from_world[v], frames[v], first_draw_base[v], views[v].x, views[v].y, bound, stats);
            total.draw_calls += stats.draw_calls;
            total.parts_drawn += stats.parts_drawn;
            total.parts_culled += stats.parts_culled;
            total.clusters_culled += stats.clusters_culled;
            total.cluster_tests += stats.cluster_tests;
            total.triangles_drawn += stats.triangles_drawn;
            total.lod_nodes_drawn += stats.lod_nodes_drawn;
            total.back_facing_culled += stats.back_facing_culled;
        }
        context_.vk().vkCmdEndRendering(cmd);
    }
    end_targets(cmd, targets, colour);
    return total;
}

}  // namespace a4d
