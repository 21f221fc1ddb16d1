#include "render_stage.hpp"

#include <chrono>
#include <memory>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/embree_scene.hpp"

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
    instance.model = renderer.add_model(c.model);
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

    auto add = [&](const std::string& metric, double value, const std::string& unit) {
        out.push_back({"render", c.name, metric, value, unit});
    };
    if (!gpu.empty()) add("gpu_ms", median(gpu), "ms");
    add("wall_ms", median(wall), "ms");
    add("wall_full_readback_ms", median(wall_full), "ms");
    add("tile32_wall_ms", median(wall_tile), "ms");
    add("embree_ms", median(embree_ms), "ms");
    add("speedup_vs_embree", median(embree_ms) / median(wall_full), "x");
    add("triangles_drawn", double(stats.triangles_drawn), "triangles");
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
    }
    std::vector<BenchRecord> records;
    for (const auto& c : cases) measure(context, c, options, records);
    return records;
}

}  // namespace a4d::bench
