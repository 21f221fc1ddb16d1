// The engine alone: renders a cube and checks the object id at the image centre.
#include <cstdio>
#include <memory>

#include <attention4d/engine/context.hpp>
#include <attention4d/engine/offscreen_renderer.hpp>
#include <attention4d/engine/procedural_scenes.hpp>

int main() {
    auto context = a4d::Context::create();
    a4d::OffscreenRenderer renderer(*context);
    a4d::DrawInstance cube;
    cube.model = renderer.add_model(std::make_shared<a4d::SceneData>(a4d::make_cube(0.5, true)));
    cube.object_id = 4242;
    cube.world_from_model.translation() = Eigen::Vector3d(0, 0, 3);
    a4d::RenderView view;
    view.intrinsics = {100, 100, 49.5, 49.5, 0, 100, 100};
    const a4d::PixelRect centre{50, 50, 1, 1};
    const auto result = renderer.render(view, {cube}, {&centre, 1});
    std::printf("object id at the centre: %u\n", result.patches.at(0).object.at(0));
    return result.patches.at(0).object.at(0) == 4242 ? 0 : 1;
}
