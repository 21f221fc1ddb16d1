#version 460
#extension GL_GOOGLE_include_directive : require
#include "id_pass.h"

layout(location = 0) in vec2 in_uv;
layout(location = 1) in vec4 in_color;
layout(location = 2) flat in uint in_draw;

layout(std430, set = 0, binding = 0) readonly buffer Draws { DrawData draws[]; };
layout(set = 1, binding = 0) uniform sampler2D base_colour;  // bound per draw call
layout(push_constant) uniform Push { IdPassPush pc; };

layout(location = 0) out uint out_texel;
layout(location = 1) out uint out_object;
layout(location = 2) out uint out_primitive;
layout(location = 3) out uint out_category;
layout(location = 4) out vec4 out_colour;

void main() {
    DrawData d = draws[in_draw];
    const bool simplified = pc.first_triangle == kSimplifiedTriangles;
    uint triangle = pc.first_triangle + uint(gl_PrimitiveID);  // within the part
    if ((d.flags & kDrawPerTriangleTexels) != 0u) {
        out_texel = simplified ? kNoId : d.texel_base + triangle;
    } else {
        // The ID texture in the paper's sense: texel id = row * width + column of the page's
        // grid, which spans every repeat of the texture the part's UVs cover (TexelPage).
        vec2 local = max((in_uv - d.texel_uv_origin) / d.texel_uv_extent, vec2(0.0));
        uvec2 texel = min(uvec2(local * vec2(d.texel_width, d.texel_height)),
                          uvec2(d.texel_width - 1u, d.texel_height - 1u));
        out_texel = d.texel_base + texel.y * d.texel_width + texel.x;
    }
    out_object = d.object_id;
    out_primitive = simplified ? kNoId : d.triangle_offset + triangle;
    out_category = d.category;
    vec4 colour = d.base_color_factor * in_color;
    if (pc.texture_index != kNoTexture) {
        colour *= texture(base_colour, in_uv);
    }
    out_colour = vec4(colour.rgb, 1.0);
}
