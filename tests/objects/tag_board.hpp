// A printed AprilTag board for tests: a 0.24 m quad whose texture holds a 2 × 2 grid of tags
// (ids 0–3) of one family, and the board's layout for pose estimation.
#pragma once

#include <memory>

#include <opencv2/core/mat.hpp>

#include "attention4d/engine/id_readback.hpp"
#include "attention4d/engine/scene_data.hpp"
#include "attention4d/objects/tag_family.hpp"
#include "attention4d/objects/tag_pose.hpp"

namespace a4d::test {

struct Board {
    std::shared_ptr<SceneData> model;  // in the board's frame: x, y along the texture, z behind the print
    TagBoard layout;
};

Board make_board(const TagFamily& family);

// A rendered colour image as the 8-bit grey a detector reads; nothing drawn is white (a board on
// a white wall).
cv::Mat grey_image(const IdPatch& patch);

}  // namespace a4d::test
