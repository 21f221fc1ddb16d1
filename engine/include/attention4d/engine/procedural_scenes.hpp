// Models built in code: analytic shapes for tests, meshes of a chosen triangle count for
// benchmarks, and the bundled demo room (the project ships its generator, not third-party assets).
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

}  // namespace a4d
