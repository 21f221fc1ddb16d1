// `a4d synth --photos DIR`: the room's walls, floor and poster in real photographs instead of its
// procedural patterns — the texture statistics a camera sees in the field (sensor noise, JPEG
// blocks, clutter at every scale), which our own patterns do not have.
//
// Every JPEG or PNG in DIR is taken in name order. Each surface gets a 2 × 2 mosaic of them (at
// least 1024 px on its long side, as a scanned map's textures are). No tag in a wall may confuse
// the board's: a photograph with a `<name>.txt` beside it of AprilTag corners (one tag a line:
// "id, (x y), (x y), (x y), (x y)", as ../shared/data/apriltag-real has them) has those tags
// painted out (OpenCV's Telea inpainting), and so has every tag36h11 tag the detector still
// finds in a mosaic.
#pragma once

#include <string>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

// `room` (the demo room, make_demo_room()) with its "floor", "wall" and "poster" textures made of
// the photographs in `folder`. Throws a4d::Error naming the folder or file when there are no
// photographs or one cannot be read.
SceneData with_photographs(SceneData room, const std::string& folder);

}  // namespace a4d
