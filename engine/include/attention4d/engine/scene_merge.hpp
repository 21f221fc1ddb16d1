// Several models as one: each placed by its world transform, for a single file that shows the
// whole scene (a4d process's attention.glb: the map and every object with its heatmap baked).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

struct PlacedScene {
    const SceneData* scene = nullptr;
    Eigen::Isometry3d world_from_model = Eigen::Isometry3d::Identity();
    std::string name;  // prefixed to its node names ("board/tag_7"); empty: none
};

// One model holding every part of the placed ones (their transforms folded into each part's
// model_from_part), materials and textures carried along (textures in the order of `placed`,
// each scene's in its own order). Skins are dropped: a skinned model comes in its rest pose.
// Texel pages and clusters are rebuilt for the merged model.
SceneData merge_scenes(const std::vector<PlacedScene>& placed);

}  // namespace a4d
