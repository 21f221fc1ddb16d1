// PNG pictures of the ID targets for a person to look at: colour as rendered, ids in false
// colour (each id its own hue, nothing in black), categories in a fixed palette, depth as grey
// (near white, far dark, nothing black).
#pragma once

#include <cstdint>
#include <string>

#include "attention4d/engine/id_readback.hpp"

namespace a4d {

enum class IdChannel { texel, object, primitive };

// The RGB colour of an id in pictures (each id its own hue; the "nothing" id black), written to
// out[0..2] (out[3], alpha, 255).
void id_colour(std::uint32_t id, std::uint8_t* out);

// The RGB colour of a category value in pictures: map green, object orange, human pink, user
// labels further colours, nothing black.
const std::uint8_t* category_colour(std::uint8_t category);

// Each throws a4d::Error naming the file when it cannot be written.
void write_colour_png(const IdPatch& patch, const std::string& path);
void write_id_png(const IdPatch& patch, IdChannel channel, const std::string& path);
void write_category_png(const IdPatch& patch, const std::string& path);
void write_depth_png(const IdPatch& patch, const std::string& path);

// Writes colour.png (when present), texel_id.png, object_id.png, primitive_id.png, category.png
// and depth.png into `directory` (created when missing), each name prefixed with `prefix`.
void write_id_pictures(const IdPatch& patch, const std::string& directory, const std::string& prefix = "");

}  // namespace a4d
