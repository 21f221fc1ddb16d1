#version 460
#extension GL_GOOGLE_include_directive : require
#include "id_pass.h"

// The ID pass's vertex stage for skinned parts: linear blend skinning by up to four joints, with
// the joint matrices of this instance's pose (the same float arithmetic as engine/src/skinning.cpp).
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;
layout(location = 3) in uvec4 in_joints;
layout(location = 4) in vec4 in_weights;

layout(std430, set = 0, binding = 0) readonly buffer Draws { DrawData draws[]; };
layout(std430, set = 0, binding = 1) readonly buffer Joints { mat4 joints[]; };
layout(push_constant) uniform Push { IdPassPush pc; };

layout(location = 0) out vec2 out_uv;
layout(location = 1) out vec4 out_color;
layout(location = 2) flat out uint out_draw;

void main() {
    DrawData d = draws[gl_InstanceIndex];
    mat4 skin = mat4(0.0);
    for (int c = 0; c < 4; ++c) {
        if (in_weights[c] > 0.0) skin += in_weights[c] * joints[d.joint_base + in_joints[c]];
    }
    gl_Position = pc.clip_from_world * (d.world_from_model * (skin * vec4(in_position, 1.0)));
    out_uv = in_uv;
    out_color = vec4(vertex_colour_in_light(in_color.rgb), in_color.a);
    out_draw = gl_InstanceIndex;
}
