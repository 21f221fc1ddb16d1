#include <cstdio>
#include <memory>

#include "attention4d/core/camera.hpp"
#include "attention4d/engine/context.hpp"
#include "attention4d/engine/image_export.hpp"
#include "attention4d/engine/offscreen_renderer.hpp"
#include "commands.hpp"
#include "attention4d/pipeline/scene_loading.hpp"

namespace a4d::app {

namespace {
struct RenderOptions {
    std::string map, pose, intrinsics, size = "640x480", out, trace;
    double near = 0.05;
};
}  // namespace

void add_render_command(CLI::App& app) {
    auto* command = app.add_subcommand("render", "Render a map's colour, ID and depth images from one pose to PNG files");
    auto o = std::make_shared<RenderOptions>();
    command->add_option("--map", o->map, "glTF map (.glb or .gltf), or 'demo' for the bundled room")->required();
    command->add_option("--pose", o->pose, "camera-to-world pose \"tx ty tz qx qy qz qw\" (OpenCV camera: x right, y down, z forward)")->required();
    command->add_option("--intrinsics", o->intrinsics, "pinhole \"fx fy cx cy\" in pixels")->required();
    command->add_option("--size", o->size, "image size WxH")->capture_default_str();
    command->add_option("--near", o->near, "near plane in metres")->capture_default_str();
    command->add_option("--out", o->out, "output folder")->required();
    command->add_option("--trace", o->trace, "also write a Chrome trace (JSON) of the CPU and GPU stages");
    command->callback([o] {
        std::uint32_t width = 0, height = 0;
        parse_size(o->size, width, height);
        RenderView view;
        view.intrinsics = parse_intrinsics(o->intrinsics, width, height);
        view.world_from_camera = parse_pose(o->pose);
        view.near = o->near;
        ChromeTrace trace;
        std::shared_ptr<const SceneData> map;
        {
            TraceScope load(&trace, "load map");
            map = load_map(o->map);
        }
        auto context = Context::create();
        OffscreenRenderer renderer(*context);
        renderer.set_trace(&trace);
        DrawInstance instance;
        {
            TraceScope upload(&trace, "upload map");
            instance.model = renderer.add_model(map);
        }
        instance.object_id = 0;
        view.colour = true;
        const IdPatch image = renderer.render_full(view, {instance});
        {
            TraceScope pictures(&trace, "write PNGs");
            write_id_pictures(image, o->out);
        }
        if (!o->trace.empty()) trace.write(o->trace);
        std::size_t covered = 0;
        for (auto id : image.object) covered += id != 0xFFFFFFFFu;
        std::printf("wrote %s/{colour,texel_id,object_id,primitive_id,category,depth}.png (%ux%u, %.1f%% of pixels hit the map)\n",
                    o->out.c_str(), width, height, 100.0 * covered / image.object.size());
    });
}

}  // namespace a4d::app
