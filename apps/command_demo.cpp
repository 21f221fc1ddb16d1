#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "attention4d/engine/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/gltf_loader.hpp"
#include "attention4d/engine/gltf_writer.hpp"
#include "attention4d/engine/image_export.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "attention4d/engine/procedural_scenes.hpp"
#include "commands.hpp"

namespace a4d::app {

void add_demo_command(CLI::App& app) {
    auto* command = app.add_subcommand("demo", "The main job on the bundled default: writes the demo room as a map and renders it from a walk of poses");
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
            const Eigen::Vector3d eye(0.6 + 2.8 * t, 1.6, 0.6 + 0.8 * std::sin(3.0 * t));
            RenderView view;
            view.intrinsics = k;
            view.world_from_camera = look_at(eye, {2.0, 0.8, 3.0}, {0, -1, 0});
            cube.world_from_model.linear() = Eigen::AngleAxisd(t * 1.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
            const IdPatch image = renderer.render_full(view, {room, cube}, true);
            char prefix[32];
            std::snprintf(prefix, sizeof prefix, "pose%02d_", i);
            write_id_pictures(image, *out, prefix);
            std::printf("pose %d: camera at (%.2f %.2f %.2f) → %s/%s*.png\n", i, eye.x(), eye.y(), eye.z(), out->c_str(), prefix);
        }
    });
}

}  // namespace a4d::app
