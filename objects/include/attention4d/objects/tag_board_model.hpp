// A printed AprilTag board as a model: a square quad whose texture holds a 2 × 2 grid of tags
// (ids first_id … first_id + 3) of one family on white, and the board's layout for pose
// estimation. The paper's accuracy experiments used such a board (0.24 × 0.24 m); the synthetic
// recordings and the tests print it.
#pragma once

#include <memory>

#include "attention4d/engine/scene_data.hpp"
#include "attention4d/objects/tag_family.hpp"
#include "attention4d/objects/tag_pose.hpp"

namespace a4d {

struct TagBoardModel {
    // In the board's frame: origin at its centre, x and y along the texture's columns and rows
    // (as the tags' own frames), z behind the print; the printed side faces -z.
    std::shared_ptr<SceneData> model;
    TagBoard layout;  // board_from_tag of each tag id, and their black squares' edge
};

TagBoardModel make_tag_board_model(const TagFamily& family, double size_m = 0.24, int first_id = 0);

}  // namespace a4d
