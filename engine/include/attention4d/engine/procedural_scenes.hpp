// Models built in code: analytic shapes for tests, meshes of a chosen triangle count for
// benchmarks, the bundled demo room, and a walking person for synthetic recordings on a machine
// without third-party models (the project ships its generators, not third-party assets).
#pragma once

#include <cstdint>

#include "attention4d/engine/scene_data.hpp"

namespace a4d {

// A square quad in the z = 0 plane of its model frame, from (-half, -half) to (half, half), facing
// -z, UV (0,0) at (-half, -half) and (1,1) at (half, half); two triangles; a checker texture of
// texture_size² texels, so its ID-texture page has texture_size² texels too.
SceneData make_textured_quad(double half_size, std::uint32_t texture_size);

// An axis-aligned cube centred at the origin, 12 triangles; each face maps the full UV square.
// Without UVs its texel ids fall back to per-triangle ids.
SceneData make_cube(double half_size, bool with_uv);

// A closed, bumpy sphere of radius ~1 with at least `triangle_count` triangles (for benchmarks).
SceneData make_sphere_mesh(std::uint32_t triangle_count, double radius = 1.0);

// The bundled demo: a 4 × 6 × 2.6 m room (x across, y up, z along; floor at y = 0) with textured
// walls, floor and ceiling, a table, shelves and boxes, rich in texture for NID tracking.
SceneData make_demo_room();

// A skinned person ~1.75 m tall walking on the spot, with CesiumMan's conventions (y up, feet at
// the origin, facing +z): 15 joints (hips the root; spine, chest, neck, head; left_/right_
// upper_arm, lower_arm, upper_leg, lower_leg, foot), one skin, a mesh of 300 triangles in
// vertex colours (shirt, trousers, skin, shoes) over one UV atlas, knees, elbows, hips and
// ankles blended half-and-half between their two joints, and one looping clip "Walk" (1.1 s;
// rotations, and the hips' translation for their bob). The mesh is three parts, each its own
// node: "face" (the head's front), "head_and_neck" (the rest of them) and "body" (node names
// stay unique: a joint stream addresses the joints by theirs).
SceneData make_walking_figure();

// Where a wearer's scene camera sits on the figure in its rest pose (model frame): between the
// eyes, 2 cm in front of the face, as glasses hold it.
inline constexpr double kFigureEyes[3] = {0.0, 1.66, 0.115};

}  // namespace a4d
