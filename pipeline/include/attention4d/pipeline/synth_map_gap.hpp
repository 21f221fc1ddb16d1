// `a4d synth --map-gap`: the map a4d process tracks against differs from the world the video
// shows as a scan differs from the place it scanned. Its textures were taken by another camera
// (another exposure and white balance) and came out a little blurred; its surfaces are off by a
// few millimetres; small objects were not scanned at all (or have been put there since). Without
// the gap the map is exactly the rendered world, which no user's map is.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct SynthMapGap {
    double exposure = 0.8;                             // the scan's exposure, a gain in linear light
    Eigen::Vector3d white_balance{1.08, 1.0, 0.9};     // its white balance: R, G, B gains in linear light
    double texture_blur_texels = 2.0;                  // σ of the textures' Gaussian blur (in linear light)
    double geometry_noise_m = 0.002;                   // σ of each vertex's displacement, per axis
    // A scanner's mesh is dense: every part cut into at least this many triangles in all (0: as
    // modelled); see densified().
    std::uint64_t triangles = 0;
    std::uint32_t seed = 1;
    // What the scan lacks: every triangle lying wholly in one of these boxes (model coordinates)
    // — the demo room's two cups on the table and the small box stacked on the boxes.
    struct Missing {
        std::string name;
        Eigen::AlignedBox3d region;
    };
    std::vector<Missing> missing = {
        {"cup on the table (north)", {Eigen::Vector3d(1.599, 0.759, 2.699), Eigen::Vector3d(1.701, 0.881, 2.801)}},
        {"cup on the table (south)", {Eigen::Vector3d(2.199, 0.759, 2.999), Eigen::Vector3d(2.281, 0.861, 3.081)}},
        {"box on the boxes", {Eigen::Vector3d(0.399, 0.499, 4.699), Eigen::Vector3d(0.801, 0.801, 5.101)}},
    };
};

// The world as the scan has it. Vertices at the same place move together (the displacement is a
// function of the position and the seed), so that boxes stay closed.
SceneData scanned_map(const SceneData& world, const SynthMapGap& gap);

// The model with each part's triangles cut into n² (every edge into n pieces, n from the
// part's longest edge and one edge length for the whole model, chosen so that the model has at
// least `triangles`): as dense as a scan, watertight where the model was (the points of an
// edge are one vertex for both its triangles), UVs and colours interpolated, skinned parts kept.
SceneData densified(const SceneData& model, std::uint64_t triangles);

// The gap's parameters for truth/synth.json.
nlohmann::json describe(const SynthMapGap& gap);

}  // namespace a4d
