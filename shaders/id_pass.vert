#version 460
#extension GL_GOOGLE_include_directive : require
#include "id_pass.h"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;

layout(std430, set = 0, binding = 0) readonly buffer Draws { DrawData draws[]; };
layout(push_constant) uniform Push { IdPassPush pc; };

layout(location = 0) out vec2 out_uv;
layout(location = 1) out vec4 out_color;
layout(location = 2) flat out uint out_draw;

void main() {
    // firstInstance selects the DrawData: one indexed draw covers every instance of a part.
    DrawData d = draws[gl_InstanceIndex];
    gl_Position = pc.clip_from_world * (d.world_from_model * vec4(in_position, 1.0));
    out_uv = in_uv;
    out_color = vec4(vertex_colour_in_light(in_color.rgb), in_color.a);
    out_draw = gl_InstanceIndex;
}
