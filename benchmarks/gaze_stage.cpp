#include "gaze_stage.hpp"

#include <chrono>
#include <memory>
#include <random>

#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/foveal_attention.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "attention4d/gaze/embree_scene.hpp"

namespace a4d::bench {

namespace {
double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

std::vector<BenchRecord> run_gaze_stage(Context& context, const BenchOptions& options) {
    struct Case {
        std::string name;
        std::shared_ptr<const SceneData> model;
        Eigen::Vector3d centre;
        double distance;
    };
    std::vector<Case> cases;
    cases.push_back({"bundled", std::make_shared<SceneData>(make_demo_room()), {2.0, 1.3, 3.0}, 0.0});
    cases.push_back({"tri_100k", std::make_shared<SceneData>(make_sphere_mesh(options.quick ? 10'000 : 100'000)), {0, 0, 0}, 2.6});
    if (!options.quick) cases.push_back({"tri_1m", std::make_shared<SceneData>(make_sphere_mesh(1'000'000)), {0, 0, 0}, 2.6});
    const CalibratedCamera camera{{911.3, 910.8, 961.2, 541.7, 0, 1920, 1080}, {-0.052, 0.083, 0.0006, -0.0003, -0.041}};
    const std::size_t samples = options.quick ? 512 : 4096;

    std::vector<BenchRecord> records;
    for (const Case& c : cases) {
        OffscreenRenderer renderer(context);
        DrawList draws(1);
        draws[0].model = renderer.add_model(c.model);
        draws[0].object_id = 1;
        // A head that moves between samples: inside the room for the bundled case, around the
        // mesh for the others; gaze anywhere in the image.
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> unit(0, 1);
        std::vector<GazeQuery> queries;
        for (std::size_t i = 0; i < samples; ++i) {
            Pose pose;
            if (c.distance == 0.0) {
                const Eigen::Vector3d eye(0.8 + 2.4 * unit(rng), 1.5 + 0.2 * unit(rng), 0.8 + 4.4 * unit(rng));
                pose = look_at(eye, c.centre + Eigen::Vector3d(unit(rng) - 0.5, 0, unit(rng) - 0.5), {0, -1, 0});
            } else {
                const double a = 6.2831853 * unit(rng);
                pose = look_at(c.centre + c.distance * Eigen::Vector3d(std::cos(a), 0.3 * (unit(rng) - 0.5), std::sin(a)), c.centre, {0, -1, 0});
            }
            queries.push_back({{200 + 1520 * unit(rng), 100 + 880 * unit(rng)}, true, true, pose});
        }
        GazeHitLookup lookup(renderer, camera);
        (void)lookup.lookup(std::span<const GazeQuery>(queries.data(), std::min<std::size_t>(256, queries.size())), draws);  // warm-up
        std::vector<double> rates;
        std::vector<GazeHit> hits;
        for (int run = 0; run < std::max(1, options.iterations / 3); ++run) {
            const auto start = std::chrono::steady_clock::now();
            hits = lookup.lookup(queries, draws);
            rates.push_back(samples / (ms_since(start) / 1000.0));
        }

        // Foveal attention on top of the hits: one 31×31 window (σ = 1°, 3σ reach) per hit sample.
        FovealSplatter splatter(renderer);
        const std::vector<double> weights(samples, 0.01);
        std::vector<double> foveal_rates;
        for (int run = 0; run < std::max(1, options.iterations / 3); ++run) {
            AttentionAccumulator attention;
            const auto start = std::chrono::steady_clock::now();
            splatter.accumulate(queries, hits, weights, draws, attention);
            foveal_rates.push_back(samples / (ms_since(start) / 1000.0));
        }

        auto build_start = std::chrono::steady_clock::now();
        EmbreeScene embree;
        embree.add(*c.model, Eigen::Isometry3d::Identity());
        embree.commit();
        const double build_ms = ms_since(build_start);
        std::vector<RayHit> rays(samples);
        const auto cast_start = std::chrono::steady_clock::now();
        for (std::size_t i = 0; i < samples; ++i) {
            const Eigen::Vector3d direction = queries[i].world_from_camera.linear() * pixel_to_ray(camera, queries[i].pixel);
            rays[i] = embree.cast(queries[i].world_from_camera.translation(), direction);
        }
        const double embree_rate = samples / (ms_since(cast_start) / 1000.0);
        std::size_t agree = 0;
        for (std::size_t i = 0; i < samples; ++i) {
            const bool ours = hits[i].status == GazeStatus::hit;
            agree += ours == rays[i].hit && (!ours || hits[i].primitive == rays[i].primitive);
        }
        records.push_back({"gaze", c.name, "samples_per_s", median(rates), "1/s"});
        records.push_back({"gaze", c.name, "foveal_samples_per_s", median(foveal_rates), "1/s"});
        records.push_back({"gaze", c.name, "embree_rays_per_s", embree_rate, "1/s"});
        records.push_back({"gaze", c.name, "embree_build_ms", build_ms, "ms"});
        records.push_back({"gaze", c.name, "agreement", double(agree) / samples, "fraction"});
    }
    return records;
}

}  // namespace a4d::bench
