#include "render_stage.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/embree_scene.hpp"
#include "attention4d/localization/key_frame.hpp"
#include "attention4d/pipeline/synth_map_gap.hpp"

namespace a4d::bench {

namespace {

struct RenderCase {
    std::string name;
    std::shared_ptr<const SceneData> model;
    Pose world_from_camera;
};

void measure(Context& context, const RenderCase& c, const BenchOptions& options, std::vector<BenchRecord>& out) {
    PinholeIntrinsics k{500, 500, 319.5, 239.5, 0, 640, 480};
    OffscreenRenderer renderer(context);
    DrawInstance instance;
    const auto prepare_start = std::chrono::steady_clock::now();
    instance.model = renderer.add_model(c.model);
    const double prepare_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prepare_start).count();
    const DrawList draws{instance};
    RenderView view;
    view.intrinsics = k;
    view.world_from_camera = c.world_from_camera;
    // No view.colour: gaze lookups need ids and depth only.
    const PixelRect patch{316, 236, 9, 9};
    const PixelRect whole{0, 0, k.width, k.height};

    RenderView tile_view = view;
    tile_view.intrinsics = crop(k, 304, 224, 32, 32);
    const PixelRect tile{0, 0, 32, 32};

    std::vector<double> gpu, wall, wall_full, wall_tile;
    RenderStats stats;
    for (int i = 0; i < options.warmup + options.iterations; ++i) {
        const RenderResult r = renderer.render(view, draws, {&patch, 1});
        const RenderResult full = renderer.render(view, draws, {&whole, 1});
        const RenderResult windowed = renderer.render(tile_view, draws, {&tile, 1});
        if (i < options.warmup) continue;
        wall_tile.push_back(windowed.wall_ms);
        if (r.gpu_ms >= 0) gpu.push_back(r.gpu_ms);
        wall.push_back(r.wall_ms);
        wall_full.push_back(full.wall_ms);
        stats = r.stats;
    }

    EmbreeScene embree;
    embree.add(*c.model, Eigen::Isometry3d::Identity());
    embree.commit();
    std::vector<double> embree_ms;
    const int embree_runs = std::max(1, options.iterations / 3);
    for (int i = 0; i < embree_runs; ++i) {
        const auto start = std::chrono::steady_clock::now();
        std::uint64_t hits = 0;
        for (std::uint32_t row = 0; row < k.height; ++row)
            for (std::uint32_t column = 0; column < k.width; ++column) hits += embree.cast_pixel(k, view.world_from_camera, column, row).hit;
        embree_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        if (hits == 0) throw std::runtime_error("render benchmark: the view of case " + c.name + " is empty");
    }

    // Key frames: colour, depth and ids of the whole image as the tracker renders them, at a
    // key frame's size and at twice its side, from the full mesh and with the tracker's pixel
    // bound (simplified nodes where they are within it).
    struct KeyFrameCost {
        double exact_ms, bounded_ms;
        std::uint64_t exact_triangles, bounded_triangles;
        std::uint32_t bounded_draws;
        std::uint32_t bounded_back_facing;  // clusters and nodes culled as facing away
    };
    const auto key_frame_cost = [&](std::uint32_t width, std::uint32_t height) {
        RenderView key;
        key.intrinsics = {k.fx * width / k.width, k.fy * width / k.width, (width - 1) / 2.0, (height - 1) / 2.0, 0, width, height};
        key.world_from_camera = c.world_from_camera;
        key.colour = true;
        RenderView bounded = key;
        bounded.max_pixel_error = KeyFrameOptions{}.max_pixel_error;
        bounded.cull_back_faces = true;  // as render_key_frame draws them
        const PixelRect all{0, 0, width, height};
        std::vector<double> exact_ms, bounded_ms;
        KeyFrameCost cost{};
        for (int i = 0; i < options.warmup + options.iterations; ++i) {
            const RenderResult e = renderer.render(key, draws, {&all, 1});
            const RenderResult b = renderer.render(bounded, draws, {&all, 1});
            if (i < options.warmup) continue;
            exact_ms.push_back(e.wall_ms);
            bounded_ms.push_back(b.wall_ms);
            cost.exact_triangles = e.stats.triangles_drawn;
            cost.bounded_triangles = b.stats.triangles_drawn;
            cost.bounded_draws = b.stats.draw_calls;
            cost.bounded_back_facing = b.stats.back_facing_culled;
        }
        cost.exact_ms = median(exact_ms);
        cost.bounded_ms = median(bounded_ms);
        return cost;
    };
    const KeyFrameCost small = key_frame_cost(320, 240), large = key_frame_cost(640, 480);

    auto add = [&](const std::string& metric, double value, const std::string& unit) {
        out.push_back({"render", c.name, metric, value, unit});
    };
    add("keyframe_320x240_exact_ms", small.exact_ms, "ms");
    add("keyframe_320x240_ms", small.bounded_ms, "ms");
    add("keyframe_640x480_ms", large.bounded_ms, "ms");
    add("keyframe_side_doubling_ratio", large.bounded_ms / small.bounded_ms, "x");
    add("keyframe_320x240_exact_triangles", double(small.exact_triangles), "triangles");
    add("keyframe_320x240_triangles", double(small.bounded_triangles), "triangles");
    add("keyframe_640x480_triangles", double(large.bounded_triangles), "triangles");
    add("keyframe_320x240_draw_calls", double(small.bounded_draws), "draws");
    add("keyframe_320x240_back_facing_culled", double(small.bounded_back_facing), "clusters");
    if (!gpu.empty()) add("gpu_ms", median(gpu), "ms");
    add("wall_ms", median(wall), "ms");
    add("wall_full_readback_ms", median(wall_full), "ms");
    add("tile32_wall_ms", median(wall_tile), "ms");
    add("embree_ms", median(embree_ms), "ms");
    add("speedup_vs_embree", median(embree_ms) / median(wall_full), "x");
    add("triangles_drawn", double(stats.triangles_drawn), "triangles");
    add("model_triangles", double(c.model->triangle_count), "triangles");
    add("prepare_ms", prepare_ms, "ms");
}

// Each case's key frame at 320×240 against the bundled room's in the same run: what a larger
// map costs where the image is the same size.
void add_ratios_to_bundled(std::vector<BenchRecord>& records) {
    const auto value = [&](const std::string& case_name, const std::string& metric) {
        for (const BenchRecord& r : records)
            if (r.case_name == case_name && r.metric == metric) return r.value;
        return std::nan("");
    };
    const double bundled = value("bundled_640x480", "keyframe_320x240_ms");
    std::vector<BenchRecord> ratios;
    for (const BenchRecord& r : records) {
        if (r.metric == "keyframe_320x240_ms" && r.case_name != "bundled_640x480") {
            ratios.push_back({"render", r.case_name, "keyframe_320x240_vs_bundled", r.value / bundled, "x"});
        }
    }
    records.insert(records.end(), ratios.begin(), ratios.end());
}

}  // namespace

std::vector<BenchRecord> run_render_stage(Context& context, const BenchOptions& options) {
    std::vector<RenderCase> cases;
    cases.push_back({"bundled_640x480", std::make_shared<SceneData>(make_demo_room()),
                     look_at({0.6, 1.6, 0.6}, {2.0, 0.8, 3.0}, {0, -1, 0})});
    const Pose sphere_view = look_at({0, 0.3, -2.6}, {0, 0, 0}, {0, -1, 0});
    if (options.quick) {
        cases.push_back({"tri_10k_640x480", std::make_shared<SceneData>(make_sphere_mesh(10'000)), sphere_view});
    } else {
        cases.push_back({"tri_100k_640x480", std::make_shared<SceneData>(make_sphere_mesh(100'000)), sphere_view});
        cases.push_back({"tri_1m_640x480", std::make_shared<SceneData>(make_sphere_mesh(1'000'000)), sphere_view});
        cases.push_back({"tri_4m_640x480", std::make_shared<SceneData>(make_sphere_mesh(4'000'000)), sphere_view});
        // The bundled room as a scanner delivers it: every surface cut into a million triangles,
        // 2 mm of noise, from the bundled case's pose.
        SynthMapGap scan;
        scan.triangles = 1'000'000;
        cases.push_back({"scan_1m_640x480", std::make_shared<SceneData>(scanned_map(make_demo_room(), scan)), cases.front().world_from_camera});
    }
    std::vector<BenchRecord> records;
    for (const auto& c : cases) measure(context, c, options, records);
    add_ratios_to_bundled(records);
    return records;
}

}  // namespace a4d::bench
