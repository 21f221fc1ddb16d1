// The contract of the ID render pass, shared by id_pass.vert/frag and engine/src/id_renderer.cpp.
#ifndef A4D_ID_PASS_H
#define A4D_ID_PASS_H

#include "shared_types.h"

A4D_GPU_NAMESPACE_BEGIN

// Value of every uint target where nothing was drawn.
A4D_CONST(uint, kNoId, 0xFFFFFFFFu)
// IdPassPush.texture_index when the material has no base-colour texture.
A4D_CONST(uint, kNoTexture, 0xFFFFFFFFu)
// IdPassPush.first_triangle of a draw from a part's simplified nodes (mesh_lod.hpp): its
// triangles are not the mesh's, so it writes no primitive id (nor a per-triangle texel id).
A4D_CONST(uint, kSimplifiedTriangles, 0xFFFFFFFFu)
// DrawData.flags
A4D_CONST(uint, kDrawPerTriangleTexels, 1u)  // no UVs: texel id = page base + triangle index in the part
A4D_CONST(uint, kDrawHasUv, 2u)

// Colour attachment locations.
A4D_CONST(uint, kTargetTexel, 0u)
A4D_CONST(uint, kTargetObject, 1u)
A4D_CONST(uint, kTargetPrimitive, 2u)
A4D_CONST(uint, kTargetCategory, 3u)
A4D_CONST(uint, kTargetColour, 4u)

// One entry per (part, instance) drawn; the vertex shader finds it through gl_InstanceIndex.
struct DrawData {
    mat4 world_from_model;
    vec4 base_color_factor;
    uint object_id;          // 32-bit instance id written to the object target
    uint category;           // written to the R8 category target
    uint triangle_offset;    // primitive id = triangle_offset + IdPassPush.first_triangle + gl_PrimitiveID
    uint part_index;         // the part of the model (a glTF primitive placed by a node)
    uint texel_base;         // first texel id of this part's ID-texture page
    uint texel_width;        // page size in texels (for per-triangle pages: triangle count, 1)
    uint texel_height;
    uint flags;
    vec2 texel_uv_origin;    // the page's grid spans [origin, origin + extent] in UV (whole tiles)
    vec2 texel_uv_extent;
    uint joint_base;         // skinned parts: this instance's first joint matrix in the Joints buffer
    uint pad0;
    uint pad1;
    uint pad2;
};

struct IdPassPush {
    mat4 clip_from_world;
    // Per draw call (every instance of one draw shares the part and so the material); the
    // texture itself is bound as set 1 for the draw.
    uint texture_index;      // scene-wide texture index, or kNoTexture (then the texture is not sampled)
    // The draw covers one cluster of a part; gl_PrimitiveID restarts at each draw, so this is the
    // index of the cluster's first triangle within the part.
    uint first_triangle;
    uint pad1;
    uint pad2;
};

A4D_GPU_NAMESPACE_END

#ifndef __cplusplus
// Vertex colours arrive as sRGB code values (Vertex::color); the pass shades in light.
vec3 vertex_colour_in_light(vec3 code) {
    return mix(code / 12.92, pow((code + 0.055) / 1.055, vec3(2.4)), greaterThan(code, vec3(0.04045)));
}
#endif

#endif
