// A rendered colour image as the 8-bit grey a tag detector reads, for tests that print tag
// boards (objects/tag_board_model.hpp) into rendered scenes.
#pragma once

#include <opencv2/core/mat.hpp>

#include "attention4d/engine/id_readback.hpp"

namespace a4d::test {

// Nothing drawn is white (a board on a white wall).
cv::Mat grey_image(const IdPatch& patch);

}  // namespace a4d::test
