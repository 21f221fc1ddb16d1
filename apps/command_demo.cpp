#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/image_export.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "attention4d/gaze/attention_export.hpp"
#include "attention4d/gaze/foveal_attention.hpp"
#include "attention4d/gaze/gaze_hit.hpp"
#include "commands.hpp"

namespace a4d::app {

namespace {

// The demo's walk: along the room at eye height, t in [0, 1].
Eigen::Vector3d walk_eye(double t) { return {0.6 + 2.8 * t, 1.6, 0.6 + 0.8 * std::sin(3.0 * t)}; }

// Ten seconds of 100 Hz gaze along the walk: fixations of 0.3–0.8 s on things in the room, with
// 0.5° of noise and the odd blink, the head turned towards the table. Every sample goes through
// the exact hit lookup, then into hit-count and foveal attention; the attention comes out as
// float pages, heatmaps, baked .glb files and a picture of the baked room.
void simulate_gaze(OffscreenRenderer& renderer, const DrawList& draws, const std::shared_ptr<const SceneData>& room,
                   const std::shared_ptr<const SceneData>& cube, const std::string& out) {
    const CalibratedCamera camera{{911.3, 910.8, 961.2, 541.7, 0, 1920, 1080}, {-0.052, 0.083, 0.0006, -0.0003, -0.041}};
    const std::vector<std::pair<const char*, Eigen::Vector3d>> targets{
        {"table", {1.8, 0.76, 2.9}}, {"cube", draws[1].world_from_model.translation()}, {"poster", {1.9, 1.4, 5.99}},
        {"shelf", {3.6, 1.2, 1.6}}, {"cups", {1.65, 0.82, 2.75}}, {"boxes", {3.55, 0.7, 5.2}}};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0, 1);
    std::normal_distribution<double> noise(0, 0.5 * 3.14159265358979 / 180);
    std::vector<GazeQuery> queries;
    const int samples = 1000;
    std::size_t target = 0;
    int fixation_left = 0;
    for (int i = 0; i < samples; ++i) {
        if (fixation_left-- <= 0) {
            target = static_cast<std::size_t>(unit(rng) * targets.size()) % targets.size();
            fixation_left = 30 + static_cast<int>(unit(rng) * 50);
        }
        const Pose pose = look_at(walk_eye(i / double(samples - 1)), {2.0, 0.9, 3.2}, {0, -1, 0});
        Eigen::Vector3d ray = (pose.inverse() * targets[target].second).normalized();
        ray += Eigen::Vector3d(noise(rng), noise(rng), 0);
        GazeQuery query{point_to_pixel(camera, ray), unit(rng) > 0.03, true, pose};
        queries.push_back(query);
    }
    GazeHitLookup lookup(renderer, camera);
    const std::vector<GazeHit> hits = lookup.lookup(queries, draws);
    const std::vector<double> seconds(queries.size(), 0.01);
    AttentionAccumulator counted, foveal;
    for (const GazeHit& hit : hits) counted.add(hit, 0.01);
    FovealSplatter(renderer).accumulate(queries, hits, seconds, draws, foveal);
    std::map<std::string, int> statuses;
    for (const GazeHit& hit : hits) ++statuses[to_string(hit.status)];
    std::printf("gaze: %d samples:", samples);
    for (const auto& [status, count] : statuses) std::printf(" %s %d", status.c_str(), count);
    std::printf("; attributed %.2f s (hit counting) / %.2f s (foveal, sigma 1 deg)\n", counted.attributed(), foveal.attributed());

    const std::string folder = out + "/attention";
    HeatmapStyle style;
    style.blur_texels = 4;  // pictures: close the gaps between texels finer than the window's pixels
    write_attention_images(foveal, draws[0].object_id, *room, folder, "room", style);
    write_attention_images(foveal, draws[1].object_id, *cube, folder, "cube", style);
    HeatmapStyle counts = style;
    counts.blur_texels = 2;
    write_attention_images(counted, draws[0].object_id, *room, folder, "room_hit_count", counts);
    auto baked_room = std::make_shared<SceneData>(bake_attention(*room, foveal, draws[0].object_id, style));
    auto baked_cube = std::make_shared<SceneData>(bake_attention(*cube, foveal, draws[1].object_id, style));
    write_glb(*baked_room, folder + "/room_attention.glb");
    write_glb(*baked_cube, folder + "/cube_attention.glb");

    // The baked room as a glTF viewer would show it, from the walk's start.
    DrawList baked(2);
    baked[0].model = renderer.add_model(baked_room);
    baked[1] = draws[1];
    baked[1].model = renderer.add_model(baked_cube);
    RenderView view;
    view.intrinsics = {500, 500, 319.5, 239.5, 0, 640, 480};
    view.world_from_camera = look_at({2.0, 2.2, 0.4}, {2.0, 0.8, 3.4}, {0, -1, 0});
    view.colour = true;
    write_colour_png(renderer.render_full(view, baked), out + "/attention_view.png");
    std::printf("attention: %s/ (float .tiff pages, .png heatmaps, room_attention.glb, cube_attention.glb), %s/attention_view.png\n",
                folder.c_str(), out.c_str());
}

}  // namespace

void add_demo_command(CLI::App& app) {
    auto* command = app.add_subcommand("demo", "The engine alone on the bundled room (no recording): writes it as a map, renders a walk through it and simulated attention (the main job is scripts/demo)");
    auto out = std::make_shared<std::string>("out/demo");
    command->add_option("--out", *out, "output folder")->capture_default_str();
    command->callback([out] {
        // The map goes through the same path a user's map does: written as .glb, loaded back.
        const std::string map_path = (std::filesystem::path(*out) / "demo_room.glb").string();
        write_glb(make_demo_room(), map_path);
        auto map = std::make_shared<SceneData>(load_gltf(map_path));
        std::printf("map: %s (%u triangles, %zu textures, %u ID-texture texels)\n", map_path.c_str(), map->triangle_count,
                    map->textures.size(), map->texel_count);

        auto context = Context::create();
        OffscreenRenderer renderer(*context);
        DrawInstance room;
        room.model = renderer.add_model(map);
        room.object_id = 0;
        // A second instance of a procedural cube, as a dynamic object would be.
        DrawInstance cube;
        cube.model = renderer.add_model(std::make_shared<SceneData>(make_cube(0.15, true)));
        cube.object_id = 1;
        cube.category = static_cast<std::uint8_t>(Category::object);
        cube.world_from_model.translation() = Eigen::Vector3d(2.0, 0.95, 3.0);

        PinholeIntrinsics k{500, 500, 319.5, 239.5, 0, 640, 480};
        const int poses = 4;
        for (int i = 0; i < poses; ++i) {
            // Walk along the room at eye height, looking at the table from changing angles.
            const double t = double(i) / (poses - 1);
            const Eigen::Vector3d eye = walk_eye(t);
            RenderView view;
            view.intrinsics = k;
            view.world_from_camera = look_at(eye, {2.0, 0.8, 3.0}, {0, -1, 0});
            cube.world_from_model.linear() = Eigen::AngleAxisd(t * 1.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
            view.colour = true;
            const IdPatch image = renderer.render_full(view, {room, cube});
            char prefix[32];
            std::snprintf(prefix, sizeof prefix, "pose%02d_", i);
            write_id_pictures(image, *out, prefix);
            std::printf("pose %d: camera at (%.2f %.2f %.2f) → %s/%s*.png\n", i, eye.x(), eye.y(), eye.z(), out->c_str(), prefix);
        }
        cube.world_from_model.linear().setIdentity();
        simulate_gaze(renderer, {room, cube}, map, std::static_pointer_cast<const SceneData>(renderer.scene().model(cube.model).data), *out);
    });
}

}  // namespace a4d::app
