// The engine's smaller pieces: camera conventions, parsing, the allocator, sub-rectangle
// readback, the depth-to-z compute kernel, GPU timestamps with the Chrome trace, device report.
#include <cmath>
#include <fstream>
#include <memory>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "attention4d/engine/buffer.hpp"
#include "attention4d/core/camera.hpp"
#include "attention4d/core/chrome_trace.hpp"
#include "attention4d/engine/compute_pipeline.hpp"
#include "attention4d/engine/depth_to_z.hpp"
#include "attention4d/engine/device_report.hpp"
#include "attention4d/core/error.hpp"
#include "attention4d/core/lens_distortion.hpp"
#include "attention4d/engine/memory_allocator.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "id_pass.h"
#include "test_support.hpp"

namespace a4d {
namespace {

TEST(Camera, ProjectionMatchesPixelConvention) {
    const PinholeIntrinsics k{520.5, 515.25, 318.7, 242.1, 0.8, 640, 480};
    const Eigen::Matrix4d clip = clip_from_camera(k, 0.1);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-1.0, 0.7, 5.5), Eigen::Vector3d(0, 0, 0.1)}) {
        const Eigen::Vector4d c = clip * p.homogeneous();
        // Vulkan framebuffer coordinate of the point; OpenCV pixel = framebuffer - 0.5.
        const double fx = (c.x() / c.w() + 1) * 0.5 * k.width - 0.5;
        const double fy = (c.y() / c.w() + 1) * 0.5 * k.height - 0.5;
        const Eigen::Vector2d pixel = project(k, p);
        EXPECT_NEAR(fx, pixel.x(), 1e-9);
        EXPECT_NEAR(fy, pixel.y(), 1e-9);
        EXPECT_NEAR(depth_to_z(static_cast<float>(c.z() / c.w()), 0.1), p.z(), 1e-6 * p.z());
        const Eigen::Vector3d back = pixel_direction(k, pixel.x(), pixel.y()) * p.z();
        EXPECT_NEAR((back - p).norm(), 0.0, 1e-9);
    }
    EXPECT_FALSE(std::isfinite(depth_to_z(0.0f, 0.1)));
}

TEST(Camera, LookAtPointsTheOpticalAxisAtTheTarget) {
    const Pose pose = look_at({1, 2, 3}, {4, 2, 7}, {0, -1, 0});
    EXPECT_NEAR((pose.linear().col(2) - Eigen::Vector3d(3, 0, 4) / 5).norm(), 0, 1e-12);
    EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
    EXPECT_GT(pose.linear().col(1).dot(Eigen::Vector3d(0, -1, 0)), 0.99);  // image down is world down
}

TEST(Camera, OrthonormalizedUndoesCompoundedRounding) {
    Pose p = look_at({1, 2, 3}, {4, 2, 7}, {0, -1, 0});
    p.linear() *= 1.01;  // what many products of poses drift towards
    p.linear()(0, 1) += 0.02;
    const Pose q = orthonormalized(p);
    EXPECT_LT((q.linear().transpose() * q.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(q.linear().determinant(), 1.0, 1e-12);
    EXPECT_TRUE(q.translation().isApprox(p.translation()));
    EXPECT_LT((q.linear() - look_at({1, 2, 3}, {4, 2, 7}, {0, -1, 0}).linear()).norm(), 0.05);
}

// distort(undistort(p)) = p over the whole image, for a Tobii G3-like Brown model and a Pupil
// Neon-like rational one (coefficients of the kind their calibrations carry).
TEST(LensDistortion, RoundTripOverTheWholeImage) {
    const CalibratedCamera tobii{{911.3, 910.8, 961.2, 541.7, 0.4, 1920, 1080}, {-0.052, 0.083, 0.0006, -0.0003, -0.041}};
    const CalibratedCamera neon{{891.6, 891.2, 815.4, 598.9, 0, 1600, 1200},
                                {-0.129, 0.107, 0.0002, -0.0004, 0.0004, 0.170, 0.0437, 0.0019}};
    for (const CalibratedCamera& camera : {tobii, neon}) {
        double worst = 0;
        for (std::uint32_t y = 0; y < camera.intrinsics.height; y += 7) {
            for (std::uint32_t x = 0; x < camera.intrinsics.width; x += 7) {
                const Eigen::Vector2d pixel(x, y);
                const Eigen::Vector3d ray = pixel_to_ray(camera, pixel);
                worst = std::max(worst, (point_to_pixel(camera, ray * 2.5) - pixel).norm());
            }
        }
        std::printf("%ux%u: worst round-trip error %.2e px\n", camera.intrinsics.width, camera.intrinsics.height, worst);
        EXPECT_LT(worst, 0.01);
    }
    const CalibratedCamera pinhole{{500, 500, 320, 240, 0, 640, 480}, {}};
    EXPECT_TRUE(pixel_to_ray(pinhole, {100, 50}).isApprox(pixel_direction(pinhole.intrinsics, 100, 50)));
    EXPECT_THROW(distort_normalized({0.1, 0.2}, {0, 0}), Error);
}

// Large parts are re-ordered spatially for culling; source_triangle() still names each triangle
// by its position in the source order, and the clusters are compact.
TEST(SceneData, SpatialOrderKeepsTheSourceOrderFindable) {
    const SceneData sorted = make_sphere_mesh(20000);
    SceneData source = sorted;  // rebuild the original order: undo through source_triangle_of_slot
    const Part& part = sorted.parts[0];
    for (std::uint32_t p = 0; p < sorted.triangle_count; ++p) {
        const std::uint32_t original = sorted.source_triangle(p);
        for (int k = 0; k < 3; ++k) source.indices[part.first_index + original * 3 + k] = sorted.indices[part.first_index + p * 3 + k];
    }
    // The source order of a latitude/longitude sphere: quads row by row, two triangles each.
    std::set<std::uint32_t> seen;
    for (std::uint32_t p = 0; p < sorted.triangle_count; ++p) seen.insert(sorted.source_triangle(p));
    EXPECT_EQ(seen.size(), sorted.triangle_count) << "a permutation";
    EXPECT_EQ(source.indices[0], 0u);
    EXPECT_EQ(source.indices[1], 1u);
}

TEST(Camera, ParsingRejectsBadInputWithTheText) {
    const Pose pose = parse_pose("1 2 3 0 0 0 2");
    EXPECT_NEAR((pose.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-12);
    EXPECT_TRUE(pose.linear().isIdentity(1e-12));
    EXPECT_THROW(parse_pose("1 2 3"), Error);
    EXPECT_THROW(parse_pose("1 2 3 0 0 0 0"), Error);
    EXPECT_THROW(parse_pose("1 2 3 0 0 x 1"), Error);
    EXPECT_THROW(parse_intrinsics("500 500 320", 640, 480), Error);
    EXPECT_THROW(parse_intrinsics("-5 500 320 240", 640, 480), Error);
    std::uint32_t w = 0, h = 0;
    parse_size("640x480", w, h);
    EXPECT_EQ(w, 640u);
    EXPECT_EQ(h, 480u);
    EXPECT_THROW(parse_size("640*480", w, h), Error);
    EXPECT_THROW(parse_size("0x480", w, h), Error);
    try {
        parse_pose("nonsense");
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nonsense"), std::string::npos);
    }
}

class EngineUnits : public test::ValidatedTest {};

TEST_F(EngineUnits, AllocatorSubAllocatesAndCoalesces) {
    MemoryAllocator& allocator = context().allocator();
    const MemoryStatistics before = allocator.statistics();
    {
        std::vector<Buffer> buffers;
        for (int i = 0; i < 64; ++i) {
            buffers.emplace_back(context(), 4096 + 256 * i, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::upload);
            ASSERT_NE(buffers.back().mapped(), nullptr);
            std::memset(buffers.back().mapped(), i, buffers.back().size());
        }
        // Every buffer kept its own bytes: no two sub-allocations overlap.
        for (int i = 0; i < 64; ++i) {
            const auto* bytes = static_cast<const std::uint8_t*>(buffers[static_cast<std::size_t>(i)].mapped());
            for (VkDeviceSize b = 0; b < buffers[static_cast<std::size_t>(i)].size(); b += 97) ASSERT_EQ(bytes[b], i);
        }
        const MemoryStatistics during = allocator.statistics();
        EXPECT_EQ(during.live_allocations - before.live_allocations, 64u);
        EXPECT_LE(during.block_count - before.block_count, 2u) << "small buffers should share blocks";
        // Free every other one, then allocate bigger ones that need the merged holes.
        for (std::size_t i = 0; i < buffers.size(); i += 2) buffers[i] = Buffer();
        for (int i = 0; i < 16; ++i) buffers.emplace_back(context(), 8192, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::upload);
    }
    const MemoryStatistics after = allocator.statistics();
    EXPECT_EQ(after.live_allocations, before.live_allocations);
    // A large buffer gets a dedicated allocation.
    Buffer large(context(), 64ull << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::device_local);
    EXPECT_EQ(allocator.statistics().dedicated_count, after.dedicated_count + 1);
}

// Renders a quad that covers only part of the image and reads rectangles inside, across the
// border, and entirely outside it.
TEST_F(EngineUnits, ReadbackOfSubRectanglesClipsToTheImage) {
    OffscreenRenderer renderer(context());
    DrawInstance quad;
    quad.model = renderer.add_model(std::make_shared<SceneData>(make_textured_quad(10.0, 8)));  // fills the view
    quad.object_id = 11;
    quad.world_from_model.translation() = Eigen::Vector3d(0, 0, 2);
    RenderView view;
    view.intrinsics = {100, 100, 49.5, 39.5, 0, 100, 80};
    const PixelRect rects[3] = {{10, 20, 5, 4}, {95, 75, 10, 10}, {200, 200, 3, 3}};
    const RenderResult result = renderer.render(view, {quad}, rects);
    ASSERT_EQ(result.patches.size(), 3u);
    const IdPatch& inside = result.patches[0];
    ASSERT_EQ(inside.object.size(), 20u);
    for (std::size_t i = 0; i < 20; ++i) {
        EXPECT_EQ(inside.object[i], 11u);
        EXPECT_NEAR(inside.depth_z[i], 2.0, 2e-5);
    }
    const IdPatch& border = result.patches[1];
    ASSERT_EQ(border.object.size(), 100u);
    for (std::uint32_t row = 0; row < 10; ++row) {
        for (std::uint32_t column = 0; column < 10; ++column) {
            const bool in_image = 95 + column < 100 && 75 + row < 80;
            EXPECT_EQ(border.object[border.index(column, row)], in_image ? 11u : gpu::kNoId) << column << "," << row;
        }
    }
    for (auto id : result.patches[2].object) EXPECT_EQ(id, gpu::kNoId);
    EXPECT_GE(result.wall_ms, 0.0);
}

// A window rendered with cropped intrinsics is the same pixels as that window of the full frame.
TEST_F(EngineUnits, CroppedViewMatchesTheFullFrame) {
    OffscreenRenderer renderer(context());
    DrawInstance room;
    room.model = renderer.add_model(std::make_shared<SceneData>(make_demo_room()));
    RenderView full;
    full.intrinsics = {200, 200, 159.5, 119.5, 0, 320, 240};
    full.world_from_camera = look_at({0.6, 1.6, 0.6}, {2.0, 0.8, 3.0}, {0, -1, 0});
    const IdPatch frame = renderer.render_full(full, {room});
    const PixelRect window{141, 97, 33, 21};
    RenderView cropped = full;
    cropped.intrinsics = crop(full.intrinsics, window.x, window.y, window.width, window.height);
    const IdPatch tile = renderer.render_full(cropped, {room});
    std::size_t same = 0;
    for (std::uint32_t row = 0; row < window.height; ++row) {
        for (std::uint32_t column = 0; column < window.width; ++column) {
            const std::size_t a = tile.index(column, row);
            const std::size_t b = frame.index(window.x + column, window.y + row);
            if (tile.primitive[a] != frame.primitive[b] || tile.texel[a] != frame.texel[b]) continue;
            ++same;
            EXPECT_NEAR(tile.depth_z[a], frame.depth_z[b], 1e-5 * frame.depth_z[b]);
        }
    }
    // Rasterization is exact up to how the two viewports round at triangle edges.
    EXPECT_GE(same, tile.primitive.size() * 995 / 1000) << same << " of " << tile.primitive.size();
}

// With spatially sorted clusters a one-pixel window through a big mesh draws a sliver of it
// (in source order each cluster is a latitude band that a ray's thin frustum crosses many of).
TEST_F(EngineUnits, OnePixelWindowsDrawFewClusters) {
    OffscreenRenderer renderer(context());
    auto sphere = std::make_shared<SceneData>(make_sphere_mesh(200000));
    DrawInstance instance;
    instance.model = renderer.add_model(sphere);
    RenderView view;
    view.intrinsics = crop(PinholeIntrinsics{500, 500, 319.5, 239.5, 0, 640, 480}, 300, 200, 1, 1);
    view.world_from_camera = look_at({0, 0.3, -2.6}, {0, 0, 0}, {0, -1, 0});
    view.colour = false;
    const RenderResult r = renderer.render(view, {instance});
    std::printf("1x1 window: %llu of %u triangles drawn\n", static_cast<unsigned long long>(r.stats.triangles_drawn),
                sphere->triangle_count);
    EXPECT_LT(r.stats.triangles_drawn, sphere->triangle_count / 200);  // measured: 176 of 200,704
    EXPECT_LT(r.stats.cluster_tests, 500u);  // the tree, not every one of the 12,544 clusters

    // The whole mesh in view: every cluster is drawn, the runs merged into one draw call.
    view.intrinsics = PinholeIntrinsics{500, 500, 319.5, 239.5, 0, 640, 480};
    const RenderResult whole = renderer.render(view, {instance});
    EXPECT_EQ(whole.stats.triangles_drawn, sphere->triangle_count);
    EXPECT_EQ(whole.stats.draw_calls, 1u);
    EXPECT_EQ(whole.stats.clusters_culled, 0u);
}

// A texture repeated 3 × 3 times across a quad: the ID page spans all nine repeats, so the
// same spot of the texture on different tiles has different texel ids, each the one
// TexelPage::texel_at names.
TEST_F(EngineUnits, RepeatedTexturesGetDistinctTexelsOnEveryRepeat) {
    auto quad = std::make_shared<SceneData>(make_textured_quad(0.5, 16));
    for (Vertex& v : quad->vertices) v.uv[0] *= 3, v.uv[1] *= 3;
    assign_texel_pages(*quad);
    const TexelPage& page = quad->texel_pages.at(0);
    EXPECT_EQ(page.uv_extent, Eigen::Vector2f(3, 3));
    EXPECT_EQ(page.width, 48u);
    EXPECT_EQ(page.height, 48u);
    OffscreenRenderer renderer(context());
    DrawInstance instance;
    instance.model = renderer.add_model(quad);
    instance.world_from_model.translation() = Eigen::Vector3d(0, 0, 1.5);
    RenderView view;
    view.intrinsics = {500, 500, 319.5, 239.5, 0, 640, 480};
    const IdPatch image = renderer.render_full(view, {instance});
    std::set<std::uint32_t> seen;
    int checked = 0;
    for (double x = -0.47; x < 0.47; x += 0.0313) {
        for (double y = -0.47; y < 0.47; y += 0.0313) {
            const Eigen::Vector2d uv((x + 0.5) * 3, (y + 0.5) * 3);
            const Eigen::Vector2d texel = uv * 16;  // texel coordinates across the page
            if (std::abs(texel.x() - std::round(texel.x())) < 0.15 || std::abs(texel.y() - std::round(texel.y())) < 0.15) continue;
            const auto column = static_cast<std::uint32_t>(std::lround(500 * x / 1.5 + 319.5));
            const auto row = static_cast<std::uint32_t>(std::lround(500 * y / 1.5 + 239.5));
            // The pixel centre's own point, not (x, y): UV from where its ray meets the quad.
            const Eigen::Vector2d at((column - 319.5) * 1.5 / 500, (row - 239.5) * 1.5 / 500);
            const Eigen::Vector2d pixel_uv((at.x() + 0.5) * 3, (at.y() + 0.5) * 3);
            const Eigen::Vector2d pixel_texel = pixel_uv * 16;
            if (std::abs(pixel_texel.x() - std::round(pixel_texel.x())) < 0.05 ||
                std::abs(pixel_texel.y() - std::round(pixel_texel.y())) < 0.05) continue;
            ASSERT_EQ(image.texel[image.index(column, row)], page.texel_at(pixel_uv)) << "at uv " << pixel_uv.transpose();
            seen.insert(image.texel[image.index(column, row)]);
            ++checked;
        }
    }
    EXPECT_GT(checked, 200);
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(checked));  // 48 × 48 texels, one sample each: no repeats alias
}

// The cluster tree: each node's box holds the boxes of the nodes (or clusters) it covers, and
// the top level is a single node holding the part.
TEST(ClusterTree, NodesBoundTheirChildren) {
    const SceneData sphere = make_sphere_mesh(50000);
    const Part& part = sphere.parts.at(0);
    ASSERT_GT(part.clusters.size(), kClusterFanout * kClusterFanout);
    ASSERT_FALSE(part.cluster_levels.empty());
    EXPECT_EQ(part.cluster_levels.back().size(), 1u);
    EXPECT_TRUE(part.cluster_levels.back()[0].contains(part.bounds));
    for (std::size_t level = 0; level < part.cluster_levels.size(); ++level) {
        const std::size_t below = level == 0 ? part.clusters.size() : part.cluster_levels[level - 1].size();
        EXPECT_EQ(part.cluster_levels[level].size(), (below + kClusterFanout - 1) / kClusterFanout);
        for (std::size_t child = 0; child < below; ++child) {
            const Eigen::AlignedBox3d& box = level == 0 ? part.clusters[child].bounds : part.cluster_levels[level - 1][child];
            EXPECT_TRUE(part.cluster_levels[level][child / kClusterFanout].contains(box)) << "level " << level << " child " << child;
        }
    }
}

TEST_F(EngineUnits, DepthToZKernelMatchesTheReadback) {
    OffscreenRenderer renderer(context());
    DrawInstance cube;
    cube.model = renderer.add_model(std::make_shared<SceneData>(make_cube(0.5, true)));
    cube.world_from_model.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    cube.world_from_model.translation() = Eigen::Vector3d(0, 0, 2.5);
    RenderView view;
    view.intrinsics = {120, 120, 63.5, 47.5, 0, 128, 96};
    view.near = 0.2;
    const IdPatch image = renderer.render_full(view, {cube});

    DepthToZ kernel(context(), 8);
    DescriptorArena arena(context());
    Buffer z(context(), 128 * 96 * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::readback);
    renderer.runner().run([&](VkCommandBuffer cmd) { kernel.record(cmd, *renderer.targets(), view.near, z, arena); });
    z.invalidate();
    const auto* values = static_cast<const float*>(z.mapped());
    int finite = 0;
    for (std::size_t i = 0; i < image.depth_z.size(); ++i) {
        if (std::isfinite(image.depth_z[i])) {
            ++finite;
            EXPECT_NEAR(values[i], image.depth_z[i], 1e-6 * image.depth_z[i]) << "pixel " << i;
        } else {
            EXPECT_TRUE(std::isinf(values[i])) << "pixel " << i;
        }
    }
    EXPECT_GT(finite, 1000);
}

TEST_F(EngineUnits, TimestampsFeedAChromeTrace) {
    if (!context().timestamps_supported()) GTEST_SKIP() << "the device has no timestamps";
    CommandRunner runner(context());
    GpuProfiler profiler(context(), 4);
    Buffer buffer(context(), 1 << 20, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::device_local);
    ChromeTrace trace;
    const double submit_us = trace.now_us();
    {
        TraceScope cpu(&trace, "submit_and_wait");
        VkCommandBuffer cmd = runner.begin();
        profiler.reset(cmd);
        {
            GpuStage outer(&profiler, cmd, "outer");
            GpuStage fill(&profiler, cmd, "fill");
            context().vk().vkCmdFillBuffer(cmd, buffer.handle(), 0, VK_WHOLE_SIZE, 0x12345678u);
        }
        runner.submit_and_wait();
    }
    const auto stages = profiler.resolve();
    ASSERT_EQ(stages.size(), 2u);
    EXPECT_EQ(stages[0].name, "outer");
    EXPECT_EQ(stages[1].name, "fill");
    for (const auto& s : stages) EXPECT_GE(s.duration_ms, 0.0);
    EXPECT_GE(stages[0].duration_ms + 1e-9, stages[1].duration_ms) << "the outer stage encloses the inner one";
    trace.add_gpu(stages, submit_us);

    const std::string path = test::temporary_folder("trace") + "/trace.json";
    trace.write(path);
    std::ifstream in(path);
    const nlohmann::json parsed = nlohmann::json::parse(in);
    ASSERT_TRUE(parsed.contains("traceEvents"));
    int complete = 0;
    for (const auto& event : parsed["traceEvents"]) {
        ASSERT_TRUE(event.contains("name") && event.contains("ph") && event.contains("pid") && event.contains("tid"));
        if (event["ph"] == "X") {
            ++complete;
            EXPECT_TRUE(event["ts"].is_number());
            EXPECT_GE(event["dur"].get<double>(), 0.0);
        }
    }
    EXPECT_EQ(complete, 3);  // one CPU scope and two GPU stages
}

TEST_F(EngineUnits, DeviceReportHasTheDocumentedKeys) {
    const nlohmann::json report = nlohmann::json::parse(to_json(make_device_report(context())));
    for (const char* key : {"deviceName", "driverName", "apiVersion", "deviceType", "subgroupSize",
                            "maxComputeSharedMemorySize", "timestampPeriodNs", "shaderBufferFloat32AtomicAdd"}) {
        EXPECT_TRUE(report.contains(key)) << key;
    }
    EXPECT_FALSE(report["deviceName"].get<std::string>().empty());
    EXPECT_EQ(report["apiVersion"].get<std::string>().rfind("1.", 0), 0u);
    EXPECT_TRUE(report["validation"].get<bool>());
}

TEST(DeviceSelection, UnknownSelectorListsTheDevices) {
    ContextOptions options;
    options.device_selector = "no-such-gpu-anywhere";
    try {
        auto context = Context::create(options);
        FAIL() << "a device was chosen for a selector that names none";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-gpu-anywhere"), std::string::npos) << e.what();
    }
    options.device_selector = "0";
    EXPECT_NO_THROW(Context::create(options));
}

}  // namespace
}  // namespace a4d
